// Rigs from FBX, Collada (DAE) and the other formats assimp imports: blendshapes are the
// aiAnimMesh entries of a mesh.
#pragma once

#include <filesystem>

#include "core/rig.hpp"

namespace fg {

// Reads the mesh with the most blendshapes (ties: the first), keeping its polygons (no
// triangulation); each aiAnimMesh becomes a shape named after aiAnimMesh::mName (else
// "shape_<k>"). The per-corner vertices assimp makes for FBX/DAE are welded back where they agree
// in the neutral and in every shape. Node transforms are not applied. Throws InputError naming
// the file on an import failure, a file without meshes, a blendshape whose vertex count differs
// from its mesh's, or a Collada file whose morph controllers assimp 5.2 drops (a known bug of its
// Collada parser).
Rig read_assimp_rig(const std::filesystem::path& path);

}  // namespace fg
