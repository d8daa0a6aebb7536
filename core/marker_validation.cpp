#include "core/marker_validation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/solve_without_markers.hpp"

namespace fg {

std::vector<int> marker_folds(int markers, const std::vector<std::vector<int>>& region_markers,
                              int folds) {
  if (folds < 2) throw InputError("held-out validation needs at least 2 folds");
  std::vector<int> fold_of(static_cast<size_t>(markers), 0);
  for (const std::vector<int>& region : region_markers)
    for (size_t i = 0; i < region.size(); ++i)
      fold_of[static_cast<size_t>(region[i])] = static_cast<int>(i) % folds;
  return fold_of;
}

std::vector<int> blocked_marker_folds(const Eigen::MatrixXd& points,
                                      const std::vector<std::vector<int>>& region_markers,
                                      int folds) {
  if (folds < 2) throw InputError("held-out validation needs at least 2 folds");
  std::vector<int> fold_of(static_cast<size_t>(points.rows()), 0);
  for (const std::vector<int>& region : region_markers) {
    const Eigen::Index n = static_cast<Eigen::Index>(region.size());
    if (n == 0) continue;
    Eigen::MatrixXd P(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) P.row(i) = points.row(region[static_cast<size_t>(i)]);
    const Eigen::MatrixXd centred = P.rowwise() - P.colwise().mean();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    const Eigen::VectorXd along = centred * svd.matrixV().col(0);
    std::vector<Eigen::Index> order(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return along(a) < along(b); });
    for (Eigen::Index j = 0; j < n; ++j)
      fold_of[static_cast<size_t>(region[static_cast<size_t>(order[static_cast<size_t>(j)])])] =
          static_cast<int>(j * folds / n);
  }
  return fold_of;
}

MarkerCrossValidation::MarkerCrossValidation(Eigen::MatrixXd D, Eigen::MatrixXd observed,
                                             std::vector<int> fold_of, const Eigen::MatrixXd& B,
                                             const ShapeRelations& relations,
                                             const WeightSolveOptions& options)
    : D_(std::move(D)),
      observed_(std::move(observed)),
      fold_of_(std::move(fold_of)),
      options_(options) {
  const Eigen::Index M = static_cast<Eigen::Index>(fold_of_.size());
  if (D_.rows() != 3 * M || B.rows() != 3 * M || observed_.rows() != M ||
      observed_.cols() != D_.cols())
    throw InputError("held-out validation: " + std::to_string(M) + " markers, data " +
                     std::to_string(D_.rows()) + "×" + std::to_string(D_.cols()) + ", basis " +
                     std::to_string(B.rows()) + " rows, mask " + std::to_string(observed_.rows()) +
                     "×" + std::to_string(observed_.cols()));
  int folds = 0;
  for (int f : fold_of_) folds = std::max(folds, f + 1);
  for (int k = 0; k < folds; ++k) states_.push_back(solved(B, k, relations));
}

MarkerCrossValidation::Fold MarkerCrossValidation::solved(Eigen::MatrixXd B, int fold,
                                                          const ShapeRelations& relations) const {
  std::vector<int> held_out;
  for (size_t mk = 0; mk < fold_of_.size(); ++mk)
    if (fold_of_[mk] == fold) held_out.push_back(static_cast<int>(mk));
  Fold out;
  out.W = solve_without_markers(B, D_, held_out, options_, relations);
  const Eigen::MatrixXd E = D_ - B * out.W.transpose();
  for (size_t mk = 0; mk < fold_of_.size(); ++mk)
    if (fold_of_[mk] == fold) {
      const Eigen::Index i = static_cast<Eigen::Index>(mk);
      out.error += E.middleRows(3 * i, 3).colwise().squaredNorm().dot(observed_.row(i));
    }
  out.B = std::move(B);
  return out;
}

Eigen::MatrixXd MarkerCrossValidation::widened(const Eigen::MatrixXd& B,
                                               const Eigen::VectorXd& column) {
  Eigen::MatrixXd wider(B.rows(), B.cols() + 1);
  wider << B, column;
  return wider;
}

double MarkerCrossValidation::error() const {
  double sum = 0;
  for (const Fold& s : states_) sum += s.error;
  return sum;
}

Eigen::VectorXd MarkerCrossValidation::residual(int fold, int frame) const {
  const Fold& s = states_[static_cast<size_t>(fold)];
  return D_.col(frame) - s.B * s.W.row(frame).transpose();
}

MarkerCrossValidation::Trial MarkerCrossValidation::trial(
    const std::vector<Eigen::VectorXd>& columns, const ShapeRelations& relations) const {
  if (static_cast<int>(columns.size()) != folds())
    throw InputError("held-out validation: " + std::to_string(columns.size()) +
                     " candidate columns for " + std::to_string(folds()) + " folds");
  Trial out;
  for (int k = 0; k < folds(); ++k) {
    out.folds_.push_back(solved(
        widened(states_[static_cast<size_t>(k)].B, columns[static_cast<size_t>(k)]), k, relations));
    out.error_ += out.folds_.back().error;
  }
  return out;
}

void MarkerCrossValidation::add(Trial tried) {
  if (static_cast<int>(tried.folds_.size()) != folds())
    throw InputError("held-out validation: a trial of " + std::to_string(tried.folds_.size()) +
                     " folds for " + std::to_string(folds()));
  states_ = std::move(tried.folds_);
}

}  // namespace fg
