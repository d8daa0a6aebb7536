// Binary FBX 7.4 writer. A file is a tree of nodes: each has a name, typed properties (scalars,
// strings, arrays) and children; a node record starts with the absolute offset of its end, so
// the tree is serialised depth first and each record's offset is patched once its children are
// written. Objects (Model, Geometry, Deformer, Animation*) are linked by Connections between
// their int64 ids.
#include "core/io/fbx_write.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <list>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/fresh_memory.hpp"
#include "core/io/atomic_file.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kFbxVersion = 7400;
constexpr std::int64_t kKtimePerSecond = 46186158000;  // FBX time unit: 1/46186158000 s

// One node of the file: its properties encoded as they are written, then its children.
class FbxNode {
 public:
  explicit FbxNode(std::string name) : name_(std::move(name)) {}

  FbxNode& i32(std::int32_t v) { return scalar('I', v); }
  FbxNode& i64(std::int64_t v) { return scalar('L', v); }
  FbxNode& f64(double v) { return scalar('D', v); }
  FbxNode& boolean(bool v) { return scalar('C', static_cast<char>(v ? 1 : 0)); }
  FbxNode& str(const std::string& s) {
    props_ += 'S';
    append(static_cast<std::uint32_t>(s.size()));
    props_ += s;
    ++count_;
    return *this;
  }
  // An object name: FBX binary stores "Name::Class" as "Name\0\1Class".
  FbxNode& object_name(const std::string& name, const std::string& cls) {
    return str(name + std::string("\0\1", 2) + cls);
  }
  FbxNode& array(const std::vector<double>& v) { return array_of('d', v); }
  FbxNode& array(const std::vector<float>& v) { return array_of('f', v); }
  FbxNode& array(const std::vector<std::int32_t>& v) { return array_of('i', v); }
  FbxNode& array(const std::vector<std::int64_t>& v) { return array_of('l', v); }

  FbxNode& add(std::string name) {
    children_.emplace_back(std::move(name));
    return children_.back();
  }

  // What write() appends: the header, the name, the properties, the children, the null record.
  size_t bytes() const {
    size_t n = 13 + name_.size() + props_.size();
    for (const FbxNode& child : children_) n += child.bytes();
    if (!children_.empty() || count_ == 0) n += 13;
    return n;
  }

  void write(std::string& out) const {
    const size_t start = out.size();
    out.append(12, '\0');  // end offset, property count, property bytes: patched below
    out += static_cast<char>(name_.size());
    out += name_;
    out += props_;
    for (const FbxNode& child : children_) child.write(out);
    // A node with children, or with nothing at all, ends with the 13-byte null record.
    if (!children_.empty() || count_ == 0) out.append(13, '\0');
    if (out.size() > UINT32_MAX) throw InputError("FBX 7.4 files are limited to 4 GiB");
    const std::uint32_t header[3] = {static_cast<std::uint32_t>(out.size()), count_,
                                     static_cast<std::uint32_t>(props_.size())};
    std::memcpy(out.data() + start, header, sizeof header);  // little-endian hosts only
  }

 private:
  template <typename T>
  void append(T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    props_.append(bytes, sizeof(T));
  }
  template <typename T>
  FbxNode& scalar(char type, T v) {
    props_ += type;
    append(v);
    ++count_;
    return *this;
  }
  template <typename T>
  FbxNode& array_of(char type, const std::vector<T>& v) {
    props_ += type;
    append(static_cast<std::uint32_t>(v.size()));
    append(
        std::uint32_t{0});  // encoding: raw (readers take zlib too; raw keeps this dependency-free)
    append(static_cast<std::uint32_t>(v.size() * sizeof(T)));
    // Grown once to its size and made resident at once (a shape's arrays are MBs).
    const size_t bytes = v.size() * sizeof(T);
    props_.reserve(props_.size() + bytes);
    prepare_fresh_memory(props_.data() + props_.size(), bytes);
    props_.append(reinterpret_cast<const char*>(v.data()), bytes);
    ++count_;
    return *this;
  }

