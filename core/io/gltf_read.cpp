// glTF 2.0 reader over tinygltf (Debian's shared library: the implementation is not compiled
// here, only the declarations of tiny_gltf.h).
#include <dlfcn.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/text.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

// libdraco (pulled in by assimp) exports its own, differently built copy of tinygltf. If it comes
// before libtinygltf in the link order, the dynamic linker binds tinygltf's symbols to it and
// loading fails strangely ("FS callback not set") or worse. Detect it and say what to change.
void require_debian_tinygltf() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&tinygltf::FileExists), &info) && info.dli_fname &&
      std::string(info.dli_fname).find("tinygltf") == std::string::npos) {
    throw SolveError(std::string("tinygltf is bound to ") + info.dli_fname +
                     " instead of libtinygltf: link TinyGLTF::TinyGLTF before assimp");
  }
}

// tinygltf's file access for a .gltf's external buffers and images: the same checks as every
// reader (a regular file within the size limit), only files inside the glTF's own folder, and
// no path expansion (tinygltf's default runs wordexp on the URI).
struct GltfFiles {
  fs::path folder;
};

bool gltf_file_exists(const std::string& file, void*) {
  std::error_code ec;
  return fs::is_regular_file(file, ec);
}

std::string gltf_expand_path(const std::string& file, void*) {
  return file;
}

bool gltf_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& file,
                    void* user_data) {
  const fs::path& folder = static_cast<const GltfFiles*>(user_data)->folder;
  const fs::path relative = fs::absolute(file).lexically_normal().lexically_relative(folder);
  if (relative.empty() || *relative.begin() == "..") {
    if (err) *err += "'" + file + "' lies outside the glTF file's folder; refused\n";
    return false;
  }
  try {
    const std::string bytes = read_file(file);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}

bool gltf_write_file(std::string* err, const std::string&, const std::vector<unsigned char>&,
                     void*) {
  if (err) *err += "reading a glTF never writes\n";
  return false;
}

tinygltf::Model load_model(const fs::path& path) {
  check_input_file(path);
  require_debian_tinygltf();
  tinygltf::TinyGLTF loader;
  GltfFiles files{fs::absolute(path).parent_path().lexically_normal()};
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &gltf_file_exists;
  callbacks.ExpandFilePath = &gltf_expand_path;
  callbacks.ReadWholeFile = &gltf_read_file;
  callbacks.WriteWholeFile = &gltf_write_file;
  callbacks.user_data = &files;
  loader.SetFsCallbacks(callbacks);
  tinygltf::Model model;
  std::string errors;
  std::string warnings;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool ok = ext == ".glb"
                      ? loader.LoadBinaryFromFile(&model, &errors, &warnings, path.string())
                      : loader.LoadASCIIFromFile(&model, &errors, &warnings, path.string());
  if (!ok) {
    while (!errors.empty() && errors.back() == '\n') errors.pop_back();
    throw InputError(path.string() + ": cannot read glTF: " + errors);
  }
  return model;
}

// Element e, component c of an accessor as a double: float, or a (normalised) integer type.
double read_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<int8_t>(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    default:
      return 0.0;  // rejected by read_accessor before
  }
}

// Reads `count` elements of `components` values from a buffer view, with bounds checks.
void read_view(const tinygltf::Model& model, int view_index, size_t byte_offset, size_t count,
               int components, int component_type, bool normalized, size_t stride_override,
               const std::string& where, std::vector<double>& out, size_t out_stride,
               const std::vector<size_t>* rows) {
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
    throw InputError(where + ": buffer view " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(view_index)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    throw InputError(where + ": buffer " + std::to_string(view.buffer) + " does not exist");
  const tinygltf::Buffer& buffer = model.buffers[static_cast<size_t>(view.buffer)];
  const size_t size =
      static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(component_type)));
  const size_t element = size * static_cast<size_t>(components);
  const size_t stride =
      stride_override ? stride_override : (view.byteStride ? view.byteStride : element);
  // In this order, so that no sum or product can wrap around (count comes from the file).
  const bool fits = view.byteOffset <= buffer.data.size() &&
                    view.byteLength <= buffer.data.size() - view.byteOffset &&
                    byte_offset <= view.byteLength && element <= view.byteLength - byte_offset &&
                    (count == 0 || count - 1 <= (view.byteLength - byte_offset - element) / stride);
  if (!fits) throw InputError(where + " runs past the end of its buffer view or buffer");
  const unsigned char* base = buffer.data.data() + view.byteOffset + byte_offset;
  for (size_t e = 0; e < count; ++e) {
    const size_t row = rows ? (*rows)[e] : e;
    for (int c = 0; c < components; ++c)
      out[row * out_stride + static_cast<size_t>(c)] = read_component(
          base + e * stride + static_cast<size_t>(c) * size, component_type, normalized);
  }
}

