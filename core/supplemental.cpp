#include "core/supplemental.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"

namespace fg {

std::vector<int> MarkerRegions::rows(int r) const {
  std::vector<int> out;
  for (int m : markers[static_cast<size_t>(r)])
    for (int a = 0; a < 3; ++a) out.push_back(3 * m + a);
  return out;
}

MarkerRegions marker_regions(const MarkerSet& markers) {
  MarkerRegions out;
  out.names = markers.region_names();
  out.marker_region.assign(static_cast<size_t>(markers.size()), -1);
  for (size_t r = 0; r < out.names.size(); ++r) {
    out.markers.push_back(markers.indices_in_region(out.names[r]));
    for (int m : out.markers.back())
      out.marker_region[static_cast<size_t>(m)] = static_cast<int>(r);
  }
  return out;
}

Regions target_vertex_regions(const Rig& rig, const MarkerSet& markers,
                              const MarkerRegions& regions) {
  Regions out;
  out.names = regions.names;
  const int V = rig.num_vertices();
  out.vertex_region.assign(static_cast<size_t>(V), -1);
  if (!rig.regions.empty()) {
    std::vector<int> to_ours(rig.regions.names.size(), -1);
    for (size_t r = 0; r < regions.names.size(); ++r) {
      const int theirs = rig.regions.find(regions.names[r]);
      if (theirs < 0) {
        throw InputError("regions: the markers use region '" + regions.names[r] +
                         "' but the target's regions do not name it");
      }
      to_ours[static_cast<size_t>(theirs)] = static_cast<int>(r);
    }
    for (int v = 0; v < V; ++v)
      out.vertex_region[static_cast<size_t>(v)] =
          to_ours[static_cast<size_t>(rig.regions.vertex_region[static_cast<size_t>(v)])];
    return out;  // vertices of regions without markers stay -1: no region moves them
  }
  const Positions& N = rig.neutral.V;
  for (int v = 0; v < V; ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (int m = 0; m < markers.size(); ++m) {
      const double d2 =
          (N.row(v) - N.row(markers.markers[static_cast<size_t>(m)].target_vertex)).squaredNorm();
      if (d2 < best) {
        best = d2;
        out.vertex_region[static_cast<size_t>(v)] = regions.marker_region[static_cast<size_t>(m)];
      }
    }
  }
  return out;
}

std::vector<int> shape_regions_of(const Positions& delta, const std::vector<int>& marker_vertices,
                                  const MarkerRegions& regions, double shared_fraction) {
  if (!(shared_fraction >= 0 && shared_fraction <= 1))
    throw InputError("shared_region_fraction must lie in [0, 1]");
  std::vector<double> energy(static_cast<size_t>(regions.size()), 0.0);
  for (size_t m = 0; m < marker_vertices.size(); ++m)
    energy[static_cast<size_t>(regions.marker_region[m])] +=
        delta.row(marker_vertices[m]).squaredNorm();
  std::vector<int> out;
  const double most = energy.empty() ? 0.0 : *std::max_element(energy.begin(), energy.end());
  if (!(most > 0)) return out;
  for (int r = 0; r < regions.size(); ++r)
    if (energy[static_cast<size_t>(r)] >= shared_fraction * most ||
        energy[static_cast<size_t>(r)] == most)
      out.push_back(r);
  return out;
}

std::vector<std::vector<int>> assign_shapes_to_regions(const Rig& rig,
                                                       const std::vector<int>& marker_vertices,
                                                       const MarkerRegions& regions,
                                                       double shared_fraction) {
  std::vector<std::vector<int>> out;
  for (const Positions& delta : rig.deltas)
    out.push_back(shape_regions_of(delta, marker_vertices, regions, shared_fraction));
  return out;
}

Eigen::MatrixXd marker_basis(const Rig& rig, const std::vector<int>& marker_vertices,
                             const MarkerRegions& regions,
                             const std::vector<std::vector<int>>& shape_regions) {
  Eigen::MatrixXd B(3 * static_cast<Eigen::Index>(marker_vertices.size()), rig.num_shapes());
  for (int k = 0; k < rig.num_shapes(); ++k)
    B.col(k) = marker_basis_column(
        rig.deltas[static_cast<size_t>(k)], marker_vertices, regions,
        shape_regions.empty() ? nullptr : &shape_regions[static_cast<size_t>(k)]);
  return B;
}

Eigen::VectorXd marker_basis_column(const Positions& delta, const std::vector<int>& marker_vertices,
                                    const MarkerRegions& regions,
                                    const std::vector<int>* regions_of_shape) {
  const int M = static_cast<int>(marker_vertices.size());
  Eigen::VectorXd column(3 * M);
  for (int m = 0; m < M; ++m) {
    const bool inside =
        !regions_of_shape ||
        std::find(regions_of_shape->begin(), regions_of_shape->end(),
                  regions.marker_region[static_cast<size_t>(m)]) != regions_of_shape->end();
    for (int a = 0; a < 3; ++a)
      column(3 * m + a) = inside ? delta(marker_vertices[static_cast<size_t>(m)], a) : 0.0;
  }
  return column;
}

Eigen::MatrixXd marker_delta_columns(const std::vector<Positions>& frame_markers,
                                     const Positions& neutral_markers) {
  const Eigen::Index M = neutral_markers.rows();
  Eigen::MatrixXd D(3 * M, static_cast<Eigen::Index>(frame_markers.size()));
  for (size_t f = 0; f < frame_markers.size(); ++f) {
    if (frame_markers[f].rows() != M) {
      throw InputError("frame " + std::to_string(f) + " has " +
                       std::to_string(frame_markers[f].rows()) + " markers, the neutral " +
                       std::to_string(M));
    }
    const Positions delta = frame_markers[f] - neutral_markers;
    D.col(static_cast<Eigen::Index>(f)) = Eigen::Map<const Eigen::VectorXd>(delta.data(), 3 * M);
  }
  return D;
}

ErrorStats marker_error_stats(const Eigen::Ref<const Eigen::VectorXd>& error,
                              const std::vector<int>& markers) {
  ErrorStats s;
  const int M = static_cast<int>(error.size() / 3);
  const int n = markers.empty() ? M : static_cast<int>(markers.size());
  if (n == 0) return s;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const int m = markers.empty() ? i : markers[static_cast<size_t>(i)];
    const double e2 = error.segment<3>(3 * m).squaredNorm();
    sum += e2;
    s.max = std::max(s.max, std::sqrt(e2));
  }
  s.rms = std::sqrt(sum / n);
  return s;
}

