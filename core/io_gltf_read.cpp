#include "core/error.hpp"
#include "core/io_gltf.hpp"

namespace fg {
// Placeholder until the tinygltf reader lands.
Rig read_gltf_rig(const std::filesystem::path& path) {
  throw InputError(path.string() + ": glTF reading is not implemented yet");
}
Weights read_gltf_weights(const std::filesystem::path& path, std::optional<double>) {
  throw InputError(path.string() + ": glTF reading is not implemented yet");
}
Animation read_gltf_animation(const std::filesystem::path& path, std::optional<double>) {
  throw InputError(path.string() + ": glTF reading is not implemented yet");
}
}  // namespace fg