// An accessor as count × components doubles (sparse substitution applied).
std::vector<double> read_accessor(const tinygltf::Model& model, int index, int expected_type,
                                  const fs::path& path) {
  const std::string where = path.string() + ": accessor " + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    throw InputError(where + " does not exist");
  const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
  if (expected_type >= 0 && a.type != expected_type)
    throw InputError(where + " has the wrong type for its use");
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (components <= 0 || components > 4 ||
      tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)) <= 0 ||
      a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
    throw InputError(where + " has an unsupported type or component type");
  // An accessor without a buffer view is all zeros (plus sparse values): its count is not bounded
  // by any data, so bound it here rather than allocate whatever the file says.
  constexpr size_t kMaxElements = size_t(1) << 24;
  if (a.count > kMaxElements)
    throw InputError(where + " has " + std::to_string(a.count) + " elements (at most " +
                     std::to_string(kMaxElements) + " are read)");
  if (a.sparse.isSparse && (a.sparse.count <= 0 || static_cast<size_t>(a.sparse.count) > a.count))
    throw InputError(where + ": sparse count " + std::to_string(a.sparse.count) +
                     " is not in [1, " + std::to_string(a.count) + "]");
  std::vector<double> out(a.count * static_cast<size_t>(components), 0.0);
  if (a.bufferView >= 0)
    read_view(model, a.bufferView, a.byteOffset, a.count, components, a.componentType, a.normalized,
              0, where, out, static_cast<size_t>(components), nullptr);
  if (a.sparse.isSparse) {
    const auto count = static_cast<size_t>(a.sparse.count);
    std::vector<double> sparse_indices(count);
    read_view(model, a.sparse.indices.bufferView, static_cast<size_t>(a.sparse.indices.byteOffset),
              count, 1, a.sparse.indices.componentType, false, 0, where + " (sparse indices)",
              sparse_indices, 1, nullptr);
    std::vector<size_t> rows;
    for (double i : sparse_indices) {
      if (i < 0 || i >= static_cast<double>(a.count))
        throw InputError(where + ": sparse index " + std::to_string(i) + " out of range");
      rows.push_back(static_cast<size_t>(i));
    }
    read_view(model, a.sparse.values.bufferView, static_cast<size_t>(a.sparse.values.byteOffset),
              count, components, a.componentType, a.normalized, 0, where + " (sparse values)", out,
              static_cast<size_t>(components), &rows);
  }
  for (double v : out)
    if (!std::isfinite(v)) throw InputError(where + " holds a NaN or infinite value");
  return out;
}

// The mesh a rig is read from: the first with morph targets, else the first.
int rig_mesh_index(const tinygltf::Model& model, const fs::path& path) {
  if (model.meshes.empty()) throw InputError(path.string() + ": the glTF file has no mesh");
  for (size_t m = 0; m < model.meshes.size(); ++m)
    for (const tinygltf::Primitive& p : model.meshes[m].primitives)
      if (!p.targets.empty()) return static_cast<int>(m);
  return 0;
}