ErrorStats point_error_stats(const Positions& error, const std::vector<int>& rows) {
  ErrorStats s;
  const int n = rows.empty() ? static_cast<int>(error.rows()) : static_cast<int>(rows.size());
  if (n == 0) return s;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double e2 = error.row(rows.empty() ? i : rows[static_cast<size_t>(i)]).squaredNorm();
    sum += e2;
    s.max = std::max(s.max, std::sqrt(e2));
  }
  s.rms = std::sqrt(sum / n);
  return s;
}

Eigen::MatrixXd limit_marker_error(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                   const Eigen::MatrixXd& W_anchor, const Eigen::MatrixXd& W_fit,
                                   double slack) {
  if (!(slack >= 0)) throw InputError("limit_marker_error: slack must be ≥ 0");
  if (D.rows() != B.rows() || W_anchor.rows() != D.cols() || W_fit.rows() != D.cols() ||
      W_anchor.cols() != B.cols() || W_fit.cols() != B.cols())
    throw InputError("limit_marker_error: B " + std::to_string(B.rows()) + "×" +
                     std::to_string(B.cols()) + ", D " + std::to_string(D.rows()) + "×" +
                     std::to_string(D.cols()) + ", weights " + std::to_string(W_anchor.rows()) +
                     "×" + std::to_string(W_anchor.cols()) + " and " +
                     std::to_string(W_fit.rows()) + "×" + std::to_string(W_fit.cols()));
  Eigen::MatrixXd W = W_fit;
  const double grow = (1 + slack) * (1 + slack) - 1;  // allowed ‖r‖² increase over ‖r0‖²
  for (Eigen::Index f = 0; f < D.cols(); ++f) {
    const Eigen::VectorXd step = (W_fit.row(f) - W_anchor.row(f)).transpose();
    const Eigen::VectorXd r0 = D.col(f) - B * W_anchor.row(f).transpose();
    const Eigen::VectorXd delta = B * step;  // r(t) = r0 − t·delta
    // ‖r(t)‖² − (1+s)²‖r0‖² = a t² − 2 b t − c, with c ≥ 0: ≤ 0 on [0, t*].
    const double a = delta.squaredNorm(), b = r0.dot(delta), c = grow * r0.squaredNorm();
    if (a - 2 * b - c <= 0) continue;  // the fit itself is within the limit
    const double t = (b + std::sqrt(std::max(0.0, b * b + a * c))) / a;
    W.row(f) = W_anchor.row(f) + std::clamp(t, 0.0, 1.0) * step.transpose();
  }
  return W;
}

