#include "core/weights.hpp"

#include <cmath>

#include "core/error.hpp"

namespace fg {

int Weights::find_shape(const std::string& name) const {
  for (size_t k = 0; k < shape_names.size(); ++k)
    if (shape_names[k] == name) return static_cast<int>(k);
  return -1;
}

Eigen::MatrixXd weights_in_rig_order(const Weights& w, const Rig& rig, const std::string& context) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(w.num_frames(), rig.num_shapes());
  for (int j = 0; j < w.num_shapes(); ++j) {
    const std::string& name = w.shape_names[static_cast<size_t>(j)];
    const int k = rig.find_shape(name);
    if (k < 0)
      throw InputError((context.empty() ? "" : context + ": ") + "weight column '" + name +
                       "' is not a shape of the rig");
    W.col(k) = w.W.col(j);
  }
  return W;
}

void check_keyframes(const Weights& w, const std::string& context) {
  if (w.W.rows() == 0) throw InputError(context + ": a weights animation needs frames and shapes");
  if (w.frame_numbers.size() != static_cast<size_t>(w.W.rows()) ||
      w.shape_names.size() != static_cast<size_t>(w.W.cols()))
    throw InputError(context + ": the weights' frame numbers or shape names do not match W");
  for (Eigen::Index f = 0; f < w.W.rows(); ++f)
    for (Eigen::Index c = 0; c < w.W.cols(); ++c)
      if (!std::isfinite(static_cast<float>(w.W(f, c))))
        throw InputError(context + ": the weight of '" + w.shape_names[static_cast<size_t>(c)] +
                         "' at frame " + std::to_string(w.frame_numbers[static_cast<size_t>(f)]) +
                         " is NaN, infinite or beyond a 32-bit float");
  for (size_t f = 0; f < w.frame_numbers.size(); ++f)
    if (w.frame_numbers[f] < 0 || (f > 0 && w.frame_numbers[f] <= w.frame_numbers[f - 1]))
      throw InputError(context + ": frame numbers must be ≥ 0 and increasing (frame " +
                       std::to_string(w.frame_numbers[f]) + ")");
}

}  // namespace fg
