// glTF 2.0 writer. The JSON is built with nlohmann (tinygltf's writer cannot target our atomic
// files and hides the exact layout the Khronos validator checks: one accessor per buffer view,
// tightly packed, 4-byte aligned, min/max where the spec requires them).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/error.hpp"
#include "core/fresh_memory.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// The binary buffer and the bufferViews/accessors that describe it, built side by side.
class BufferBuilder {
 public:
  // Appends float32 data as one tightly packed buffer view and an accessor over it. `min_max`
  // adds the per-component bounds (required for POSITION and animation input).
  int add_floats(const std::vector<float>& values, int components, const char* type,
                 std::optional<int> target, bool min_max) {
    const int view = add_view(values.data(), values.size() * sizeof(float), target);
    ordered_json accessor = {{"bufferView", view},
                             {"componentType", kFloat},
                             {"count", values.size() / static_cast<size_t>(components)},
                             {"type", type}};
    if (min_max) {
      std::vector<float> lo(static_cast<size_t>(components), std::numeric_limits<float>::max());
      std::vector<float> hi(static_cast<size_t>(components), std::numeric_limits<float>::lowest());
      for (size_t i = 0; i < values.size(); ++i) {
        const size_t c = i % static_cast<size_t>(components);
        lo[c] = std::min(lo[c], values[i]);
        hi[c] = std::max(hi[c], values[i]);
      }
      // float → double is exact, so the JSON bounds equal the stored float32 values.
      accessor["min"] = std::vector<double>(lo.begin(), lo.end());
      accessor["max"] = std::vector<double>(hi.begin(), hi.end());
    }
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size()) - 1;
  }

  // A VEC3 float accessor stored sparsely: only the non-zero rows (indices + values), over an
  // implicit array of zeros. min/max cover the whole array, zeros included.
  int add_sparse_vec3(const std::vector<float>& values) {
    const size_t count = values.size() / 3;
    std::vector<uint32_t> rows;
    std::vector<float> kept;
    std::array<float, 3> lo{0, 0, 0};
    std::array<float, 3> hi{0, 0, 0};
    for (size_t r = 0; r < count; ++r) {
      if (values[3 * r] == 0 && values[3 * r + 1] == 0 && values[3 * r + 2] == 0) continue;
      rows.push_back(static_cast<uint32_t>(r));
      for (size_t c = 0; c < 3; ++c) {
        kept.push_back(values[3 * r + c]);
        lo[c] = std::min(lo[c], values[3 * r + c]);
        hi[c] = std::max(hi[c], values[3 * r + c]);
      }
    }
    ordered_json accessor = {{"componentType", kFloat},
                             {"count", count},
                             {"type", "VEC3"},
                             {"min", std::vector<double>(lo.begin(), lo.end())},
                             {"max", std::vector<double>(hi.begin(), hi.end())}};
    // No rows at all: an accessor without a buffer view is all zeros by definition.
    if (!rows.empty()) {
      const int index_view = add_view(rows.data(), rows.size() * sizeof(uint32_t), std::nullopt);
      const int value_view = add_view(kept.data(), kept.size() * sizeof(float), std::nullopt);
      accessor["sparse"] = {
          {"count", rows.size()},
          {"indices", {{"bufferView", index_view}, {"componentType", kUnsignedInt}}},
          {"values", {{"bufferView", value_view}}}};
    }
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size()) - 1;
  }

  int add_indices(const std::vector<uint32_t>& indices) {
    const auto [lo, hi] = std::minmax_element(indices.begin(), indices.end());
    const int view =
        add_view(indices.data(), indices.size() * sizeof(uint32_t), kElementArrayBuffer);
    accessors_.push_back({{"bufferView", view},
                          {"componentType", kUnsignedInt},
                          {"count", indices.size()},
                          {"type", "SCALAR"},
                          {"min", {*lo}},
                          {"max", {*hi}}});
    return static_cast<int>(accessors_.size()) - 1;
  }

  // Room for `size` bytes in all, resident at once: growing by doubling would copy the shapes'
  // MBs into fresh memory each time.
  void reserve(size_t size) {
    bytes_.reserve(size);
    prepare_fresh_memory(bytes_.data(), size);
  }

  const std::string& bytes() const { return bytes_; }
  ordered_json& views() { return views_; }
  ordered_json& accessors() { return accessors_; }

 private:
  int add_view(const void* data, size_t size, std::optional<int> target) {
    // Every component here is 4 bytes; padding keeps each view 4-byte aligned regardless.
    while (bytes_.size() % 4 != 0) bytes_.push_back('\0');
    ordered_json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target) view["target"] = *target;
    bytes_.append(static_cast<const char*>(data), size);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size()) - 1;
  }

  std::string bytes_;
  ordered_json views_ = ordered_json::array();
  ordered_json accessors_ = ordered_json::array();
};

