// Blendshape weights over time: F×K with shape names (what NNLS produces and CSV stores).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rig.hpp"

namespace fg {

struct Weights {
  std::vector<std::string> shape_names;  // #K
  std::vector<int> frame_numbers;        // #F
  Eigen::MatrixXd W;                     // #F×#K weights (usually in [0,1])
  // The spacetime cutoff the solve that made them ran with (Hz; 0: frame by frame or not known),
  // so that the stages after it solve alike (RetargetOptions::smoothing_hz's auto).
  double smoothing_hz = 0;

  int num_frames() const { return static_cast<int>(W.rows()); }
  int num_shapes() const { return static_cast<int>(W.cols()); }
  int find_shape(const std::string& name) const;
};

// The weights `w` (#F×#K_w, columns named) as #F×#K in the shape order of `rig`, matched by name:
// shapes `w` does not name stay 0. A column naming no shape of the rig is an InputError
// "<context>: weight column '<name>' is not a shape of the rig" (no prefix for an empty context).
Eigen::MatrixXd weights_in_rig_order(const Weights& w, const Rig& rig, const std::string& context);

// Checks `w` as the keys of an animation file (glTF, FBX, Maya .anim): at least one frame, frame
// numbers and shape names matching W, frames ≥ 0 and increasing, every weight a finite 32-bit
// float. Throws InputError "<context>: ..." naming the frame and shape.
void check_keyframes(const Weights& w, const std::string& context);

}  // namespace fg
