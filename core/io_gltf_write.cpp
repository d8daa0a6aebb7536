#include "core/error.hpp"
#include "core/io_gltf.hpp"

namespace fg {
// Placeholder until the glTF writer lands.
void write_gltf(const std::filesystem::path& path, const Rig&, const Weights*,
                const GltfWriteOptions&) {
  throw InputError(path.string() + ": glTF writing is not implemented yet");
}
}  // namespace fg
