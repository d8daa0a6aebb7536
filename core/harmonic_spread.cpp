#include "core/harmonic_spread.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "core/laplacian.hpp"
#include "core/sparse_cholesky.hpp"

namespace fg {

struct HarmonicSpread::Solver {
  SparseCholesky factor;
};

HarmonicSpread::HarmonicSpread(const Positions& V, const Triangles& T,
                               const std::vector<int>& known)
    : num_vertices_(static_cast<int>(V.rows())), known_(known) {
  if (known.empty()) throw InputError("known: no vertex to spread values from");
  for (int v : known)
    if (v < 0 || v >= num_vertices_)
      throw InputError("known: vertex " + std::to_string(v) + " out of range (V has " +
                       std::to_string(num_vertices_) + " rows)");
  fixed_ = known;
  std::sort(fixed_.begin(), fixed_.end());
  fixed_.erase(std::unique(fixed_.begin(), fixed_.end()), fixed_.end());

  std::vector<int> fixed_index(static_cast<size_t>(num_vertices_), -1);
  for (size_t i = 0; i < fixed_.size(); ++i) fixed_index[static_cast<size_t>(fixed_[i])] = int(i);
  free_index_.assign(static_cast<size_t>(num_vertices_), -1);
  int free_count = 0;
  for (int v = 0; v < num_vertices_; ++v)
    if (fixed_index[static_cast<size_t>(v)] < 0) free_index_[static_cast<size_t>(v)] = free_count++;

  const Eigen::SparseMatrix<double> L = cotangent_laplacian(V, T);
  // A part with no known vertex makes the free block singular; a small multiple of the mass
  // (scaled to the Laplacian's own diagonal) pins such parts to 0 and barely moves the rest.
  const Eigen::VectorXd mass = lumped_mass(V, T);
  const double diagonal = L.diagonal().cwiseAbs().mean();
  const double mean_mass = std::max(mass.mean(), 1e-300);
  const double epsilon = 1e-8 * std::max(diagonal, 1e-300) / mean_mass;
  std::vector<Eigen::Triplet<double>> ff, fk;
  for (int col = 0; col < L.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, col); it; ++it) {
      const int r = free_index_[static_cast<size_t>(it.row())];
      if (r < 0) continue;
      if (const int c = free_index_[static_cast<size_t>(col)]; c >= 0)
        ff.emplace_back(r, c, it.value());
      else
        fk.emplace_back(r, fixed_index[static_cast<size_t>(col)], it.value());
    }
  for (int v = 0; v < num_vertices_; ++v)
    if (const int r = free_index_[static_cast<size_t>(v)]; r >= 0)
      ff.emplace_back(r, r, epsilon * std::max(mass(v), mean_mass * 1e-3));
  Eigen::SparseMatrix<double> L_ff(free_count, free_count);
  L_ff.setFromTriplets(ff.begin(), ff.end());
  L_free_fixed_.resize(free_count, static_cast<Eigen::Index>(fixed_.size()));
  L_free_fixed_.setFromTriplets(fk.begin(), fk.end());
  solver_ = std::make_unique<Solver>();
  if (free_count > 0) {
    if (!solver_->factor.compute(L_ff))
      throw InputError("harmonic spread: the surface's Laplacian could not be factorised");
  }
}

HarmonicSpread::~HarmonicSpread() = default;
HarmonicSpread::HarmonicSpread(HarmonicSpread&&) noexcept = default;
HarmonicSpread& HarmonicSpread::operator=(HarmonicSpread&&) noexcept = default;

Eigen::MatrixXd HarmonicSpread::apply(const Eigen::MatrixXd& values) const {
  if (values.rows() != static_cast<Eigen::Index>(known_.size()))
    throw InputError("values: " + std::to_string(values.rows()) + " rows, " +
                     std::to_string(known_.size()) + " known vertices");
  // Repeated known vertices take the mean of their values.
  Eigen::MatrixXd fixed_values = Eigen::MatrixXd::Zero(Eigen::Index(fixed_.size()), values.cols());
  Eigen::VectorXd count = Eigen::VectorXd::Zero(Eigen::Index(fixed_.size()));
  for (size_t k = 0; k < known_.size(); ++k) {
    const auto i = std::lower_bound(fixed_.begin(), fixed_.end(), known_[k]) - fixed_.begin();
    fixed_values.row(i) += values.row(Eigen::Index(k));
    count(i) += 1;
  }
  fixed_values.array().colwise() /= count.array();
  Eigen::MatrixXd out(num_vertices_, values.cols());
  Eigen::MatrixXd free_values;
  if (L_free_fixed_.rows() > 0)
    free_values = solver_->factor.solve(-(L_free_fixed_ * fixed_values));
  for (int v = 0; v < num_vertices_; ++v) {
    const int r = free_index_[static_cast<size_t>(v)];
    out.row(v) =
        r >= 0
            ? free_values.row(r)
            : fixed_values.row(std::lower_bound(fixed_.begin(), fixed_.end(), v) - fixed_.begin());
  }
  return out;
}

}  // namespace fg
