// Wavefront OBJ: read in one pass (numbers correctly rounded), write exactly.
#pragma once

#include <filesystem>
#include <string>

#include "core/mesh.hpp"

namespace fg {

// Reads positions and polygon faces (quads kept, no triangulation; groups are merged in file
// order; normals, UVs and materials are ignored). Coordinates are parsed correctly rounded, so a
// file written by write_obj reads back bit-exact. Throws InputError naming the file (and the line
// where there is one) on a missing or unparsable file, an empty mesh, a face index out of range
// or a NaN/inf coordinate.
Mesh read_obj(const std::filesystem::path& path);
// The positions of read_obj(path) alone, after the same checks (faces are read and checked but
// not kept): what a frame of an OBJ sequence needs.
Positions read_obj_positions(const std::filesystem::path& path);

// The OBJ text of `mesh`: every coordinate in the shortest form that reads back exactly (at most
// max_digits10 significant digits), faces 1-based.
std::string obj_text(const Mesh& mesh);

// Validates `mesh` (InputError naming `path`) and writes obj_text atomically
// (write_file_atomically).
void write_obj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace fg
