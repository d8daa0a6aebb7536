#include "core/io_assimp.hpp"

#include "core/error.hpp"

namespace fg {
// Placeholder until the assimp reader lands.
Rig read_assimp_rig(const std::filesystem::path& path) {
  throw InputError(path.string() + ": assimp reading is not implemented yet");
}
}  // namespace fg
