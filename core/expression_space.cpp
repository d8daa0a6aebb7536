#include "core/expression_space.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace fg {
namespace {

void require_finite_matrix(const Eigen::MatrixXd& X, const std::string& name) {
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      if (!std::isfinite(X(i, j)))
        throw InputError(name + "(" + std::to_string(i) + "," + std::to_string(j) +
                         "): value is NaN or infinite");
}

// Index of the first maximum (sign = +1) or minimum (sign = −1) of `values`.
Eigen::Index first_extreme(const Eigen::VectorXd& values, double sign) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < values.size(); ++i)
    if (sign * values[i] > sign * values[best]) best = i;
  return best;
}

}  // namespace

RegionExpressionSpace compare_expression_space(const Eigen::MatrixXd& target_data,
                                               const Eigen::MatrixXd& source_data,
                                               const ExpressionSpaceOptions& options) {
  if (!(options.variance_kept > 0 && options.variance_kept <= 1))
    throw InputError("variance_kept: must be in (0, 1], got " +
                     std::to_string(options.variance_kept));
  const Eigen::Index D = target_data.cols();
  if (D == 0) throw InputError("target_data: has no columns (no marker coordinates)");
  if (source_data.cols() != D)
    throw InputError("source_data: " + std::to_string(source_data.cols()) +
                     " columns, but target_data has " + std::to_string(D));
  require_finite_matrix(target_data, "target_data");
  require_finite_matrix(source_data, "source_data");

  const Eigen::Index K = target_data.rows();
  Eigen::MatrixXd X(K + 1, D);  // row 0: the neutral (zero delta)
  X.row(0).setZero();
  X.bottomRows(K) = target_data;

  RegionExpressionSpace space;
  space.mean = X.colwise().mean().transpose();
  const Eigen::MatrixXd centred = X.rowwise() - space.mean.transpose();

  Eigen::Index rank = 0;
  Eigen::VectorXd sigma;
  Eigen::MatrixXd right;
  if (K > 0) {
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    sigma = svd.singularValues();
    right = svd.matrixV();
    const double largest = sigma.size() > 0 ? sigma[0] : 0.0;
    while (rank < sigma.size() && largest > 0 && sigma[rank] > options.rank_tolerance * largest)
      ++rank;
  }
  const Eigen::VectorXd all_variance =
      rank > 0 ? Eigen::VectorXd(sigma.head(rank).array().square() / static_cast<double>(K))
               : Eigen::VectorXd();
  space.total_variance = all_variance.sum();

  // Fewest leading axes reaching the fraction (the relative slack keeps variance_kept = 1 from
  // dropping the last axis to rounding).
  Eigen::Index kept = 0;
  double cumulative = 0;
  while (kept < rank && cumulative < options.variance_kept * space.total_variance * (1 - 1e-12)) {
    cumulative += all_variance[kept];
    ++kept;
  }
  space.variance = all_variance.head(kept);
  space.variance_fraction_kept = space.total_variance > 0 ? cumulative / space.total_variance : 0;
  space.axes = kept > 0 ? Eigen::MatrixXd(right.leftCols(kept)) : Eigen::MatrixXd(D, 0);
  for (Eigen::Index a = 0; a < kept; ++a) {
    Eigen::Index peak;
    space.axes.col(a).cwiseAbs().maxCoeff(&peak);
    if (space.axes(peak, a) < 0) space.axes.col(a) *= -1;
  }

  space.target_projections = centred * space.axes;
  // (s − mean)·axes without a centred copy of the (possibly long) source matrix; the residual by
  // Pythagoras (orthonormal axes), accurate to ~1e-8 of the frame's norm.
  const Eigen::RowVectorXd mean_projection = space.mean.transpose() * space.axes;
  space.source_projections = source_data * space.axes;
  space.source_projections.rowwise() -= mean_projection;
  space.source_residual =
      ((source_data.rowwise() - space.mean.transpose()).rowwise().squaredNorm() -
       space.source_projections.rowwise().squaredNorm())
          .cwiseMax(0.0)
          .cwiseSqrt();
  space.target_min = space.target_projections.colwise().minCoeff().transpose();
  space.target_max = space.target_projections.colwise().maxCoeff().transpose();

  const Eigen::Index F = source_data.rows();
  space.is_problematic.assign(F, false);
  if (F == 0 || kept == 0) return space;
  const double slack = options.range_tolerance * space.target_projections.cwiseAbs().maxCoeff();
  std::vector<int> entry_of_frame(F, -1);
  auto flag = [&](Eigen::Index frame, AxisExcursion reason) {
    if (entry_of_frame[frame] < 0) {
      entry_of_frame[frame] = static_cast<int>(space.problematic.size());
      space.problematic.push_back({static_cast<int>(frame), {}});
      space.is_problematic[frame] = true;
    }
    space.problematic[entry_of_frame[frame]].reasons.push_back(reason);
  };
  for (Eigen::Index a = 0; a < kept; ++a) {
    const Eigen::VectorXd values = space.source_projections.col(a);
    const Eigen::Index top = first_extreme(values, +1), bottom = first_extreme(values, -1);
    if (values[top] > space.target_max[a] + slack)
      flag(top, {static_cast<int>(a), true, values[top], space.target_max[a]});
    if (values[bottom] < space.target_min[a] - slack)
      flag(bottom, {static_cast<int>(a), false, values[bottom], space.target_min[a]});
  }
  return space;
}

