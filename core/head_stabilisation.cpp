#include "core/head_stabilisation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/error.hpp"
#include "core/marker_basis.hpp"
#include "core/rigid_fit.hpp"
#include "core/solve_without_markers.hpp"

namespace fg {
namespace {

// Per-frame weights (#F×#K) of the marker deltas D (#3M×#F), each frame solved without its
// left-out markers (frames that leave out the same markers in one batch).
Eigen::MatrixXd solve_observed(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                               const std::vector<std::vector<int>>& left_out,
                               const WeightSolveOptions& options, const ShapeRelations& relations) {
  const auto frames_of = frames_by_left_out_markers(left_out);
  if (frames_of.size() <= 1 && (frames_of.empty() || frames_of.begin()->first.empty()))
    return solve_shape_weights(B, D, options, relations);
  Eigen::MatrixXd W(D.cols(), B.cols());
  for (const auto& [markers, frames] : frames_of) {
    const Eigen::MatrixXd W_group =
        solve_without_markers(B, D, markers, frames, options, relations);
    for (size_t i = 0; i < frames.size(); ++i)
      W.row(frames[i]) = W_group.row(static_cast<Eigen::Index>(i));
  }
  return W;
}

Positions rows_of(const Positions& P, const std::vector<int>& rows) {
  Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = P.row(rows[i]);
  return out;
}

}  // namespace

ExpressionStabilisation stabilise_with_expression(
    const std::vector<Positions>& captured, const Positions& neutral,
    const std::vector<int>& stable, const std::vector<std::vector<int>>& left_out,
    const Eigen::MatrixXd& B, const ShapeRelations& relations, const WeightSolveOptions& options,
    const ExpressionStabilisationOptions& stabilisation) {
  const Eigen::Index M = neutral.rows();
  if (B.rows() != 3 * M)
    throw InputError("head stabilisation: the basis has " + std::to_string(B.rows()) +
                     " rows for " + std::to_string(M) + " markers");
  ExpressionStabilisation out;
  out.frames = remove_rigid_motion(captured, neutral, stable, {}, left_out);
  // The weights of a frame do not depend on its neighbours here (no temporal pull or smoothing:
  // the solve is batched by left-out markers).
  WeightSolveOptions per_frame = options;
  per_frame.temporal = per_frame.smoothing = per_frame.smoothing_first = 0;
  per_frame.smoothing_hz = 0;
  const double size =
      std::sqrt((neutral.rowwise() - neutral.colwise().mean()).rowwise().squaredNorm().mean());
  for (int round = 1; round <= stabilisation.max_rounds; ++round) {
    const Eigen::MatrixXd W = solve_observed(B, marker_delta_columns(out.frames, neutral), left_out,
                                             per_frame, relations);
    const Eigen::MatrixXd predicted = B * W.transpose();  // #3M×#F
    double change = 0;
    for (size_t f = 0; f < captured.size(); ++f) {
      const Eigen::VectorXd column = predicted.col(static_cast<Eigen::Index>(f));
      const Positions expected =
          neutral + Eigen::Map<const Positions>(column.data(), M, 3);  // where the rig puts them
      std::vector<int> rows;
      for (int s : stable)
        if (left_out.empty() || !std::binary_search(left_out[f].begin(), left_out[f].end(), s))
          rows.push_back(s);
      const RigidTransform head = fit_rigid(rows_of(captured[f], rows), rows_of(expected, rows));
      Positions frame = head.apply(captured[f]);
      change = std::max(change, std::sqrt((frame - out.frames[f]).rowwise().squaredNorm().mean()));
      out.frames[f] = std::move(frame);
    }
    out.rounds = round;
    out.last_change = change;
    if (change <= stabilisation.tolerance * size) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace fg
