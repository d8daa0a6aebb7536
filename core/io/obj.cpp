#include "core/io/obj.hpp"

#include <cmath>
#include <cstring>
#include <string_view>

#include "core/error.hpp"
#include "core/fresh_memory.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/fast_decimal.hpp"
#include "core/io/text.hpp"

namespace fg {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// The vertex index of the face corner at p (v, v/vt, v//vn or v/vt/vn: the number before the
// first '/'), read by take_digits where it is up to 9 plain digits (what writers emit) and by
// parse_int otherwise (a sign, more digits). Returns where the number ends, or null if it is none.
const char* read_corner(const char* p, const char* end, int& raw) {
  auto ends_number = [&](const char* q) {
    return q == end || *q == '/' || is_blank(*q) || *q == '\n';
  };
  std::uint64_t value = 0;
  const char* q = take_digits(p, end, value);
  if (q > p && q - p <= 9 && ends_number(q)) {
    raw = static_cast<int>(value);
    return q;
  }
  q = p;
  while (!ends_number(q)) ++q;
  return parse_int(std::string_view(p, static_cast<size_t>(q - p)), raw) ? q : nullptr;
}

// One pass over the text: positions parsed correctly rounded with from_chars (so max_digits10
// text round-trips), faces as written (a corner's vertex index is the number before its first
// '/'; negative indices count back from the vertices read so far), and the line of every face so
// that errors can name it. Comments, groups, normals, UVs, materials and other statements are
// skipped.
struct ObjScan {
  std::vector<double> coordinates;   // 3 per vertex
  std::vector<int> face_sizes;       // #F corner counts
  std::vector<int> corners;          // Σ face_sizes: vertex indices as written (1-based, < 0)
  std::vector<int> vertices_before;  // #F vertices read before each face (for negative indices)
  std::vector<int> face_lines;       // #F 1-based line numbers
};

// Fills `scan` (cleared first; its capacity is kept, see read_obj).
void scan_obj_text(std::string_view text, const std::filesystem::path& path, ObjScan& scan) {
  scan.coordinates.clear();
  scan.face_sizes.clear();
  scan.corners.clear();
  scan.vertices_before.clear();
  scan.face_lines.clear();
  scan.coordinates.reserve(text.size() / 12);
  int line_number = 0;
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  // The token at p (for messages): up to the next blank or line end.
  auto token_at = [&](const char* q) {
    const char* t = q;
    while (t < end && !is_blank(*t) && *t != '\n') ++t;
    return std::string(q, t);
  };
  auto skip_blanks = [&](const char* q) {
    while (q < end && is_blank(*q)) ++q;
    return q;
  };
  auto at_line_end = [&](const char* q) { return q == end || *q == '\n'; };
  while (p < end) {
    ++line_number;
    p = skip_blanks(p);
    const char kind = p + 1 < end && (p[1] == ' ' || p[1] == '\t') ? *p : '\0';
    if (kind == 'v') {
      // x y z, optionally w or r g b (vertex colours): only the position is kept.
      int count = 0;
      for (p = skip_blanks(p + 2); !at_line_end(p); p = skip_blanks(p), ++count) {
        double value = 0.0;
        const char* after = parse_double_prefix(p, end, value);
        if (!after || !(after == end || is_blank(*after) || *after == '\n')) {
          throw InputError(file_line(path, line_number) + ": cannot read '" + token_at(p) +
                           "' as a number");
        }
        if (!std::isfinite(value)) {
          throw InputError(file_line(path, line_number) + ": vertex " +
                           std::to_string(scan.coordinates.size() / 3) +
                           " has a NaN or infinite coordinate");
        }
        if (count < 3) scan.coordinates.push_back(value);
        p = after;
      }
      if (count < 3) {
        throw InputError(file_line(path, line_number) + ": a vertex needs 3 coordinates, found " +
                         std::to_string(count));
      }
    } else if (kind == 'f') {
      int corners = 0;
      for (p = skip_blanks(p + 2); !at_line_end(p); p = skip_blanks(p), ++corners) {
        // v, v/vt, v//vn or v/vt/vn: the vertex index is the number before the first '/'.
        int raw = 0;
        const char* digits_end = read_corner(p, end, raw);
        if (!digits_end || raw == 0) {
          throw InputError(file_line(path, line_number) +
                           ": unparsable face (a vertex index is 0 or not a number)");
        }
        scan.corners.push_back(raw);
        p = digits_end;
        while (p < end && !is_blank(*p) && *p != '\n') ++p;  // the /vt/vn part
      }
      if (corners < 3) {
        throw InputError(file_line(path, line_number) +
                         ": a face needs at least 3 corners, found " + std::to_string(corners));
      }
      scan.face_lines.push_back(line_number);
      scan.face_sizes.push_back(corners);
      scan.vertices_before.push_back(static_cast<int>(scan.coordinates.size() / 3));
    }
    // The rest of the line (other statements, comments) is skipped; a v or f line's parse
    // stopped at its end, where no search is needed.
    const void* newline =
        p < end && *p == '\n' ? p : std::memchr(p, '\n', static_cast<size_t>(end - p));
    p = newline ? static_cast<const char*>(newline) + 1 : end;
  }
}

// The text and the scan of the last file this thread read, kept for the next one: the memory a
// read takes is then only the mesh's own, where fresh buffers every time cost more in page faults
// than the parsing itself (an ICT frame: 4.7 ms against 0.75 ms). Buffers past kKeptBytes are
// released after use, so one giant file does not pin its memory.
constexpr size_t kKeptBytes = size_t{64} << 20;
struct ObjScratch {
  std::string text;
  ObjScan scan;
  void release_if_large() {
    if (text.capacity() > kKeptBytes) *this = ObjScratch{};
  }
};
thread_local ObjScratch scratch;

// Reads and checks `path` into this thread's scratch (read_obj's checks) and returns what
// `build` makes of the scan, whose corners are then 0-based, and the vertex count.
template <class Build>
auto read_checked(const std::filesystem::path& path, Build build) {
  struct Release {
    ~Release() { scratch.release_if_large(); }
  } release;
  read_file_into(path, scratch.text);
  const std::string& text = scratch.text;
  ObjScan& scan = scratch.scan;
  scan_obj_text(text, path, scan);
  const auto vertex_count = static_cast<int>(scan.coordinates.size() / 3);
  if (vertex_count == 0) {
    // A binary file (a .glb or .fbx under the wrong name) has no 'v' lines either: say so.
    if (text.find('\0') != std::string::npos)
      throw InputError(path.string() + ": not an OBJ file (binary data, no 'v' lines)");
    throw InputError(path.string() + ": empty mesh (no vertices)");
  }
  if (scan.face_sizes.empty()) throw InputError(path.string() + ": empty mesh (no faces)");
  size_t corner = 0;
  for (size_t f = 0; f < scan.face_sizes.size(); ++f)
    for (int k = 0; k < scan.face_sizes[f]; ++k, ++corner) {
      const int raw = scan.corners[corner];
      const int v = raw > 0 ? raw - 1 : scan.vertices_before[f] + raw;
      if (v < 0 || v >= vertex_count) {
        throw InputError(file_line(path, scan.face_lines[f]) + ": face index " +
                         std::to_string(raw) + " out of range (the mesh has " +
                         std::to_string(vertex_count) + " vertices)");
      }
      scan.corners[corner] = v;
    }
  return build(static_cast<const ObjScan&>(scan), vertex_count);
}

Positions positions_of(const ObjScan& scan, int vertex_count) {
  Positions V(vertex_count, 3);
  const size_t bytes = static_cast<size_t>(V.size()) * sizeof(double);
  prepare_fresh_memory(V.data(), bytes);  // a frame is kept: its pages are fresh
  std::memcpy(V.data(), scan.coordinates.data(), bytes);
  return V;
}

}  // namespace

Mesh read_obj(const std::filesystem::path& path) {
  return read_checked(path, [](const ObjScan& scan, int vertex_count) {
    Mesh mesh;
    mesh.V = positions_of(scan, vertex_count);
    mesh.face_sizes = scan.face_sizes;
    mesh.face_vertices = scan.corners;
    return mesh;
  });
}

Positions read_obj_positions(const std::filesystem::path& path) {
  return read_checked(path, positions_of);
}

std::string obj_text(const Mesh& mesh) {
  std::string out;
  out.reserve(static_cast<size_t>(mesh.V.rows()) * 64 + mesh.face_vertices.size() * 8);
  prepare_fresh_memory(out.data(), out.capacity());  // written nearly in full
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
