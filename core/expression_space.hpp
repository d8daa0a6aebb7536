// Comparison of expression spaces (Kim et al. 2011 §3.2, after Chuang & Bregler 2002): PCA of
// the deformed target's shapes at a region's markers, projection of the source frames on the
// kept axes, and the source frames that leave the target's range on some axis (Fig. 4).
//
// Centring: the data are centred on the mean of the target rows (the K shapes plus the neutral's
// zero row), as in ordinary PCA; the axes are the right singular vectors of the centred target
// matrix, and projections are (row − mean)·axes for target and source alike. Each axis's sign is
// fixed so that its largest-magnitude component is positive (results are deterministic).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rig.hpp"

namespace fg {

// One reason a frame is problematic: on `axis` it holds the source's extreme value, which lies
// above the target maximum (above = true) or below the target minimum.
struct AxisExcursion {
  int axis = -1;
  bool above = true;
  double value = 0;  // the source frame's projection on the axis
  double limit = 0;  // the target max (above) or min (below) it exceeds
};

struct ProblematicFrame {
  int frame = -1;                      // row of source_data
  std::vector<AxisExcursion> reasons;  // in axis order (max before min on one axis)
};

struct ExpressionSpaceOptions {
  double variance_kept = 0.95;  // fraction of the target variance the kept axes explain, (0, 1]
  // Singular values ≤ rank_tolerance × the largest are treated as zero (never kept).
  double rank_tolerance = 1e-10;
  // A source extreme must exceed the target range by more than this × the target's largest
  // absolute projection to count (rounding must not flag a frame equal to a target shape).
  double range_tolerance = 1e-9;
};

struct RegionExpressionSpace {
  std::string region;        // filled by the caller (informational)
  std::vector<int> markers;  // filled by the caller: marker indices of the region's columns

  Eigen::VectorXd mean;       // #D (= 3M) centre of the target rows
  Eigen::MatrixXd axes;       // #D×#A kept principal axes (orthonormal columns), by variance
  Eigen::VectorXd variance;   // #A variance along each kept axis (σ²/K, K+1 rows)
  double total_variance = 0;  // Σ of all axes' variances
  double variance_fraction_kept = 0;  // Σ variance / total_variance (0 when total is 0)

  Eigen::MatrixXd target_projections;      // #(K+1)×#A; row 0 the neutral, row 1+k shape k
  Eigen::VectorXd target_min, target_max;  // #A range box of the target (Fig. 4 rectangle)
  Eigen::MatrixXd source_projections;      // #F×#A
  // #F distance of each source row from the kept affine subspace (mean + span(axes)): what the
  // per-axis test cannot see. Informational, beyond the paper; accurate to ~1e-8 of the frame norm.
  Eigen::VectorXd source_residual;

  // Frames holding a per-axis source max above target_max or min below target_min (only those
  // extremes, as in the paper), deduplicated, in order of first appearance scanning axes 0..#A−1
  // (max then min): the earlier, the larger the variance of the axis that flagged it.
  std::vector<ProblematicFrame> problematic;
  // #F: true for frames in `problematic` (for plotting).
  std::vector<bool> is_problematic;

  int num_axes() const { return static_cast<int>(axes.cols()); }
};

// target_data  #K×#D marker deltas of the deformed target shapes (row k: shape k − neutral at
//              the region's markers, xyz interleaved per marker); the neutral's zero row is
//              added inside. K may be 0 and may be smaller than #D.
// source_data  #F×#D marker deltas of the source frames (frame − source neutral), same columns.
// All-zero target data give zero axes (nothing can be compared: no frame is flagged).
// Throws InputError naming "variance_kept" outside (0, 1], "target_data"/"source_data" on a
// column mismatch, zero columns or a NaN/inf.
RegionExpressionSpace compare_expression_space(const Eigen::MatrixXd& target_data,
                                               const Eigen::MatrixXd& source_data,
                                               const ExpressionSpaceOptions& options = {});

// How far a flagged frame leaves the target's range on its axis, relative to how far the target's
// extreme on that axis lies from the neutral: |value − limit| / |limit − neutral projection|
// (row 0 of target_projections). +inf when the extreme is the neutral itself (the source moves
// where no target shape goes). A few percent means the source performs an expression the target
// has, a little more strongly than the deformed target's version of it (the warp is only exact
// at the markers' rest positions), rather than one the target lacks.
double relative_excursion(const RegionExpressionSpace& space, const AxisExcursion& excursion);
// The largest relative_excursion over the frame's reasons (0 when it has none).
double relative_excursion(const RegionExpressionSpace& space, const ProblematicFrame& frame);

// #K×3M: row k = rig.deltas[k] at `vertices` (M indices), xyz per vertex. Throws InputError
// naming "vertices" on an index out of range.
Eigen::MatrixXd shape_marker_deltas(const Rig& rig, const std::vector<int>& vertices);

// #F×3M: row f = frames[f] − neutral at `rows` (M row indices into each frame and into neutral:
// vertex indices for full-mesh frames, marker rows for mocap). Throws InputError naming "rows"
// on an index out of range or "frames" on a frame with fewer rows than neutral.
Eigen::MatrixXd frame_marker_deltas(const std::vector<Positions>& frames, const Positions& neutral,
                                    const std::vector<int>& rows);

}  // namespace fg