// glTF stores 32-bit floats: a finite double beyond ±3.4e38 (a coordinate of 1e300) would become
// inf in the file, so it is an error naming the element (`what`: "the neutral", "shape 'X'").
std::vector<float> to_float32(const Positions& P, const fs::path& path, const std::string& what) {
  std::vector<float> out(static_cast<size_t>(P.size()));
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int a = 0; a < 3; ++a) {
      const float v = static_cast<float>(P(i, a));
      if (!std::isfinite(v)) {
        char value[32];
        std::snprintf(value, sizeof value, "%.17g", P(i, a));
        throw InputError(path.string() + ": " + what + " vertex " + std::to_string(i) +
                         " coordinate " + "xyz"[a] + " = " + value +
                         " does not fit glTF's 32-bit float (or is not finite)");
      }
      out[static_cast<size_t>(i * 3 + a)] = v;
    }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 2]);
    out += alphabet[(chunk >> 18) & 63];
    out += alphabet[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return out;
}

// A relative URI for a file name: RFC 3986 unreserved characters as they are, the rest
// percent-encoded (a space in "my face.bin" would make the URI invalid).
std::string uri_for(const std::string& file_name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : file_name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

void append_u32(std::string& out, uint32_t value) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((value >> (8 * b)) & 0xFF));
}

// GLB container: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros.
std::string glb_container(std::string json_text, const std::string& bin) {
  while (json_text.size() % 4 != 0) json_text.push_back(' ');
  const size_t bin_padded = (bin.size() + 3) / 4 * 4;
  const size_t total = 12 + 8 + json_text.size() + (bin.empty() ? 0 : 8 + bin_padded);
  std::string out;
  out.reserve(total);  // the shapes' MBs: one allocation, resident at once, one copy
  prepare_fresh_memory(out.data(), total);
  append_u32(out, 0x46546C67);  // "glTF"
  append_u32(out, 2);
  append_u32(out, static_cast<uint32_t>(total));
  append_u32(out, static_cast<uint32_t>(json_text.size()));
  append_u32(out, 0x4E4F534A);  // "JSON"
  out += json_text;
  if (!bin.empty()) {
    append_u32(out, static_cast<uint32_t>(bin_padded));
    append_u32(out, 0x004E4942);  // "BIN\0"
    out += bin;
    out.append(bin_padded - bin.size(), '\0');
  }
  return out;
}

// The binary buffer's size at most: dense float32 positions for the neutral and every shape,
// `indices` triangle corners, `frames` keyframes of every weight (sparse targets only take less;
// views are padded to 4 bytes).
size_t buffer_bytes(const Rig& rig, size_t indices, size_t frames) {
  const size_t shapes = static_cast<size_t>(rig.num_shapes());
  return 4 * (static_cast<size_t>(rig.neutral.V.size()) * (1 + shapes) + indices +
              frames * (1 + shapes)) +
         4 * (4 + 2 * shapes);
}

// Rows of `animation` as #F×#K weights in the rig's shape order (shapes it lacks stay 0).
std::vector<float> animation_values(const Rig& rig, const Weights& animation,
                                    const fs::path& path) {
  const Eigen::MatrixXd W = weights_in_rig_order(animation, rig, path.string() + ": animation");
  std::vector<float> values(static_cast<size_t>(W.size()));
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), W.rows(), W.cols()) = W.cast<float>();
  return values;
}

}  // namespace

