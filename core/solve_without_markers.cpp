#include "core/solve_without_markers.hpp"

#include <utility>

namespace fg {

Eigen::MatrixXd solve_without_markers(const Eigen::MatrixXd& B, Eigen::MatrixXd D,
                                      const std::vector<int>& markers,
                                      const WeightSolveOptions& options,
                                      const ShapeRelations& relations) {
  Eigen::MatrixXd B_kept = B;
  for (int mk : markers) {
    B_kept.middleRows(3 * mk, 3).setZero();
    D.middleRows(3 * mk, 3).setZero();
  }
  return solve_shape_weights(B_kept, D, options, relations);
}

Eigen::MatrixXd solve_without_markers(const Eigen::MatrixXd& B, const Eigen::MatrixXd& D,
                                      const std::vector<int>& markers,
                                      const std::vector<int>& frames,
                                      const WeightSolveOptions& options,
                                      const ShapeRelations& relations) {
  Eigen::MatrixXd columns(D.rows(), static_cast<Eigen::Index>(frames.size()));
  for (size_t i = 0; i < frames.size(); ++i)
    columns.col(static_cast<Eigen::Index>(i)) = D.col(frames[i]);
  return solve_without_markers(B, std::move(columns), markers, options, relations);
}

std::map<std::vector<int>, std::vector<int>> frames_by_left_out_markers(
    const std::vector<std::vector<int>>& left_out) {
  std::map<std::vector<int>, std::vector<int>> frames_of;
  for (size_t f = 0; f < left_out.size(); ++f)
    frames_of[left_out[f]].push_back(static_cast<int>(f));
  return frames_of;
}

}  // namespace fg