  std::string name_;
  std::string props_;
  std::uint32_t count_ = 0;
  std::list<FbxNode> children_;  // a list: add() hands out references that must stay valid
};

// A row of a Properties70 block: P: name, type, label, flags, value.
FbxNode& property(FbxNode& p70, const char* name, const char* type, const char* label) {
  return p70.add("P").str(name).str(type).str(label).str("");
}

// FBX's enumerated frame rates (FbxTime::EMode); others are "custom" (14) with CustomFrameRate.
int time_mode(double fps) {
  // clang-format off
  static const std::pair<double, int> modes[] = {
      {120, 1}, {100, 2}, {60, 3}, {50, 4}, {48, 5}, {30, 6}, {25, 10}, {24, 11}, {96, 15}, {72, 16}};
  // clang-format on
  for (const auto& [rate, mode] : modes)
    if (fps == rate) return mode;
  return 14;
}

std::int64_t ktime(int frame, double fps) {
  return std::llround(static_cast<double>(frame) / fps * static_cast<double>(kKtimePerSecond));
}

void add_header(FbxNode& root_header) {
  root_header.add("FBXHeaderVersion").i32(1003);
  root_header.add("FBXVersion").i32(static_cast<std::int32_t>(kFbxVersion));
  root_header.add("Creator").str("facegraph");
}

void add_global_settings(FbxNode& settings, double fps, std::int64_t start, std::int64_t stop) {
  settings.add("Version").i32(1000);
  FbxNode& p = settings.add("Properties70");
  // Y up, Z front, X right: the axes of facegraph's OBJ and glTF data.
  property(p, "UpAxis", "int", "Integer").i32(1);
  property(p, "UpAxisSign", "int", "Integer").i32(1);
  property(p, "FrontAxis", "int", "Integer").i32(2);
  property(p, "FrontAxisSign", "int", "Integer").i32(1);
  property(p, "CoordAxis", "int", "Integer").i32(0);
  property(p, "CoordAxisSign", "int", "Integer").i32(1);
  property(p, "OriginalUpAxis", "int", "Integer").i32(1);
  property(p, "OriginalUpAxisSign", "int", "Integer").i32(1);
  property(p, "UnitScaleFactor", "double", "Number").f64(1.0);
  property(p, "OriginalUnitScaleFactor", "double", "Number").f64(1.0);
  property(p, "TimeMode", "enum", "").i32(time_mode(fps));
  property(p, "TimeSpanStart", "KTime", "Time").i64(start);
  property(p, "TimeSpanStop", "KTime", "Time").i64(stop);
  property(p, "CustomFrameRate", "double", "Number").f64(fps);
}

// The neutral as an FBX mesh geometry: the polygon corner list marks each polygon's last corner
// as −(index + 1).
void add_mesh_geometry(FbxNode& objects, std::int64_t id, const Mesh& mesh) {
  FbxNode& g = objects.add("Geometry").i64(id).object_name("face", "Geometry").str("Mesh");
  g.add("Properties70");
  g.add("GeometryVersion").i32(124);
  g.add("Vertices").array(std::vector<double>(mesh.V.data(), mesh.V.data() + mesh.V.size()));
  std::vector<std::int32_t> corners;
  corners.reserve(mesh.face_vertices.size());
  size_t c = 0;
  for (int size : mesh.face_sizes) {
    for (int k = 0; k < size; ++k, ++c)
      corners.push_back(k + 1 < size ? mesh.face_vertices[c] : -mesh.face_vertices[c] - 1);
  }
  g.add("PolygonVertexIndex").array(corners);
}

