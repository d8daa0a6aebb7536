// Head motion removed with the face's expression taken into account. remove_rigid_motion fits
// each frame's stable markers (nose bridge, eye corners) onto the neutral, as if they never
// moved; but the eye corners move in a blink or a squint and the nose bridge in a sneer, and that
// motion is then read as head motion and taken out of every marker, so the expression that
// caused it is under-read. Here each frame's stable markers are fitted onto where the rig's
// current expression puts them (neutral + B·w), the weights are solved again on the frames so
// stabilised, and so on until the frames stop moving.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh.hpp"
#include "core/rig_description.hpp"
#include "core/shape_weights.hpp"

namespace fg {

struct ExpressionStabilisation {
  std::vector<Positions> frames;  // #F, each #M×3, head motion removed
  int rounds = 0;                 // fits after the plain one
  double last_change = 0;         // largest per-frame RMS move of the markers in the last round
  bool converged = false;         // last_change fell below the tolerance within max_rounds
};

struct ExpressionStabilisationOptions {
  int max_rounds = 50;  // the rounds converge linearly (the ICT capture: by about 0.8 a round)
  // Stop when no frame's markers move by more than this fraction of the neutral's size (RMS
  // distance of its markers from their centroid) in a round.
  double tolerance = 1e-6;
};

// captured  #F frames, each #M×3, as recorded (head motion in);
// neutral   #M×3 the neutral capture, the head frame the result is in;
// stable    row indices of the stable markers (at least 3, not collinear);
// left_out  #F (or empty): per frame, the rows without data there (no part in fit or solve);
// B         #3M×#K the rig's marker deltas (row 3m+c: marker m, coordinate c), in the capture's
//           space; relations #K its limits and relations; options the weight solve's.
// Round 0 is remove_rigid_motion onto the neutral. Throws InputError as remove_rigid_motion does
// (naming the frame).
ExpressionStabilisation stabilise_with_expression(
    const std::vector<Positions>& captured, const Positions& neutral,
    const std::vector<int>& stable, const std::vector<std::vector<int>>& left_out,
    const Eigen::MatrixXd& B, const ShapeRelations& relations, const WeightSolveOptions& options,
    const ExpressionStabilisationOptions& stabilisation = {});

}  // namespace fg
