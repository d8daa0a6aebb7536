// Blendshape weights over time: F×K with shape names (what NNLS produces and CSV stores).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fg {

struct Weights {
  std::vector<std::string> shape_names;  // #K
  std::vector<int> frame_numbers;        // #F
  Eigen::MatrixXd W;                     // #F×#K weights (usually in [0,1])

  int num_frames() const { return static_cast<int>(W.rows()); }
  int num_shapes() const { return static_cast<int>(W.cols()); }
  int find_shape(const std::string& name) const;
};

}  // namespace fg