Rig rig_from_model(const tinygltf::Model& model, int mesh_index, const fs::path& path) {
  const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(mesh_index)];
  const std::string mesh_where = path.string() + ": mesh " + std::to_string(mesh_index) +
                                 (mesh.name.empty() ? "" : " '" + mesh.name + "'");
  if (mesh.primitives.empty()) throw InputError(mesh_where + " has no primitives");
  const size_t target_count = mesh.primitives[0].targets.size();

  std::vector<double> positions;
  std::vector<std::vector<double>> deltas(target_count);
  Rig rig;
  for (size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& primitive = mesh.primitives[p];
    const std::string where = mesh_where + " primitive " + std::to_string(p);
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end())
      throw InputError(where + " has no POSITION attribute");
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1)
      throw InputError(where + " has mode " + std::to_string(primitive.mode) +
                       " (only triangles, mode 4, are read)");
    if (primitive.targets.size() != target_count)
      throw InputError(where + " has " + std::to_string(primitive.targets.size()) +
                       " morph targets but primitive 0 has " + std::to_string(target_count));
    const auto offset = static_cast<int>(positions.size() / 3);
    const std::vector<double> V = read_accessor(model, position->second, TINYGLTF_TYPE_VEC3, path);
    positions.insert(positions.end(), V.begin(), V.end());
    const auto vertex_count = static_cast<int>(V.size() / 3);

    std::vector<double> corners;
    if (primitive.indices >= 0) {
      corners = read_accessor(model, primitive.indices, TINYGLTF_TYPE_SCALAR, path);
    } else {
      for (int v = 0; v < vertex_count; ++v) corners.push_back(v);
    }
    if (corners.size() % 3 != 0)
      throw InputError(where + ": " + std::to_string(corners.size()) +
                       " indices is not a whole number of triangles");
    for (size_t c = 0; c < corners.size(); ++c) {
      // Indices are read as numbers of any component type: a float accessor can hold 1.5 or
      // -5e20, which no integer cast may see (found by fuzz_gltf).
      if (!(corners[c] >= 0 && corners[c] < vertex_count) || corners[c] != std::floor(corners[c])) {
        std::string index;
        append_double(index, corners[c]);
        throw InputError(where + ": index " + index + " out of range (" +
                         std::to_string(vertex_count) + " vertices)");
      }
      if (c % 3 == 0) rig.neutral.face_sizes.push_back(3);
      rig.neutral.face_vertices.push_back(offset + static_cast<int>(corners[c]));
    }

    for (size_t t = 0; t < target_count; ++t) {
      const auto target_position = primitive.targets[t].find("POSITION");
      if (target_position == primitive.targets[t].end()) {
        deltas[t].resize(positions.size(), 0.0);  // a target that moves only normals
        continue;
      }
      const std::vector<double> d =
          read_accessor(model, target_position->second, TINYGLTF_TYPE_VEC3, path);
      if (d.size() != V.size())
        throw InputError(where + " target " + std::to_string(t) + ": " +
                         std::to_string(d.size() / 3) + " deltas for " +
                         std::to_string(vertex_count) + " vertices");
      deltas[t].insert(deltas[t].end(), d.begin(), d.end());
    }
  }
  const auto rows = static_cast<Eigen::Index>(positions.size() / 3);
  rig.neutral.V = Eigen::Map<const Positions>(positions.data(), rows, 3);
  rig.neutral.validate(mesh_where);

  const tinygltf::Value& names =
      mesh.extras.Has("targetNames") ? mesh.extras.Get("targetNames") : tinygltf::Value();
  for (size_t t = 0; t < target_count; ++t) {
    std::string name = "target_" + std::to_string(t);
    if (names.IsArray() && t < names.ArrayLen() && names.Get(static_cast<int>(t)).IsString())
      name = names.Get(static_cast<int>(t)).Get<std::string>();
    rig.add_shape_delta(name, Eigen::Map<const Positions>(deltas[t].data(), rows, 3), mesh_where);
  }
  return rig;
}

struct KeyedWeights {
  Weights weights;
  double fps;  // the rate that turned key times into frame numbers
};

