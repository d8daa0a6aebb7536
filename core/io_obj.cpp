#include "core/io_obj.hpp"

#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>
#include <string_view>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io_text.hpp"

namespace fg {
namespace {

// What our own pass over the text finds. tinyobjloader's number parser is not correctly rounded
// (so max_digits10 text would not round trip), reads garbage as 0 and drops short faces
// silently; this pass parses the coordinates exactly and remembers the line of every face so
// that errors can name it.
struct ObjScan {
  std::vector<double> coordinates;  // 3 per vertex
  std::vector<int> face_lines;      // #F 1-based line numbers
  std::vector<int> face_sizes;      // #F corner counts
};

ObjScan scan_obj_text(std::string_view text, const std::filesystem::path& path) {
  ObjScan scan;
  scan.coordinates.reserve(text.size() / 12);
  int line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.size() < 2 || (line[1] != ' ' && line[1] != '\t')) continue;
    if (line[0] == 'v') {
      const std::vector<std::string_view> tokens = split_whitespace(line.substr(2));
      // x y z, optionally w or r g b (vertex colours): only the position is kept.
      if (tokens.size() < 3) {
        throw InputError(file_line(path, line_number) + ": a vertex needs 3 coordinates, found " +
                         std::to_string(tokens.size()));
      }
      for (size_t i = 0; i < tokens.size(); ++i) {
        double value = 0.0;
        if (!parse_double(tokens[i], value)) {
          throw InputError(file_line(path, line_number) + ": cannot read '" +
                           std::string(tokens[i]) + "' as a number");
        }
        if (!std::isfinite(value)) {
          throw InputError(file_line(path, line_number) + ": vertex " +
                           std::to_string(scan.coordinates.size() / 3) +
                           " has a NaN or infinite coordinate");
        }
        if (i < 3) scan.coordinates.push_back(value);
      }
    } else if (line[0] == 'f') {
      const size_t corners = split_whitespace(line.substr(2)).size();
      if (corners < 3) {
        throw InputError(file_line(path, line_number) +
                         ": a face needs at least 3 corners, found " + std::to_string(corners));
      }
      scan.face_lines.push_back(line_number);
      scan.face_sizes.push_back(static_cast<int>(corners));
    }
  }
  return scan;
}

}  // namespace

Mesh read_obj(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  const ObjScan scan = scan_obj_text(text, path);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warnings;
  std::string errors;
  std::istringstream stream(text);
  // No material reader: an OBJ's mtllib is irrelevant here and must not be searched for.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &errors, &stream, nullptr,
                        /*triangulate=*/false)) {
    while (!errors.empty() && errors.back() == '\n') errors.pop_back();
    throw InputError(path.string() + ": unparsable OBJ: " + errors);
  }

  Mesh mesh;
  const Eigen::Index vertex_count = static_cast<Eigen::Index>(scan.coordinates.size() / 3);
  if (static_cast<Eigen::Index>(attrib.vertices.size() / 3) != vertex_count) {
    throw InputError(path.string() + ": unparsable OBJ: tinyobjloader read " +
                     std::to_string(attrib.vertices.size() / 3) + " vertices where there are " +
                     std::to_string(vertex_count) + " 'v' lines");
  }
  mesh.V = Eigen::Map<const Positions>(scan.coordinates.data(), vertex_count, 3);

  const size_t face_count = scan.face_sizes.size();
  mesh.face_sizes.reserve(face_count);
  mesh.face_vertices.reserve(face_count * 4);
  size_t face = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    size_t corner = 0;
    for (const unsigned char size_byte : shape.mesh.num_face_vertices) {
      if (face >= face_count) {
        throw InputError(path.string() + ": unparsable OBJ: more faces than 'f' lines");
      }
      const int size = scan.face_sizes[face];
      // num_face_vertices is a byte: compare modulo 256 and trust our own count.
      if (static_cast<unsigned char>(size) != size_byte) {
        throw InputError(file_line(path, scan.face_lines[face]) +
                         ": unparsable face (tinyobjloader read " + std::to_string(size_byte) +
                         " corners)");
      }
      for (int k = 0; k < size; ++k, ++corner) {
        const int v = shape.mesh.indices[corner].vertex_index;
        if (v < 0 || v >= vertex_count) {
          throw InputError(file_line(path, scan.face_lines[face]) + ": face index " +
                           std::to_string(v >= 0 ? v + 1 : v) + " out of range (the mesh has " +
                           std::to_string(vertex_count) + " vertices)");
        }
        mesh.face_vertices.push_back(v);
      }
      mesh.face_sizes.push_back(size);
      ++face;
    }
  }
  if (face != face_count) {
    throw InputError(path.string() + ": unparsable OBJ: tinyobjloader read " +
                     std::to_string(face) + " faces where there are " + std::to_string(face_count) +
                     " 'f' lines");
  }
  if (vertex_count == 0) throw InputError(path.string() + ": empty mesh (no vertices)");
  if (face_count == 0) throw InputError(path.string() + ": empty mesh (no faces)");
  return mesh;
}

std::string obj_text(const Mesh& mesh) {
  std::string out;
  out.reserve(static_cast<size_t>(mesh.V.rows()) * 64 + mesh.face_vertices.size() * 8);
  out += "# facegraph\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    out += "v ";
    append_double(out, mesh.V(i, 0));
    out += ' ';
    append_double(out, mesh.V(i, 1));
    out += ' ';
    append_double(out, mesh.V(i, 2));
    out += '\n';
  }
  size_t corner = 0;
  for (const int size : mesh.face_sizes) {
    out += 'f';
    for (int k = 0; k < size; ++k, ++corner) {
      out += ' ';
      out += std::to_string(mesh.face_vertices[corner] + 1);
    }
    out += '\n';
  }
  return out;
}

void write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  mesh.validate(path.string());
  write_file_atomically(path, obj_text(mesh));
}

}  // namespace fg
