// glTF 2.0 rigs and weight animations: morph targets (POSITION deltas) named by
// mesh.extras.targetNames, animations on the "weights" path.
#pragma once

#include <filesystem>
#include <optional>

#include "core/animation.hpp"
#include "core/rig.hpp"
#include "core/weights.hpp"

namespace fg {

// Reads the first mesh that has morph targets (else the first mesh): all its triangle primitives
// merged into one neutral, each target a named shape (names from mesh.extras.targetNames, else
// "target_<k>"). Node transforms are not applied. Throws InputError naming the file and the
// mesh/primitive/accessor on a missing file, a parse error, no mesh, a primitive without
// POSITION, a non-triangle primitive or an accessor that does not fit its buffer.
Rig read_gltf_rig(const std::filesystem::path& path);

// Reads the first animation channel on the "weights" path of the rig's node: one row per key
// (LINEAR, STEP and CUBICSPLINE values), shape names from the rig's targetNames, frame numbers
// round(time · fps) where fps is `fps` if given, else the animation's extras.fps, else the key
// spacing. Throws InputError naming the file when there is no such animation.
Weights read_gltf_weights(const std::filesystem::path& path, std::optional<double> fps = {});

// The rig of `path` evaluated at every key of its weights animation: a FullMesh Animation.
Animation read_gltf_animation(const std::filesystem::path& path, std::optional<double> fps = {});

struct GltfWriteOptions {
  enum class Interpolation { Linear, Step };
  Interpolation interpolation = Interpolation::Linear;
  // .gltf only: write the buffer as a separate NAME.bin beside the file instead of a base64
  // data URI inside it. (.glb always embeds the buffer in its BIN chunk.)
  bool separate_buffer = false;
  // Store a morph target as a sparse accessor (only the vertices it moves) when that is smaller:
  // facial shapes are local, so the ICT rig's .glb shrinks several times.
  bool sparse_targets = true;
  double fps = 30.0;  // key times are frame / fps
};

// Writes `rig` as glTF 2.0 (.glb binary or .gltf text, by the extension): one node, one mesh
// with the neutral triangulated (glTF has no quads), one morph target per shape (POSITION deltas
// as float32, accessor min/max set), mesh.extras.targetNames, and, when `animation` is given
// (columns matched to shapes by name; shapes it lacks stay 0), a weights animation. Every file
// is written atomically. Throws InputError naming `path` on a bad extension or an animation
// column that is not a shape of the rig.
void write_gltf(const std::filesystem::path& path, const Rig& rig,
                const Weights* animation = nullptr, const GltfWriteOptions& options = {});

}  // namespace fg