KeyedWeights weights_from_model(const tinygltf::Model& model, int mesh_index, const Rig& rig,
                                const fs::path& path, std::optional<double> fps) {
  // Nodes that show the rig's mesh: the animation must drive one of them.
  std::vector<int> nodes;
  for (size_t n = 0; n < model.nodes.size(); ++n)
    if (model.nodes[n].mesh == mesh_index) nodes.push_back(static_cast<int>(n));
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& animation = model.animations[a];
    for (const tinygltf::AnimationChannel& channel : animation.channels) {
      if (channel.target_path != "weights" ||
          std::find(nodes.begin(), nodes.end(), channel.target_node) == nodes.end())
        continue;
      const std::string where = path.string() + ": animation " + std::to_string(a);
      if (channel.sampler < 0 || channel.sampler >= static_cast<int>(animation.samplers.size()))
        throw InputError(where + ": channel sampler " + std::to_string(channel.sampler) +
                         " does not exist");
      const tinygltf::AnimationSampler& sampler =
          animation.samplers[static_cast<size_t>(channel.sampler)];
      const std::vector<double> times =
          read_accessor(model, sampler.input, TINYGLTF_TYPE_SCALAR, path);
      const std::vector<double> values =
          read_accessor(model, sampler.output, TINYGLTF_TYPE_SCALAR, path);
      const size_t keys = times.size();
      const auto K = static_cast<size_t>(rig.num_shapes());
      const size_t per_key = sampler.interpolation == "CUBICSPLINE" ? 3 * K : K;
      if (keys == 0 || K == 0 || values.size() != keys * per_key)
        throw InputError(where + ": " + std::to_string(values.size()) + " weight values for " +
                         std::to_string(keys) + " keys and " + std::to_string(K) + " targets");
      double rate = 0.0;
      if (fps) {
        rate = *fps;
      } else if (animation.extras.Has("fps") && animation.extras.Get("fps").IsNumber()) {
        rate = animation.extras.Get("fps").GetNumberAsDouble();
      } else if (keys > 1) {
        std::vector<double> steps;
        for (size_t k = 1; k < keys; ++k) steps.push_back(times[k] - times[k - 1]);
        std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                         steps.end());
        rate = 1.0 / steps[steps.size() / 2];
        if (std::abs(rate - std::round(rate)) < 1e-3) rate = std::round(rate);
      } else {
        rate = 30.0;
      }
      if (!(rate > 0.0) || !std::isfinite(rate))
        throw InputError(where + ": cannot tell the frame rate (key times do not increase)");
      Weights weights;
      weights.shape_names = rig.shape_names;
      weights.W.resize(static_cast<Eigen::Index>(keys), static_cast<Eigen::Index>(K));
      for (size_t k = 0; k < keys; ++k) {
        const int frame = static_cast<int>(std::lround(times[k] * rate));
        if (!weights.frame_numbers.empty() && frame <= weights.frame_numbers.back())
          throw InputError(where + ": key " + std::to_string(k) + " (time " +
                           std::to_string(times[k]) + ") falls on frame " + std::to_string(frame) +
                           ", not after the previous key's");
        weights.frame_numbers.push_back(frame);
        // CUBICSPLINE keys are (in-tangent, value, out-tangent): take the value.
        const size_t base = k * per_key + (per_key == K ? 0 : K);
        for (size_t s = 0; s < K; ++s)
          weights.W(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(s)) = values[base + s];
      }
      return {std::move(weights), rate};
    }
  }
  throw InputError(path.string() + ": no animation drives the morph target weights of mesh " +
                   std::to_string(mesh_index));
}

}  // namespace

Rig read_gltf_rig(const fs::path& path) {
  const tinygltf::Model model = load_model(path);
  return rig_from_model(model, rig_mesh_index(model, path), path);
}

Weights read_gltf_weights(const fs::path& path, std::optional<double> fps) {
  const tinygltf::Model model = load_model(path);
  const int mesh = rig_mesh_index(model, path);
  return weights_from_model(model, mesh, rig_from_model(model, mesh, path), path, fps).weights;
}

Animation read_gltf_animation(const fs::path& path, std::optional<double> fps) {
  const tinygltf::Model model = load_model(path);
  const int mesh = rig_mesh_index(model, path);
  const Rig rig = rig_from_model(model, mesh, path);
  const auto [weights, rate] = weights_from_model(model, mesh, rig, path, fps);
  Animation animation;
  animation.kind = Animation::Kind::FullMesh;
  animation.frame_numbers = weights.frame_numbers;
  animation.fps = rate;
  for (Eigen::Index f = 0; f < weights.W.rows(); ++f)
    animation.frames.push_back(rig.evaluate(weights.W.row(f).transpose()));
  return animation;
}

}  // namespace fg
