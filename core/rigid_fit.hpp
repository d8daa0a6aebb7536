// Kabsch / Umeyama rigid fit: the rotation + translation (optionally a uniform scale) that best
// maps one point set onto another, used to remove rigid head motion from mocap frames by fitting
// a few stable markers (nose bridge, inner eye corners, ...) to the neutral.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh.hpp"

namespace fg {

// y = scale · R · x + t for a point x (column form); for #N×3 rows: Y = scale · X · Rᵀ + t.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // proper: det = +1
  Eigen::RowVector3d translation = Eigen::RowVector3d::Zero();
  double scale = 1.0;

  // P #N×3 → #N×3.
  Positions apply(const Positions& P) const;
  // The transform undoing this one.
  RigidTransform inverse() const;
};

struct RigidFitOptions {
  bool allow_scale = false;  // also fit a uniform scale (Umeyama)
};

// Least-squares fit minimising Σ‖T(from_i) − to_i‖². `from`, `to`: #N×3, same row count.
// Throws InputError on #N < 3, different row counts, non-finite coordinates, or points that are
// collinear / coincident (the rotation about their line is undetermined; the message gives the
// spread of the points).
RigidTransform fit_rigid(const Positions& from, const Positions& to,
                         const RigidFitOptions& options = {});

// Removes rigid head motion: for each frame (#M×3 each), fits frame.rows(stable) onto
// reference.rows(stable) (#M×3 reference) and applies that transform to the whole frame.
// `stable` holds row indices (at least 3, not collinear). `left_out`, when not empty (#F), lists
// per frame the rows without data there (occluded markers): they take no part in that frame's
// fit. Throws InputError naming the frame index on a bad frame (fewer than 3 stable rows left,
// collinear ones), or on out-of-range indices / row counts that differ.
std::vector<Positions> remove_rigid_motion(const std::vector<Positions>& frames,
                                           const Positions& reference,
                                           const std::vector<int>& stable,
                                           const RigidFitOptions& options = {},
                                           const std::vector<std::vector<int>>& left_out = {});

}  // namespace fg
