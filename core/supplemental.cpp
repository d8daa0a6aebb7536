#include "core/supplemental.hpp"

#include <string>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"

namespace fg {

RegionSculptor make_region_sculptor(const Mesh& target_neutral, int region,
                                    const std::vector<int>& region_vertices,
                                    const std::vector<int>& constrained,
                                    const ShellOptions& options) {
  Positions rest(static_cast<Eigen::Index>(constrained.size()), 3);
  for (size_t i = 0; i < constrained.size(); ++i)
    rest.row(static_cast<Eigen::Index>(i)) = target_neutral.V.row(constrained[i]);
  return RegionSculptor{region, constrained, std::move(rest),
                        LinearShell(target_neutral, region_vertices, constrained, options)};
}

Positions sculpt_supplemental_delta(const RegionSculptor& sculptor, const TpsWarp& warp,
                                    const TpsWarp& swapped, const Positions& deformed_residual) {
  TpsInverseOptions inverse;
  inverse.closest_where_folded = true;
  const Positions rest_residual =
      inverse_tps_displacement(warp, sculptor.rest_points, deformed_residual, inverse, &swapped);
  return sculptor.shell.solve(rest_residual);
}

Positions target_delta_field(const Rig& target, const Rig& deformed, const std::vector<int>& shapes,
                             const std::vector<int>& marker_vertices, const Positions& residual,
                             double l2) {
  if (residual.rows() != static_cast<Eigen::Index>(marker_vertices.size()))
    throw InputError("target_delta_field: " + std::to_string(residual.rows()) +
                     " residual rows for " + std::to_string(marker_vertices.size()) + " markers");
  Positions field = Positions::Zero(target.num_vertices(), 3);
  const Eigen::Index rows = 3 * residual.rows();
  Eigen::MatrixXd B(rows, static_cast<Eigen::Index>(shapes.size()));
  for (size_t j = 0; j < shapes.size(); ++j)
    for (size_t i = 0; i < marker_vertices.size(); ++i)
      B.block<3, 1>(3 * static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          deformed.deltas[static_cast<size_t>(shapes[j])].row(marker_vertices[i]).transpose();
  std::vector<Eigen::Index> live;
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    if (B.col(j).squaredNorm() > 0) live.push_back(j);
  if (live.empty()) return field;
  Eigen::MatrixXd B_live(rows, static_cast<Eigen::Index>(live.size()));
  for (size_t j = 0; j < live.size(); ++j)
    B_live.col(static_cast<Eigen::Index>(j)) = B.col(live[j]);
  Eigen::VectorXd d(rows);
  for (Eigen::Index i = 0; i < residual.rows(); ++i)
    d.segment<3>(3 * i) = residual.row(i).transpose();
  BoundedLsqOptions options;
  // Unbounded above in effect: the combination may ask for more of an expression than weight 1.
  options.upper = 1e6;
  options.l2 = l2 * B_live.colwise().squaredNorm().mean();
  const Eigen::VectorXd c = BoundedLsqSolver(B_live, options).solve(d).w;
  for (size_t j = 0; j < live.size(); ++j)
    if (c(static_cast<Eigen::Index>(j)) > 0)
      field += c(static_cast<Eigen::Index>(j)) *
               target.deltas[static_cast<size_t>(shapes[static_cast<size_t>(live[j])])];
  return field;
}

Positions warp_delta(const TpsWarp& warp, const Positions& neutral, const Positions& warped_neutral,
                     const Positions& delta) {
  std::vector<int> moving;
  for (Eigen::Index v = 0; v < delta.rows(); ++v)
    if (delta.row(v).squaredNorm() > 0) moving.push_back(static_cast<int>(v));
  Positions moved(static_cast<Eigen::Index>(moving.size()), 3);
  for (size_t i = 0; i < moving.size(); ++i)
    moved.row(static_cast<Eigen::Index>(i)) = neutral.row(moving[i]) + delta.row(moving[i]);
  const Positions warped = apply_tps(warp, moved);
  Positions out = Positions::Zero(delta.rows(), 3);
  for (size_t i = 0; i < moving.size(); ++i)
    out.row(moving[i]) = warped.row(static_cast<Eigen::Index>(i)) - warped_neutral.row(moving[i]);
  return out;
}

}  // namespace fg
