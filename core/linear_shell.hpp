// Linear thin shell on a displacement field (Botsch & Sorkine 2008; Bickel et al. 2007, as used
// by Kim et al. 2011 §3.3): spread displacements prescribed at a few feature vertices smoothly
// over a region of the mesh.
//
// Minimises ks·stretch + kb·bend of the displacement d (#V×3), discretised as
//   E(d) = ks·tr(dᵀ L d) + kb·tr(dᵀ L M⁻¹ L d),
// i.e. solves (ks·L + kb·L·M⁻¹·L) d = 0 at the free vertices, with
//   - d prescribed at the constrained (feature) vertices,
//   - d = 0 at every vertex outside the region. The bending term couples vertices two edges
//     apart, so the first two rings of outside vertices around the region are the boundary
//     condition (value and slope: the new displacement joins the still part of the face with C¹
//     continuity); farther outside vertices never enter the system,
//   - optionally d = 0 also on the first `inner_zero_rings` rings of region vertices next to the
//     region's border (a wider still margin inside the region; default 0), and on the mesh's
//     outer boundary loop (hold_outer_border; default off),
//   - every other region vertex free (solved).
// Only the free vertices are unknowns: the system is restricted to them, factored once per
// (mesh, region, constraint set) by a sparse Cholesky (core/sparse_cholesky) and reused for every
// new shape.
//
// Scale: L (cotangents) is scale-free; M is divided by the mesh's mean lumped mass, so ks and kb
// are dimensionless and a mesh scaled by s with constraints scaled by s gives the result scaled
// by s (up to rounding). kb/ks is then a squared falloff length in units of the vertex spacing.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/laplacian.hpp"
#include "core/mesh.hpp"

namespace fg {

struct ShellOptions {
  // Stretch (membrane) stiffness, ≥ 0. Small against kb: a membrane alone peaks sharply at
  // point constraints; ks/kb = 0.01 lets the bending falloff reach ~10 vertex spacings.
  double ks = 0.01;
  double kb = 1.0;           // bend stiffness, ≥ 0; ks + kb > 0
  int inner_zero_rings = 0;  // rings of region vertices next to its border also held at zero
  // Also hold at zero the mesh's longest boundary loop (the rim where a face mask joins the rest
  // of the head). A free open border has natural boundary conditions: the bending term carries
  // the slope on past the last markers (on the ICT lower face, a uniform marker displacement
  // overshoots by 17% at the neck rim with the defaults). Other borders (mouth, eyes) stay free.
  // Needs a manifold border (boundary_loops). Ties between equally long loops: the loop through
  // the lowest vertex index.
  bool hold_outer_border = false;
  CotangentOptions cotangent;
};

class LinearShell {
 public:
  // rest: the mesh the displacements live on (polygon faces; triangulated inside).
  // region_vertices: the vertices allowed to move (any order, duplicates ignored).
  // constrained_vertices: #C feature vertices whose displacement solve() receives, unique; they
  // may lie outside the region (they are prescribed wherever they are).
  // Throws InputError naming the parameter (index out of range, duplicate constraint, bad ks/kb)
  // and SolveError if the factorisation fails. Free vertices in a connected piece of the region
  // that touches no prescribed vertex (a floating island) are held at zero rather than left
  // undetermined; num_held_islands() counts them.
  LinearShell(const Mesh& rest, const std::vector<int>& region_vertices,
              const std::vector<int>& constrained_vertices, const ShellOptions& options = {});
  ~LinearShell();
  LinearShell(LinearShell&&) noexcept;
  LinearShell& operator=(LinearShell&&) noexcept;
  LinearShell(const LinearShell&) = delete;
  LinearShell& operator=(const LinearShell&) = delete;

  // constrained_displacements  #C×3, row i for constrained_vertices[i] → d  #V×3: the
  // prescribed rows exactly, zero outside the region, the shell's solution elsewhere. Throws
  // InputError naming "constrained_displacements" on a wrong row count or a NaN/inf; SolveError
  // if the solution is not finite. Thread-safe (const, no shared scratch).
  Positions solve(const Positions& constrained_displacements) const;

  int num_vertices() const;
  int num_free() const;                                  // unknowns of the factored system
  const std::vector<int>& free_vertices() const;         // sorted
  const std::vector<int>& constrained_vertices() const;  // as given
  int num_held_islands() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fg