// One shape: the vertices it moves and their offsets. Readers insist on at least one index
// (Blender asserts FullWeights and Indexes agree), so an all-zero shape keeps vertex 0.
void add_shape_geometry(FbxNode& objects, std::int64_t id, const std::string& name,
                        const Positions& delta) {
  std::vector<std::int32_t> indexes;
  std::vector<double> offsets;
  for (Eigen::Index v = 0; v < delta.rows(); ++v) {
    if (delta.row(v).isZero(0.0) && !(indexes.empty() && v + 1 == delta.rows())) continue;
    indexes.push_back(static_cast<std::int32_t>(v));
    offsets.insert(offsets.end(), {delta(v, 0), delta(v, 1), delta(v, 2)});
  }
  FbxNode& g = objects.add("Geometry").i64(id).object_name(name, "Geometry").str("Shape");
  g.add("Version").i32(100);
  g.add("Indexes").array(indexes);
  g.add("Vertices").array(offsets);
  // assimp requires Normals (one per index); zero offsets leave the mesh normals as they are.
  g.add("Normals").array(std::vector<double>(offsets.size(), 0.0));
}

void add_connection(FbxNode& connections, std::int64_t child, std::int64_t parent) {
  connections.add("C").str("OO").i64(child).i64(parent);
}
void add_property_connection(FbxNode& connections, std::int64_t child, std::int64_t parent,
                             const char* property_name) {
  connections.add("C").str("OP").i64(child).i64(parent).str(property_name);
}

void add_definitions(FbxNode& definitions, bool animated, int shapes) {
  const int curves = animated ? shapes : 0;
  // clang-format off
  const std::pair<const char*, int> types[] = {
      {"GlobalSettings", 1}, {"Model", 1}, {"Geometry", 1 + shapes},
      {"Deformer", shapes > 0 ? 1 + shapes : 0}, {"AnimationStack", animated ? 1 : 0},
      {"AnimationLayer", animated ? 1 : 0}, {"AnimationCurveNode", curves},
      {"AnimationCurve", curves}};
  // clang-format on
  int total = 0;
  for (const auto& [type, count] : types) total += count;
  definitions.add("Version").i32(100);
  definitions.add("Count").i32(total);
  for (const auto& [type, count] : types)
    if (count > 0) definitions.add("ObjectType").str(type).add("Count").i32(count);
}

// The checks of write_fbx's arguments; the animation's weights in the rig's shape order (none
// without an animation).
Eigen::MatrixXd checked_weights(const fs::path& path, const Rig& rig, const Weights* animation,
                                const FbxWriteOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".fbx") throw InputError(path.string() + ": an FBX file must end in .fbx");
  rig.validate(path.string());
  if (!(options.fps > 0.0) || !std::isfinite(options.fps))
    throw InputError(path.string() + ": fps must be positive");
  Eigen::MatrixXd W;
  if (animation) {
    if (rig.num_shapes() == 0)
      throw InputError(path.string() + ": a weights animation needs frames and shapes");
    check_keyframes(*animation, path.string());
    W = weights_in_rig_order(*animation, rig, path.string() + ": animation");
  }
  return W;
}

void add_documents(std::list<FbxNode>& top, bool animated) {
  FbxNode& documents = top.emplace_back("Documents");
  documents.add("Count").i32(1);
  FbxNode& document = documents.add("Document").i64(1).str("Scene").str("Scene");
  FbxNode& p = document.add("Properties70");
  property(p, "SourceObject", "object", "");
  property(p, "ActiveAnimStackName", "KString", "").str(animated ? "weights" : "");
  document.add("RootNode").i64(0);
}

// The mesh model and its geometry (the neutral); returns the geometry's id.
std::int64_t add_model(FbxNode& objects, FbxNode& connections, std::int64_t& next_id,
                       const Mesh& neutral) {
  const std::int64_t model = next_id++, geometry = next_id++;
  FbxNode& m = objects.add("Model").i64(model).object_name("face", "Model").str("Mesh");
  m.add("Version").i32(232);
  m.add("Properties70");
  m.add("Shading").boolean(true);
  m.add("Culling").str("CullingOff");
  add_connection(connections, model, 0);
  add_mesh_geometry(objects, geometry, neutral);
  add_connection(connections, geometry, model);
  return geometry;
}

