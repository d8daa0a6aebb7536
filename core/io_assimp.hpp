// Rigs from FBX, Collada (DAE) and the other formats assimp imports: blendshapes are the
// aiAnimMesh entries of a mesh.
#pragma once

#include <filesystem>

#include "core/rig.hpp"

namespace fg {

// Reads the mesh with the most blendshapes (ties: the first), keeping its polygons (no
// triangulation); each aiAnimMesh becomes a shape named after aiAnimMesh::mName (else
// "shape_<k>"). Throws InputError naming the file on an import failure, a file without meshes,
// or a blendshape whose vertex count differs from its mesh's.
Rig read_assimp_rig(const std::filesystem::path& path);

}  // namespace fg
