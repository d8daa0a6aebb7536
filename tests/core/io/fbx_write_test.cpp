// The FBX writer: the rig read back through facegraph's own FBX reader (assimp), and the
// animation read back by a small parser of the binary node tree written here, independently of
// the writer's code.
#include "core/io/fbx_write.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <variant>

#include "core/error.hpp"
#include "core/io/assimp.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

using testing::TempFolder;

// A node of a binary FBX 7.4 file as read from the bytes.
struct Node {
  using Value = std::variant<std::int64_t, double, std::string, std::vector<double>,
                             std::vector<std::int64_t>>;
  std::string name;
  std::vector<Value> props;
  std::vector<Node> children;

  const Node* child(const std::string& n) const {
    for (const Node& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
  std::int64_t integer(size_t i) const { return std::get<std::int64_t>(props.at(i)); }
  const std::string& text(size_t i) const { return std::get<std::string>(props.at(i)); }
  std::vector<double> reals() const { return std::get<std::vector<double>>(props.at(0)); }
  std::vector<std::int64_t> integers() const {
    return std::get<std::vector<std::int64_t>>(props.at(0));
  }
};

class FbxReader {
 public:
  explicit FbxReader(std::string bytes) : b_(std::move(bytes)) {}

  std::vector<Node> read_top() {
    EXPECT_EQ(b_.substr(0, 21), std::string("Kaydara FBX Binary  \0", 21));
    EXPECT_EQ(get<std::uint32_t>(23), 7400u);
    pos_ = 27;
    std::vector<Node> top;
    while (std::optional<Node> n = read_node()) top.push_back(std::move(*n));
    return top;
  }

 private:
  template <typename T>
  T get(size_t at) const {
    T v;
    std::memcpy(&v, b_.data() + at, sizeof(T));
    return v;
  }
  template <typename T>
  T take() {
    const T v = get<T>(pos_);
    pos_ += sizeof(T);
    return v;
  }
  template <typename T, typename Out>
  std::vector<Out> array() {
    const auto count = take<std::uint32_t>();
    EXPECT_EQ(take<std::uint32_t>(), 0u) << "arrays are written raw";
    EXPECT_EQ(take<std::uint32_t>(), count * sizeof(T));
    std::vector<Out> out;
    for (std::uint32_t i = 0; i < count; ++i) out.push_back(static_cast<Out>(take<T>()));
    return out;
  }

  std::optional<Node> read_node() {
    const auto end = take<std::uint32_t>();
    const auto count = take<std::uint32_t>();
    take<std::uint32_t>();
    const auto name_length = take<std::uint8_t>();
    if (end == 0) return std::nullopt;  // the null record closing a list
    Node n;
    n.name = b_.substr(pos_, name_length);
    pos_ += name_length;
    for (std::uint32_t p = 0; p < count; ++p) {
      const char type = b_[pos_++];
      switch (type) {
        case 'C':
          n.props.emplace_back(std::int64_t{take<std::uint8_t>()});
          break;
        case 'I':
          n.props.emplace_back(std::int64_t{take<std::int32_t>()});
          break;
        case 'L':
          n.props.emplace_back(take<std::int64_t>());
          break;
        case 'D':
          n.props.emplace_back(take<double>());
          break;
        case 'S': {
          const auto length = take<std::uint32_t>();
          n.props.emplace_back(b_.substr(pos_, length));
          pos_ += length;
          break;
        }
        case 'd':
          n.props.emplace_back(array<double, double>());
          break;
        case 'f':
          n.props.emplace_back(array<float, double>());
          break;
        case 'i':
          n.props.emplace_back(array<std::int32_t, std::int64_t>());
          break;
        case 'l':
          n.props.emplace_back(array<std::int64_t, std::int64_t>());
          break;
        default:
          ADD_FAILURE() << "property type " << type;
          return std::nullopt;
      }
    }
    if (pos_ < end)
      while (std::optional<Node> c = read_node()) n.children.push_back(std::move(*c));
    EXPECT_EQ(pos_, end) << n.name << ": the end offset is where the record ends";
    pos_ = end;
    return n;
  }

  std::string b_;
  size_t pos_ = 0;
};

std::vector<Node> read_fbx(const std::filesystem::path& path) {
  return FbxReader(testing::read_text(path)).read_top();
}

const Node& top_node(const std::vector<Node>& top, const std::string& name) {
  for (const Node& n : top)
    if (n.name == name) return n;
  throw std::runtime_error("no " + name);
}

std::string object_name(const std::string& fbx_name) {
  return fbx_name.substr(0, fbx_name.find(std::string("\0\1", 2)));
}

Weights grid_weights() {
  Weights w;
  w.shape_names = {"browInnerUp", "jawOpen", "mouthSmile_L"};  // not the rig's order
  w.frame_numbers = {3, 4, 5, 9};
  w.W.resize(4, 3);
  w.W << 0.1, 0.25, 1.0 / 3, 0, 0.5, 0.7, 0.9, 1e-5, 0, 0.2, 0.4, 0.6;
  return w;
}

TEST(WriteFbx, RigReadsBackThroughTheAssimpReader) {
  TempFolder dir;
  const Rig rig = testing::grid_rig(3);
  write_fbx(dir / "rig.fbx", rig);
  const Rig back = read_assimp_rig(dir / "rig.fbx");
  ASSERT_EQ(back.num_vertices(), rig.num_vertices());
  ASSERT_EQ(back.neutral.face_sizes, rig.neutral.face_sizes);  // quads stay quads
  ASSERT_EQ(back.shape_names, rig.shape_names);
  // assimp's welded vertex order is its corner order: match vertices by neutral position.
  for (int v = 0; v < rig.num_vertices(); ++v) {
    int found = -1;
    for (int u = 0; u < back.num_vertices(); ++u)
      if ((back.neutral.V.row(u) - rig.neutral.V.row(v)).norm() < 1e-6) found = u;
    ASSERT_GE(found, 0) << "vertex " << v;
    for (int k = 0; k < rig.num_shapes(); ++k)
      EXPECT_LT((back.deltas[k].row(found) - rig.deltas[k].row(v)).norm(), 1e-6)
          << rig.shape_names[k] << " vertex " << v;
  }
}

TEST(WriteFbx, EveryShapeIsAChannelKeyedOncePerFrame) {
  TempFolder dir;
  const Rig rig = testing::grid_rig(3);
  const Weights w = grid_weights();
  FbxWriteOptions o;
  o.fps = 24;
  write_fbx(dir / "rig.fbx", rig, &w, o);
  const std::vector<Node> top = read_fbx(dir / "rig.fbx");

  std::map<std::int64_t, const Node*> objects;
  for (const Node& n : top_node(top, "Objects").children) objects[n.integer(0)] = &n;
  // child → (parent, property) for every connection
  std::multimap<std::int64_t, std::pair<std::int64_t, std::string>> parents;
  for (const Node& c : top_node(top, "Connections").children)
    parents.insert({c.integer(1), {c.integer(2), c.props.size() > 3 ? c.text(3) : ""}});
  const auto parent_of = [&](std::int64_t id, const std::string& property) -> const Node* {
    for (auto [it, end] = parents.equal_range(id); it != end; ++it)
      if (it->second.second == property && objects.count(it->second.first))
        return objects[it->second.first];
    return nullptr;
  };

  std::map<std::string, std::vector<double>> curves;  // channel name → key values
  std::vector<std::int64_t> times;
  for (const auto& [id, n] : objects) {
    if (n->name != "AnimationCurve") continue;
    const Node* curve_node = parent_of(id, "d|DeformPercent");
    ASSERT_NE(curve_node, nullptr);
    const Node* channel = parent_of(curve_node->integer(0), "DeformPercent");
    ASSERT_NE(channel, nullptr);
    EXPECT_EQ(channel->text(2), "BlendShapeChannel");
    curves[object_name(channel->text(1))] = n->child("KeyValueFloat")->reals();
    times = n->child("KeyTime")->integers();
  }
  ASSERT_EQ(curves.size(), 3u);
  ASSERT_EQ(times.size(), 4u);
  for (size_t f = 0; f < times.size(); ++f)
    EXPECT_EQ(times[f], w.frame_numbers[f] * 46186158000 / 24) << "KTime of frame " << f;
  for (int c = 0; c < w.num_shapes(); ++c)
    for (int f = 0; f < w.num_frames(); ++f)
      EXPECT_NEAR(curves.at(w.shape_names[c])[f] / 100.0, w.W(f, c), 1e-7)
          << w.shape_names[c] << " frame " << f;

  const Node& settings = *top_node(top, "GlobalSettings").child("Properties70");
  std::map<std::string, const Node*> p;
  for (const Node& row : settings.children) p[row.text(0)] = &row;
  EXPECT_EQ(p.at("TimeMode")->integer(4), 11);  // FbxTime::eFrames24
  EXPECT_EQ(std::get<double>(p.at("CustomFrameRate")->props.at(4)), 24.0);
  EXPECT_EQ(p.at("UpAxis")->integer(4), 1);
}

TEST(WriteFbx, AnAllZeroShapeStillHasAVertex) {
  TempFolder dir;
  Rig rig = testing::grid_rig(2);
  rig.add_shape_delta("flat", Positions::Zero(rig.num_vertices(), 3), "test");
  write_fbx(dir / "rig.fbx", rig);
  const Rig back = read_assimp_rig(dir / "rig.fbx");
  ASSERT_EQ(back.shape_names.back(), "flat");
  EXPECT_EQ(back.deltas.back().cwiseAbs().maxCoeff(), 0.0);
}

TEST(WriteFbx, BadInputsNameTheFile) {
  TempFolder dir;
  const Rig rig = testing::grid_rig(2);
  EXPECT_INPUT_ERROR(write_fbx(dir / "rig.glb", rig), "rig.glb", "must end in .fbx");
  Weights w = grid_weights();
  w.shape_names[0] = "cheekPuff";
  EXPECT_INPUT_ERROR(write_fbx(dir / "rig.fbx", rig, &w), "rig.fbx",
                     "weight column 'cheekPuff' is not a shape of the rig");
  w = grid_weights();
  w.frame_numbers[2] = 4;
  EXPECT_INPUT_ERROR(write_fbx(dir / "rig.fbx", rig, &w), "rig.fbx", "increasing (frame 4)");
  FbxWriteOptions o;
  o.fps = 0;
  EXPECT_INPUT_ERROR(write_fbx(dir / "rig.fbx", rig, nullptr, o), "fps must be positive");
  testing::write_text(dir / "blocker", "a file where the folder should be");
  EXPECT_INPUT_ERROR(write_fbx(dir / "blocker" / "rig.fbx", rig), "blocker/rig.fbx");
  EXPECT_FALSE(std::filesystem::exists(dir / "rig.fbx")) << "a refused write leaves nothing";
}

}  // namespace
}  // namespace fg