// The blend shape deformer on `geometry`, one channel and shape geometry per shape; returns the
// channels' ids.
std::vector<std::int64_t> add_blend_shapes(FbxNode& objects, FbxNode& connections,
                                           std::int64_t& next_id, std::int64_t geometry,
                                           const Rig& rig) {
  std::vector<std::int64_t> channels;
  const std::int64_t blend_shape = next_id++;
  objects.add("Deformer")
      .i64(blend_shape)
      .object_name("face", "Deformer")
      .str("BlendShape")
      .add("Version")
      .i32(100);
  add_connection(connections, blend_shape, geometry);
  for (int k = 0; k < rig.num_shapes(); ++k) {
    const std::string& name = rig.shape_names[static_cast<size_t>(k)];
    const std::int64_t channel = next_id++, shape = next_id++;
    FbxNode& c = objects.add("Deformer")
                     .i64(channel)
                     .object_name(name, "SubDeformer")
                     .str("BlendShapeChannel");
    c.add("Version").i32(100);
    c.add("DeformPercent").f64(0.0);
    c.add("FullWeights").array(std::vector<double>{100.0});  // the whole shape, every vertex
    add_connection(connections, channel, blend_shape);
    add_shape_geometry(objects, shape, name, rig.deltas[static_cast<size_t>(k)]);
    add_connection(connections, shape, channel);
    channels.push_back(channel);
  }
  return channels;
}

// The animation stack and layer, and one DeformPercent curve per channel keyed at every frame.
void add_weights_animation(FbxNode& objects, FbxNode& connections, std::int64_t& next_id,
                           const fs::path& path, const Weights& weights, const Eigen::MatrixXd& W,
                           const std::vector<std::int64_t>& channels,
                           const FbxWriteOptions& options, std::int64_t start, std::int64_t stop) {
  const std::int64_t stack = next_id++, layer = next_id++;
  FbxNode& s = objects.add("AnimationStack").i64(stack).object_name("weights", "AnimStack").str("");
  FbxNode& p = s.add("Properties70");
  property(p, "LocalStart", "KTime", "Time").i64(start);
  property(p, "LocalStop", "KTime", "Time").i64(stop);
  property(p, "ReferenceStart", "KTime", "Time").i64(start);
  property(p, "ReferenceStop", "KTime", "Time").i64(stop);
  objects.add("AnimationLayer").i64(layer).object_name("BaseLayer", "AnimLayer").str("");
  add_connection(connections, layer, stack);
  std::vector<std::int64_t> times;
  for (int frame : weights.frame_numbers) times.push_back(ktime(frame, options.fps));
  for (size_t f = 1; f < times.size(); ++f)
    if (times[f] <= times[f - 1])
      throw InputError(path.string() + ": frames " + std::to_string(weights.frame_numbers[f - 1]) +
                       " and " + std::to_string(weights.frame_numbers[f]) +
                       " fall on the same time");
  const auto keys = static_cast<std::int32_t>(times.size());
  for (int k = 0; k < static_cast<int>(channels.size()); ++k) {
    const std::int64_t node = next_id++, curve = next_id++;
    FbxNode& n = objects.add("AnimationCurveNode")
                     .i64(node)
                     .object_name("DeformPercent", "AnimCurveNode")
                     .str("");
    property(n.add("Properties70"), "d|DeformPercent", "Number", "A").f64(0.0);
    std::vector<float> percent(times.size());
    for (Eigen::Index f = 0; f < W.rows(); ++f)
      percent[static_cast<size_t>(f)] = static_cast<float>(100.0 * W(f, k));
    FbxNode& c = objects.add("AnimationCurve").i64(curve).object_name("", "AnimCurve").str("");
    c.add("Default").f64(0.0);
    c.add("KeyVer").i32(4008);
    c.add("KeyTime").array(times);
    c.add("KeyValueFloat").array(percent);
    // One attribute shared by every key: linear interpolation
    // (FbxAnimCurveDef::eInterpolationLinear).
    c.add("KeyAttrFlags").array(std::vector<std::int32_t>{0x4});
    c.add("KeyAttrDataFloat").array(std::vector<float>{0, 0, 0, 0});
    c.add("KeyAttrRefCount").array(std::vector<std::int32_t>{keys});
    add_connection(connections, node, layer);
    add_property_connection(connections, node, channels[static_cast<size_t>(k)], "DeformPercent");
    add_property_connection(connections, curve, node, "d|DeformPercent");
  }
}