void write_gltf(const fs::path& path, const Rig& rig, const Weights* animation,
                const GltfWriteOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".gltf" && ext != ".glb")
    throw InputError(path.string() + ": a glTF file must end in .gltf or .glb");
  rig.validate(path.string());
  if (!(options.fps > 0.0)) throw InputError(path.string() + ": fps must be positive");
  if (animation) {
    if (rig.num_shapes() == 0)
      throw InputError(path.string() + ": a weights animation needs frames and shapes");
    check_keyframes(*animation, path.string());
  }

  BufferBuilder buffer;
  const Triangles T = rig.neutral.triangulate();
  buffer.reserve(buffer_bytes(rig, static_cast<size_t>(T.size()),
                              animation ? animation->frame_numbers.size() : 0));
  const int position = buffer.add_floats(to_float32(rig.neutral.V, path, "the neutral"), 3, "VEC3",
                                         kArrayBuffer, true);
  std::vector<uint32_t> indices(T.data(), T.data() + T.size());
  const int index_accessor = buffer.add_indices(indices);

  ordered_json primitive = {
      {"attributes", {{"POSITION", position}}}, {"indices", index_accessor}, {"mode", 4}};
  ordered_json mesh = {{"name", "face"}};
  if (rig.num_shapes() > 0) {
    ordered_json targets = ordered_json::array();
    for (size_t k = 0; k < rig.deltas.size(); ++k) {
      const Positions& delta = rig.deltas[k];
      const std::vector<float> values =
          to_float32(delta, path, "shape '" + rig.shape_names[k] + "'");
      // Sparse pays off below ~3/4 moving vertices (16 bytes per stored row against 12 per row).
      size_t moving = 0;
      for (size_t r = 0; r < values.size() / 3; ++r)
        moving += values[3 * r] != 0 || values[3 * r + 1] != 0 || values[3 * r + 2] != 0;
      const bool sparse = options.sparse_targets && 4 * moving < 3 * (values.size() / 3);
      targets.push_back(
          {{"POSITION", sparse ? buffer.add_sparse_vec3(values)
                               : buffer.add_floats(values, 3, "VEC3", kArrayBuffer, true)}});
    }
    primitive["targets"] = std::move(targets);
    mesh["weights"] = std::vector<double>(static_cast<size_t>(rig.num_shapes()), 0.0);
    mesh["extras"] = {{"targetNames", rig.shape_names}};
  }
  mesh["primitives"] = ordered_json::array({std::move(primitive)});

  ordered_json root;
  root["asset"] = {{"version", "2.0"}, {"generator", "facegraph"}};
  root["scene"] = 0;
  root["scenes"] = ordered_json::array({{{"nodes", {0}}}});
  root["nodes"] = ordered_json::array({{{"name", "face"}, {"mesh", 0}}});
  root["meshes"] = ordered_json::array({std::move(mesh)});
  if (animation) {
    std::vector<float> times;
    for (int frame : animation->frame_numbers)
      times.push_back(static_cast<float>(frame / options.fps));
    for (size_t f = 1; f < times.size(); ++f) {
      if (!(times[f] > times[f - 1]))
        throw InputError(path.string() + ": frames " +
                         std::to_string(animation->frame_numbers[f - 1]) + " and " +
                         std::to_string(animation->frame_numbers[f]) +
                         " fall on the same float32 time");
    }
    const int input = buffer.add_floats(times, 1, "SCALAR", std::nullopt, true);
    const int output = buffer.add_floats(animation_values(rig, *animation, path), 1, "SCALAR",
                                         std::nullopt, false);
    const char* interpolation =
        options.interpolation == GltfWriteOptions::Interpolation::Step ? "STEP" : "LINEAR";
    root["animations"] = ordered_json::array(
        {{{"name", "weights"},
          {"channels",
           ordered_json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
          {"samplers",
           ordered_json::array(
               {{{"input", input}, {"output", output}, {"interpolation", interpolation}}})},
          {"extras", {{"fps", options.fps}}}}});
  }
  ordered_json gltf_buffer = {{"byteLength", buffer.bytes().size()}};
  if (ext == ".gltf") {
    if (options.separate_buffer) {
      const fs::path bin = fs::path(path).replace_extension(".bin");
      write_file_atomically(bin, buffer.bytes());
      gltf_buffer["uri"] = uri_for(bin.filename().string());
    } else {
      gltf_buffer["uri"] = "data:application/octet-stream;base64," + base64(buffer.bytes());
    }
  }
  root["buffers"] = ordered_json::array({std::move(gltf_buffer)});
  root["bufferViews"] = std::move(buffer.views());
  root["accessors"] = std::move(buffer.accessors());

  if (ext == ".glb") {
    write_file_atomically(path, glb_container(root.dump(), buffer.bytes()));
  } else {
    write_file_atomically(path, root.dump(1) + "\n");
  }
}

}  // namespace fg
