#include "core/weights.hpp"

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

}  // namespace fg
