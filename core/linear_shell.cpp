#include "core/linear_shell.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/mesh_topology.hpp"
#include "core/sparse_cholesky.hpp"

namespace fg {

struct LinearShell::Impl {
  int vertex_count = 0;
  std::vector<int> free;         // #f sorted: the unknowns
  std::vector<int> constrained;  // #C as given
  int held_islands = 0;
  Eigen::SparseMatrix<double> coupling;  // #f×#C: A(free, constrained)
  SparseCholesky factor;                 // of A(free, free)
};

namespace {

void require_options(const ShellOptions& options) {
  if (!std::isfinite(options.ks) || options.ks < 0)
    throw InputError("ShellOptions::ks: must be finite and ≥ 0, got " + std::to_string(options.ks));
  if (!std::isfinite(options.kb) || options.kb < 0)
    throw InputError("ShellOptions::kb: must be finite and ≥ 0, got " + std::to_string(options.kb));
  if (options.ks + options.kb <= 0)
    throw InputError("ShellOptions::ks, kb: at least one must be > 0");
  if (options.inner_zero_rings < 0)
    throw InputError("ShellOptions::inner_zero_rings: must be ≥ 0, got " +
                     std::to_string(options.inner_zero_rings));
}

// Columns `vertices` of the symmetric #V×#V matrix L, as a #V×#vertices matrix.
Eigen::SparseMatrix<double> select_columns(const Eigen::SparseMatrix<double>& L,
                                           const std::vector<int>& vertices) {
  Eigen::SparseMatrix<double> columns(L.rows(), static_cast<Eigen::Index>(vertices.size()));
  Eigen::VectorXi sizes(columns.cols());
  for (Eigen::Index k = 0; k < columns.cols(); ++k)
    sizes[k] =
        static_cast<int>(L.outerIndexPtr()[vertices[k] + 1] - L.outerIndexPtr()[vertices[k]]);
  columns.reserve(sizes);
  for (Eigen::Index k = 0; k < columns.cols(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, vertices[k]); it; ++it)
      columns.insert(it.row(), k) = it.value();
  columns.makeCompressed();
  return columns;
}

// #vertices×#V selection: row k picks vertex vertices[k].
Eigen::SparseMatrix<double> selection_rows(const std::vector<int>& vertices, int vertex_count) {
  std::vector<Eigen::Triplet<double>> ones;
  ones.reserve(vertices.size());
  for (std::size_t k = 0; k < vertices.size(); ++k)
    ones.emplace_back(static_cast<int>(k), vertices[k], 1.0);
  Eigen::SparseMatrix<double> P(static_cast<Eigen::Index>(vertices.size()), vertex_count);
  P.setFromTriplets(ones.begin(), ones.end());
  return P;
}

// Vertex roles in the system: zero (outside the region, or held), free (solved), prescribed.
enum Role : char { kZero = 0, kFree = 1, kPrescribed = 2 };

void require_vertex(int v, std::size_t i, int n, const char* what) {
  if (v < 0 || v >= n)
    throw InputError(std::string(what) + "[" + std::to_string(i) + "]: vertex " +
                     std::to_string(v) + " out of range (the mesh has " + std::to_string(n) +
                     " vertices)");
}

// Free inside the region, then zero on the inner rings and the outer border when asked, then
// prescribed at the constrained vertices (throws InputError on a bad or repeated index).
std::vector<char> vertex_roles(const Mesh& rest, const VertexAdjacency& adjacency,
                               const std::vector<int>& region_vertices,
                               const std::vector<int>& constrained_vertices,
                               const ShellOptions& options) {
  const int n = rest.num_vertices();
  std::vector<char> role(n, kZero);
  for (std::size_t i = 0; i < region_vertices.size(); ++i) {
    require_vertex(region_vertices[i], i, n, "region_vertices");
    role[region_vertices[i]] = kFree;
  }
  if (options.inner_zero_rings > 0) {
    std::vector<int> outside;
    for (int v = 0; v < n; ++v)
      if (role[v] == kZero) outside.push_back(v);
    const std::vector<int> distance = ring_distance(adjacency, outside, options.inner_zero_rings);
    for (int v = 0; v < n; ++v)
      if (distance[v] > 0) role[v] = kZero;
  }
  if (options.hold_outer_border) {
    const std::vector<std::vector<int>> loops = boundary_loops(rest, "rest");
    if (!loops.empty())
      for (const int v : loops.front()) role[v] = kZero;
  }
  for (std::size_t i = 0; i < constrained_vertices.size(); ++i) {
    const int v = constrained_vertices[i];
    require_vertex(v, i, n, "constrained_vertices");
    if (role[v] == kPrescribed)
      throw InputError("constrained_vertices[" + std::to_string(i) + "]: vertex " +
                       std::to_string(v) + " is listed twice");
    role[v] = kPrescribed;
  }
  return role;
}

// Floating islands: connected pieces of free vertices with no non-free neighbour would be
// determined only up to a constant; they are held at zero. Returns how many there were.
int hold_floating_islands(const VertexAdjacency& adjacency, std::vector<char>& role) {
  const int n = static_cast<int>(role.size());
  int held = 0;
  std::vector<int> component(n, -1);
  for (int seed = 0; seed < n; ++seed) {
    if (role[seed] != kFree || component[seed] >= 0) continue;
    std::vector<int> members{seed};
    component[seed] = seed;
    bool anchored = false;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const int v = members[k];
      for (int e = adjacency.offsets[v]; e < adjacency.offsets[v + 1]; ++e) {
        const int w = adjacency.neighbours[e];
        if (role[w] != kFree) {
          anchored = true;
        } else if (component[w] < 0) {
          component[w] = seed;
          members.push_back(w);
        }
      }
    }
    if (!anchored) {
      ++held;
      for (const int v : members) role[v] = kZero;
    }
  }
  return held;
}

// M⁻¹ made scale-free: the mean vertex area of the mesh over each vertex's (0 where it has none).
Eigen::VectorXd scale_free_inverse_mass(const Eigen::VectorXd& mass) {
  double mass_sum = 0;
  int mass_count = 0;
  for (Eigen::Index v = 0; v < mass.size(); ++v)
    if (mass[v] > 0) mass_sum += mass[v], ++mass_count;
  const double mean_mass = mass_sum / mass_count;
  Eigen::VectorXd inverse_mass(mass.size());
  for (Eigen::Index v = 0; v < mass.size(); ++v)
    inverse_mass[v] = mass[v] > 0 ? mean_mass / mass[v] : 0.0;
  return inverse_mass;
}

// A = ks·L + kb·L·M⁻¹·L restricted: A(f,f) = ks·L(f,f) + kb·L(:,f)ᵀ M⁻¹ L(:,f), and the same
// with the constrained columns for the right-hand side (zero-held columns drop out). Returns
// {A(free, free), A(free, constrained)}.
std::pair<Eigen::SparseMatrix<double>, Eigen::SparseMatrix<double>> restricted_system(
    const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& inverse_mass,
    const std::vector<int>& free, const std::vector<int>& constrained,
    const ShellOptions& options) {
  const Eigen::SparseMatrix<double> L_free = select_columns(L, free);
  const Eigen::SparseMatrix<double> L_constrained = select_columns(L, constrained);
  const Eigen::SparseMatrix<double> P_free =
      selection_rows(free, static_cast<int>(inverse_mass.size()));
  const Eigen::SparseMatrix<double> weighted_free = inverse_mass.asDiagonal() * L_free;
  Eigen::SparseMatrix<double> A_ff = options.ks * (P_free * L_free);
  Eigen::SparseMatrix<double> A_fc = options.ks * (P_free * L_constrained);
  if (options.kb > 0) {
    A_ff += options.kb * Eigen::SparseMatrix<double>(weighted_free.transpose() * L_free);
    A_fc += options.kb * Eigen::SparseMatrix<double>(weighted_free.transpose() * L_constrained);
  }
  return {std::move(A_ff), std::move(A_fc)};
}

// Factors A(free, free) into `factor`; SolveError when it fails or is singular.
void factor_free_system(SparseCholesky& factor, const Eigen::SparseMatrix<double>& A_ff) {
  const std::string free_count = std::to_string(A_ff.rows());
  const bool definite = factor.compute(A_ff);
  // SPD pivots are bounded below by the smallest eigenvalue (≈ h⁴-relative for the bending
  // term, ~1e-10 at 100k vertices); an unanchored or degenerate system gives ~1e-16.
  if (!definite || !(factor.pivot_ratio() > 1e-14))
    throw SolveError("LinearShell: the system of the " + free_count +
                     " free vertices is singular (pivot ratio " +
                     std::to_string(factor.pivot_ratio()) +
                     "); check for degenerate triangles in the region");
}

}  // namespace