Eigen::MatrixXd shape_marker_deltas(const Rig& rig, const std::vector<int>& vertices) {
  const auto M = static_cast<Eigen::Index>(vertices.size());
  for (Eigen::Index m = 0; m < M; ++m)
    if (vertices[m] < 0 || vertices[m] >= rig.num_vertices())
      throw InputError("vertices[" + std::to_string(m) + "]: vertex " +
                       std::to_string(vertices[m]) + " out of range (the rig has " +
                       std::to_string(rig.num_vertices()) + " vertices)");
  Eigen::MatrixXd data(rig.num_shapes(), 3 * M);
  for (int k = 0; k < rig.num_shapes(); ++k)
    for (Eigen::Index m = 0; m < M; ++m)
      data.block<1, 3>(k, 3 * m) = rig.deltas[k].row(vertices[m]);
  return data;
}

Eigen::MatrixXd frame_marker_deltas(const std::vector<Positions>& frames, const Positions& neutral,
                                    const std::vector<int>& rows) {
  const auto M = static_cast<Eigen::Index>(rows.size());
  for (Eigen::Index m = 0; m < M; ++m)
    if (rows[m] < 0 || rows[m] >= neutral.rows())
      throw InputError("rows[" + std::to_string(m) + "]: row " + std::to_string(rows[m]) +
                       " out of range (the neutral has " + std::to_string(neutral.rows()) +
                       " rows)");
  Eigen::MatrixXd data(static_cast<Eigen::Index>(frames.size()), 3 * M);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].rows() < neutral.rows())
      throw InputError("frames[" + std::to_string(f) + "]: " + std::to_string(frames[f].rows()) +
                       " rows, the neutral has " + std::to_string(neutral.rows()));
    for (Eigen::Index m = 0; m < M; ++m)
      data.block<1, 3>(static_cast<Eigen::Index>(f), 3 * m) =
          frames[f].row(rows[m]) - neutral.row(rows[m]);
  }
  return data;
}

double relative_excursion(const RegionExpressionSpace& space, const AxisExcursion& excursion) {
  if (excursion.axis < 0 || excursion.axis >= space.num_axes() ||
      space.target_projections.rows() == 0)
    throw InputError("relative_excursion: axis " + std::to_string(excursion.axis) +
                     " is not one of the space's " + std::to_string(space.num_axes()) + " axes");
  const double neutral = space.target_projections(0, excursion.axis);
  const double reach = std::abs(excursion.limit - neutral);
  const double beyond = std::abs(excursion.value - excursion.limit);
  if (reach <= 0) return beyond > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  return beyond / reach;
}

double relative_excursion(const RegionExpressionSpace& space, const ProblematicFrame& frame) {
  double out = 0;
  for (const AxisExcursion& e : frame.reasons) out = std::max(out, relative_excursion(space, e));
  return out;
}

}  // namespace fg
