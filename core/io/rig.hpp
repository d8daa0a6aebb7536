// Blendshape rigs from and to files: a folder of OBJs, glTF 2.0 morph targets, FBX/DAE (assimp).
#pragma once

#include <filesystem>

#include "core/rig.hpp"

namespace fg {

// A neutral OBJ plus one OBJ per shape in `shapes_folder` (every *.obj there; the shape name is
// the file stem; shapes sorted by name for determinism). Files are read in parallel. Throws
// InputError naming the file whose vertex count or faces differ from the neutral's, and naming the
// folder when it is missing or holds no OBJ.
Rig read_rig_obj_folder(const std::filesystem::path& neutral_obj,
                        const std::filesystem::path& shapes_folder);

// Any rig source, chosen by what `path` is:
//   a folder      FOLDER/neutral.obj + FOLDER/shapes/*.obj (or, without shapes/, every other
//                 *.obj beside neutral.obj)
//   .gltf / .glb  read_gltf_rig (core/io/gltf.hpp)
//   anything else read_assimp_rig (core/io/assimp.hpp: .fbx, .dae, ...)
// plus the rig description beside it when present (rig_description_path: FOLDER/rig.json, or
// NAME.rig.json beside NAME.glb / NAME.fbx; core/rig_description.hpp).
Rig read_rig(const std::filesystem::path& path);

// read_rig without the description: the rig's shapes as its file has them, whatever the
// description beside it holds (an editor of a broken description still lists the shapes).
Rig read_rig_geometry(const std::filesystem::path& path);

// Sets rig.description from the file rig_description_path(rig_path) when it exists (its shape
// names checked against the rig's).
void read_rig_description_beside(const std::filesystem::path& rig_path, Rig& rig);

// Writes FOLDER/neutral.obj and FOLDER/shapes/NAME.obj (full positions) atomically, and
// FOLDER/rig.json when the rig's description is not empty (else removes an older one). Throws
// InputError naming the shape whose name cannot be a file name.
void write_rig_obj_folder(const std::filesystem::path& folder, const Rig& rig);

}  // namespace fg
