// Wavefront OBJ: read through tinyobjloader (double precision), write exactly (max_digits10).
#pragma once

#include <filesystem>

#include "core/mesh.hpp"

namespace fg {

// Reads positions and polygon faces (quads kept, no triangulation). Throws InputError naming the
// file (and the line, where tinyobjloader reports it) on a missing or unparsable file, an empty
// mesh, a face index out of range or a NaN/inf coordinate.
Mesh read_obj(const std::filesystem::path& path);

// Writes positions with max_digits10 significant digits (round trips exactly) and polygon faces,
// atomically (write_file_atomically).
void write_obj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace fg
