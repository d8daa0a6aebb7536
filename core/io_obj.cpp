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

// The next run of non-blank characters of `line` from `pos` (empty at the end); advances `pos`.
std::string_view next_token(std::string_view line, size_t& pos) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (pos < line.size() && blank(line[pos])) ++pos;
  const size_t start = pos;
  while (pos < line.size() && !blank(line[pos])) ++pos;
  return line.substr(start, pos - start);
}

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
    size_t pos = 2;
    if (line[0] == 'v') {
      // x y z, optionally w or r g b (vertex colours): only the position is kept.
      int count = 0;
      for (std::string_view token = next_token(line, pos); !token.empty();
           token = next_token(line, pos), ++count) {
        double value = 0.0;
        if (!parse_double(token, value)) {
          throw InputError(file_line(path, line_number) + ": cannot read '" + std::string(token) +
                           "' as a number");
        }
        if (!std::isfinite(value)) {
          throw InputError(file_line(path, line_number) + ": vertex " +
                           std::to_string(scan.coordinates.size() / 3) +
                           " has a NaN or infinite coordinate");
        }
        if (count < 3) scan.coordinates.push_back(value);
      }
      if (count < 3) {
        throw InputError(file_line(path, line_number) + ": a vertex needs 3 coordinates, found " +
                         std::to_string(count));
      }
    } else if (line[0] == 'f') {
      int corners = 0;
      while (!next_token(line, pos).empty()) ++corners;
      if (corners < 3) {
        throw InputError(file_line(path, line_number) +
                         ": a face needs at least 3 corners, found " + std::to_string(corners));
      }
      scan.face_lines.push_back(line_number);
      scan.face_sizes.push_back(corners);
    }
  }
  return scan;
}

// An istream over text already in memory (tinyobjloader reads streams; no second copy).
class TextStreamBuffer : public std::streambuf {
 public:
  explicit TextStreamBuffer(const std::string& text) {
    char* begin = const_cast<char*>(text.data());  // read-only: only the get area is used
    setg(begin, begin, begin + text.size());
  }
};

}  // namespace

// What tinyobjloader's callback API reports: raw (unresolved) corner indices face by face, and
// how many vertices came before each face (negative OBJ indices count back from there). The
// callback API skips LoadObj's per-face allocations and shape building (2-3x less CPU).
struct ObjFaces {
  int vertices_seen = 0;
  std::vector<int> raw_indices;      // as written: 1-based, negative = relative, 0 = unparsable
  std::vector<int> face_sizes;       // #F
  std::vector<int> vertices_before;  // #F
};

Mesh read_obj(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  const ObjScan scan = scan_obj_text(text, path);

  tinyobj::callback_t callback;
  callback.vertex_cb = [](void* data, tinyobj::real_t, tinyobj::real_t, tinyobj::real_t,
                          tinyobj::real_t) { ++static_cast<ObjFaces*>(data)->vertices_seen; };
  callback.index_cb = [](void* data, tinyobj::index_t* indices, int count) {
    auto* faces = static_cast<ObjFaces*>(data);
    faces->face_sizes.push_back(count);
    faces->vertices_before.push_back(faces->vertices_seen);
    for (int k = 0; k < count; ++k) faces->raw_indices.push_back(indices[k].vertex_index);
  };
  ObjFaces faces;
  faces.raw_indices.reserve(scan.face_sizes.size() * 4);
  std::string warnings;
  std::string errors;
  TextStreamBuffer buffer(text);
  std::istream stream(&buffer);
  // No material reader: an OBJ's mtllib is irrelevant here and must not be searched for.
  if (!tinyobj::LoadObjWithCallback(stream, callback, &faces, nullptr, &warnings, &errors)) {
    while (!errors.empty() && errors.back() == '\n') errors.pop_back();
    throw InputError(path.string() + ": unparsable OBJ: " + errors);
  }

  const auto vertex_count = static_cast<int>(scan.coordinates.size() / 3);
  if (faces.vertices_seen != vertex_count || faces.face_sizes != scan.face_sizes) {
    throw InputError(path.string() + ": unparsable OBJ: tinyobjloader read " +
                     std::to_string(faces.vertices_seen) + " vertices and " +
                     std::to_string(faces.face_sizes.size()) + " faces where there are " +
                     std::to_string(vertex_count) + " 'v' and " +
                     std::to_string(scan.face_sizes.size()) + " 'f' lines");
  }
  if (vertex_count == 0) {
    // A binary file (a .glb or .fbx under the wrong name) has no 'v' lines either: say so.
    if (text.find('\0') != std::string::npos)
      throw InputError(path.string() + ": not an OBJ file (binary data, no 'v' lines)");
    throw InputError(path.string() + ": empty mesh (no vertices)");
  }
  if (faces.face_sizes.empty()) throw InputError(path.string() + ": empty mesh (no faces)");

  Mesh mesh;
  mesh.V = Eigen::Map<const Positions>(scan.coordinates.data(), vertex_count, 3);
  mesh.face_sizes = std::move(faces.face_sizes);
  mesh.face_vertices.resize(faces.raw_indices.size());
  size_t corner = 0;
  for (size_t f = 0; f < mesh.face_sizes.size(); ++f) {
    for (int k = 0; k < mesh.face_sizes[f]; ++k, ++corner) {
      const int raw = faces.raw_indices[corner];
      if (raw == 0) {
        throw InputError(file_line(path, scan.face_lines[f]) +
                         ": unparsable face (a vertex index is 0 or not a number)");
      }
      const int v = raw > 0 ? raw - 1 : faces.vertices_before[f] + raw;
      if (v < 0 || v >= vertex_count) {
        throw InputError(file_line(path, scan.face_lines[f]) + ": face index " +
                         std::to_string(raw) + " out of range (the mesh has " +
                         std::to_string(vertex_count) + " vertices)");
      }
      mesh.face_vertices[corner] = v;
    }
  }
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