Positions marker_rows(const Eigen::Ref<const Eigen::VectorXd>& column,
                      const std::vector<int>& markers) {
  Positions out(static_cast<Eigen::Index>(markers.size()), 3);
  for (size_t i = 0; i < markers.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = column.segment<3>(3 * markers[i]).transpose();
  return out;
}

Positions dense_expression_residual(const SurfaceCorrespondence& correspondence,
                                    const Positions& source_delta, const Positions& predicted_delta,
                                    const std::vector<int>& vertices) {
  Positions out(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 3; ++c)
      s += correspondence.barycentric(v, c) * source_delta.row(correspondence.corners(v, c));
    out.row(static_cast<Eigen::Index>(i)) = s - predicted_delta.row(v);
  }
  return out;
}

std::vector<int> cluster_representatives(const Eigen::MatrixXd& residuals, int k, int iterations) {
  const int C = static_cast<int>(residuals.cols());
  const Eigen::VectorXd norms = residuals.colwise().norm().transpose();
  std::vector<int> live;
  for (int c = 0; c < C; ++c)
    if (norms[c] > 0) live.push_back(c);
  if (k <= 0 || live.empty()) return {};
  Eigen::MatrixXd unit(residuals.rows(), static_cast<Eigen::Index>(live.size()));
  for (size_t i = 0; i < live.size(); ++i)
    unit.col(static_cast<Eigen::Index>(i)) = residuals.col(live[i]) / norms[live[i]];
  const int n = static_cast<int>(live.size());
  k = std::min(k, n);

  // Seeds: the largest residual, then repeatedly the candidate least similar to every seed.
  std::vector<int> seeds{0};
  for (int i = 1; i < n; ++i)
    if (norms[live[static_cast<size_t>(i)]] > norms[live[static_cast<size_t>(seeds[0])]])
      seeds[0] = i;
  Eigen::VectorXd best_similarity = unit.transpose() * unit.col(seeds[0]);
  while (static_cast<int>(seeds.size()) < k) {
    Eigen::Index far = 0;
    best_similarity.minCoeff(&far);
    seeds.push_back(static_cast<int>(far));
    best_similarity = best_similarity.cwiseMax(unit.transpose() * unit.col(far));
  }
  Eigen::MatrixXd centres(unit.rows(), k);
  for (int j = 0; j < k; ++j) centres.col(j) = unit.col(seeds[static_cast<size_t>(j)]);

  std::vector<int> label(static_cast<size_t>(n), -1);
  for (int it = 0; it < iterations; ++it) {
    const Eigen::MatrixXd similarity = unit.transpose() * centres;  // n×k
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      Eigen::Index j = 0;
      similarity.row(i).maxCoeff(&j);
      if (label[static_cast<size_t>(i)] != static_cast<int>(j)) {
        label[static_cast<size_t>(i)] = static_cast<int>(j);
        changed = true;
      }
    }
    if (!changed) break;
    centres.setZero();
    for (int i = 0; i < n; ++i) centres.col(label[static_cast<size_t>(i)]) += unit.col(i);
    for (int j = 0; j < k; ++j) {
      const double len = centres.col(j).norm();
      if (len > 0)
        centres.col(j) /= len;
      else
        centres.col(j) = unit.col(seeds[static_cast<size_t>(j)]);  // emptied: keep its seed
    }
  }
  std::vector<int> representative(static_cast<size_t>(k), -1);
  for (int i = 0; i < n; ++i) {
    int& r = representative[static_cast<size_t>(label[static_cast<size_t>(i)])];
    if (r < 0 || norms[live[static_cast<size_t>(i)]] > norms[live[static_cast<size_t>(r)]]) r = i;
  }
  std::vector<int> out;
  for (int r : representative)
    if (r >= 0) out.push_back(live[static_cast<size_t>(r)]);
  std::sort(out.begin(), out.end(), [&](int a, int b) { return norms[a] > norms[b]; });
  return out;
}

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