LinearShell::LinearShell(const Mesh& rest, const std::vector<int>& region_vertices,
                         const std::vector<int>& constrained_vertices, const ShellOptions& options)
    : impl_(std::make_unique<Impl>()) {
  require_options(options);
  rest.validate("rest");
  const int n = rest.num_vertices();
  impl_->vertex_count = n;
  impl_->constrained = constrained_vertices;
  const VertexAdjacency adjacency = vertex_adjacency(rest);
  std::vector<char> role =
      vertex_roles(rest, adjacency, region_vertices, constrained_vertices, options);

  const Triangles T = rest.triangulate();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(rest.V, T, options.cotangent);
  const Eigen::VectorXd mass = lumped_mass(rest.V, T);

  // A free vertex without area (isolated, or only on degenerate triangles) has no equation.
  for (int v = 0; v < n; ++v)
    if (role[v] == kFree && !(mass[v] > 0)) role[v] = kZero;
  impl_->held_islands = hold_floating_islands(adjacency, role);
  for (int v = 0; v < n; ++v)
    if (role[v] == kFree) impl_->free.push_back(v);
  if (impl_->free.empty()) return;

  auto [A_ff, A_fc] =
      restricted_system(L, scale_free_inverse_mass(mass), impl_->free, impl_->constrained, options);
  impl_->coupling = std::move(A_fc);
  factor_free_system(impl_->factor, A_ff);
}

