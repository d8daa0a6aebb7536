#include "core/weights.hpp"

namespace fg {

int Weights::find_shape(const std::string& name) const {
  for (size_t k = 0; k < shape_names.size(); ++k)
    if (shape_names[k] == name) return static_cast<int>(k);
  return -1;
}

}  // namespace fg
