// Binary FBX 7.4 rigs with keyframed blendshape weights (Maya, MotionBuilder, Unreal, Blender).
// assimp 5.2 writes blendshapes but drops their animation, and Blender 3.4 cannot open its binary
// FBX at all (docs/interchange.md), so this writes the few FBX objects a face rig needs itself.
#pragma once

#include <filesystem>

#include "core/rig.hpp"
#include "core/weights.hpp"

namespace fg {

struct FbxWriteOptions {
  double fps = 30.0;  // key times are frame / fps; the file's frame rate
};

// Writes `rig` as binary FBX 7.4 (uncompressed arrays), atomically: one Model with the neutral's
// polygons as they are (quads stay quads), a BlendShape deformer with one BlendShapeChannel and
// one Shape geometry per shape (sparse: the vertices it moves), named after the shape; and, when
// `animation` is given (columns matched to shapes by name; shapes it lacks stay 0), one
// AnimationStack with a linear DeformPercent curve (0–100) per shape, one key per frame at
// frame / fps. Coordinates are written as they are, declared Y up, centimetres. Throws
// InputError naming `path` on a bad extension, a rig that fails validation, a non-positive fps,
// or an animation whose frames are not increasing and ≥ 0, whose values are not finite 32-bit
// floats, or whose column is not a shape of the rig.
void write_fbx(const std::filesystem::path& path, const Rig& rig,
               const Weights* animation = nullptr, const FbxWriteOptions& options = {});

}  // namespace fg
