#include "core/cluster_representatives.hpp"

#include <algorithm>

namespace fg {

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

}  // namespace fg