LinearShell::~LinearShell() = default;
LinearShell::LinearShell(LinearShell&&) noexcept = default;
LinearShell& LinearShell::operator=(LinearShell&&) noexcept = default;

Positions LinearShell::solve(const Positions& constrained_displacements) const {
  const Impl& s = *impl_;
  const auto C = static_cast<Eigen::Index>(s.constrained.size());
  if (constrained_displacements.rows() != C)
    throw InputError(
        "constrained_displacements: " + std::to_string(constrained_displacements.rows()) +
        " rows, expected " + std::to_string(C) + " (one per constrained vertex)");
  require_finite(constrained_displacements, "constrained_displacements");

  Positions d = Positions::Zero(s.vertex_count, 3);
  for (Eigen::Index i = 0; i < C; ++i) d.row(s.constrained[i]) = constrained_displacements.row(i);
  if (s.free.empty()) return d;

  const Eigen::MatrixXd rhs = -(s.coupling * Eigen::MatrixXd(constrained_displacements));
  const Eigen::MatrixXd x = s.factor.solve(rhs);
  if (!x.allFinite()) throw SolveError("LinearShell::solve: the solution is not finite");
  for (std::size_t k = 0; k < s.free.size(); ++k)
    d.row(s.free[k]) = x.row(static_cast<Eigen::Index>(k));
  return d;
}

int LinearShell::num_vertices() const {
  return impl_->vertex_count;
}
int LinearShell::num_free() const {
  return static_cast<int>(impl_->free.size());
}
const std::vector<int>& LinearShell::free_vertices() const {
  return impl_->free;
}
const std::vector<int>& LinearShell::constrained_vertices() const {
  return impl_->constrained;
}
int LinearShell::num_held_islands() const {
  return impl_->held_islands;
}

}  // namespace fg