void add_takes(std::list<FbxNode>& top, std::int64_t start, std::int64_t stop) {
  FbxNode& takes = top.emplace_back("Takes");
  takes.add("Current").str("weights");
  FbxNode& take = takes.add("Take").str("weights");
  take.add("FileName").str("weights.tak");
  take.add("LocalTime").i64(start).i64(stop);
  take.add("ReferenceTime").i64(start).i64(stop);
}

// The binary file: header, the top-level nodes, the footer FBX SDK files end with.
std::string fbx_binary(const fs::path& path, const std::list<FbxNode>& top) {
  std::string out = "Kaydara FBX Binary  ";
  out += '\0';
  out += "\x1a";
  out += '\0';
  const std::uint32_t version = kFbxVersion;
  out.append(reinterpret_cast<const char*>(&version), sizeof version);
  // Reserved at once: growing a string of the shapes' size copies it again each time it doubles,
  // into fresh memory each time.
  size_t total = out.size() + 13 + 200;
  for (const FbxNode& node : top) total += node.bytes();
  out.reserve(total);
  prepare_fresh_memory(out.data(), total);
  try {
    for (const FbxNode& node : top) node.write(out);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  out.append(13, '\0');  // the top-level list's null record
  // The footer FBX SDK files end with: an id, padding to 16 bytes, the version, a fixed tail.
  static const unsigned char footer_id[16] = {0xfa, 0xbc, 0xab, 0x09, 0xd0, 0xc8, 0xd4, 0x66,
                                              0xb1, 0x76, 0xfb, 0x83, 0x1c, 0xf7, 0x26, 0x7e};
  static const unsigned char footer_magic[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e,
                                                 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
  out.append(reinterpret_cast<const char*>(footer_id), sizeof footer_id);
  out.append(4, '\0');
  out.append((16 - out.size() % 16) % 16, '\0');
  out.append(reinterpret_cast<const char*>(&version), sizeof version);
  out.append(120, '\0');
  out.append(reinterpret_cast<const char*>(footer_magic), sizeof footer_magic);
  return out;
}

}  // namespace

void write_fbx(const fs::path& path, const Rig& rig, const Weights* animation,
               const FbxWriteOptions& options) {
  const Eigen::MatrixXd W = checked_weights(path, rig, animation, options);
  const std::int64_t start = animation ? ktime(animation->frame_numbers.front(), options.fps) : 0;
  const std::int64_t stop = animation ? ktime(animation->frame_numbers.back(), options.fps) : 0;

  std::list<FbxNode> top;
  add_header(top.emplace_back("FBXHeaderExtension"));
  add_global_settings(top.emplace_back("GlobalSettings"), options.fps, start, stop);
  add_documents(top, animation != nullptr);
  top.emplace_back("References");
  add_definitions(top.emplace_back("Definitions"), animation != nullptr, rig.num_shapes());

  FbxNode& objects = top.emplace_back("Objects");
  FbxNode& connections = top.emplace_back("Connections");
  std::int64_t next_id = 1000000;
  const std::int64_t geometry = add_model(objects, connections, next_id, rig.neutral);
  std::vector<std::int64_t> channels;
  if (rig.num_shapes() > 0)
    channels = add_blend_shapes(objects, connections, next_id, geometry, rig);
  if (animation) {
    add_weights_animation(objects, connections, next_id, path, *animation, W, channels, options,
                          start, stop);
    add_takes(top, start, stop);
  }
  write_file_atomically(path, fbx_binary(path, top));
}

}  // namespace fg
