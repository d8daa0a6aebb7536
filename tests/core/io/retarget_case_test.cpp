#include "core/io/retarget_case.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/gltf.hpp"
#include "core/io/obj.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

// A 3×3 grid of quads (16 vertices) with positions offset by `shift`.
Mesh grid(double shift) {
  Mesh m;
  m.V.resize(16, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) m.V.row(y * 4 + x) << x + shift, y * 1.5, 0.1 * x * y;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      m.face_sizes.push_back(4);
      m.face_vertices.insert(m.face_vertices.end(),
                             {y * 4 + x, y * 4 + x + 1, (y + 1) * 4 + x + 1, (y + 1) * 4 + x});
    }
  }
  return m;
}

RetargetCase small_case() {
  RetargetCase c;
  c.source_neutral = grid(0.0);
  c.source.fps = 24.0;
  for (int f = 1; f <= 3; ++f) {
    c.source.frame_numbers.push_back(f);
    Positions P = c.source_neutral->V;
    P.col(2).array() += 0.1 * f;
    c.source.frames.push_back(P);
  }
  c.target.neutral = grid(10.0);
  Positions up = Positions::Zero(16, 3);
  up(5, 1) = 0.25;
  c.target.add_shape_delta("jawOpen", up, "test");
  Positions side = Positions::Zero(16, 3);
  side(6, 0) = -1.0 / 3.0;
  c.target.add_shape_delta("browRaise_L", side, "test");
  c.target.regions.names = {"upper", "lower"};
  for (int v = 0; v < 16; ++v) c.target.regions.vertex_region.push_back(v < 8 ? 1 : 0);
  c.markers.markers = {
      {"a", 0, "", 1, "lower"}, {"b", 5, "", 6, "lower"}, {"c", 15, "", 14, "upper"}};
  c.truth = Animation{};
  c.truth->fps = 24.0;
  c.truth->frame_numbers = {1, 2, 3};
  for (int f = 1; f <= 3; ++f) c.truth->frames.push_back(c.target.evaluate(Eigen::Vector2d(f, 0)));
  return c;
}

TEST(RetargetCase, RoundTripsEveryFileExactly) {
  const RetargetCase c = small_case();
  TempFolder dir;
  write_case(dir / "case", c);
  for (const char* file :
       {"source/neutral.obj", "source/frames/frame_0001.obj", "source/frames/frame_0003.obj",
        "target/neutral.obj", "target/shapes/jawOpen.obj", "target/shapes/browRaise_L.obj",
        "regions.json", "markers.json", "truth/frame_0002.obj"})
    EXPECT_TRUE(std::filesystem::exists(dir / "case" / file)) << file;

  const RetargetCase back = read_case(dir / "case");
  ASSERT_TRUE(back.source_neutral);
  EXPECT_EQ(back.source_neutral->V, c.source_neutral->V);
  EXPECT_TRUE(same_topology(*back.source_neutral, *c.source_neutral));
  EXPECT_EQ(back.source.kind, Animation::Kind::FullMesh);
  EXPECT_EQ(back.source.fps, 24.0);
  EXPECT_EQ(back.source.frame_numbers, c.source.frame_numbers);
  for (size_t f = 0; f < 3; ++f) EXPECT_EQ(back.source.frames[f], c.source.frames[f]);
  // Shapes come back sorted by name; deltas are recomputed from the written positions.
  EXPECT_EQ(back.target.shape_names, (std::vector<std::string>{"browRaise_L", "jawOpen"}));
  EXPECT_EQ(back.target.neutral.V, c.target.neutral.V);
  EXPECT_TRUE(back.target.deltas[1].isApprox(c.target.deltas[0], 1e-15));
  EXPECT_EQ(back.target.shape_positions(0), c.target.shape_positions(1));
  EXPECT_EQ(back.target.regions.names, c.target.regions.names);
  EXPECT_EQ(back.target.regions.vertex_region, c.target.regions.vertex_region);
  ASSERT_EQ(back.markers.size(), 3);
  EXPECT_EQ(back.markers.markers[2].name, "c");
  EXPECT_EQ(back.markers.markers[2].source_vertex, 15);
  EXPECT_EQ(back.markers.markers[2].target_vertex, 14);
  EXPECT_EQ(back.markers.markers[2].region, "upper");
  ASSERT_TRUE(back.truth);
  EXPECT_EQ(back.truth->frames[2], c.truth->frames[2]);
}

TEST(RetargetCase, MocapSourceRoundTripsThroughMarkersCsv) {
  RetargetCase c = small_case();
  c.source_neutral.reset();
  c.source = Animation{};
  c.source.kind = Animation::Kind::MarkersOnly;
  c.source.fps = 60.0;
  c.source.marker_names = {"LMouth", "RMouth", "Nose"};
  for (int f = 10; f < 14; ++f) {
    c.source.frame_numbers.push_back(f);
    c.source.frames.push_back(Positions::Constant(3, 3, f * 0.1));
  }
  c.markers.markers = {{"a", -1, "LMouth", 1, "lower"}, {"b", -1, "Nose", 6, "upper"}};
  TempFolder dir;
  write_case(dir / "case", c);
  EXPECT_TRUE(std::filesystem::exists(dir / "case" / "source" / "markers.csv"));
  const RetargetCase back = read_case(dir / "case");
  EXPECT_FALSE(back.source_neutral);
  EXPECT_EQ(back.source.kind, Animation::Kind::MarkersOnly);
  EXPECT_EQ(back.source.marker_names, c.source.marker_names);
  EXPECT_EQ(back.source.frame_numbers, c.source.frame_numbers);
  EXPECT_EQ(back.source.fps, 60.0);
  EXPECT_EQ(back.source.frames[3], c.source.frames[3]);
  EXPECT_EQ(back.markers.markers[1].source_marker, "Nose");
}

TEST(RetargetCase, MarkerIndexOutOfRangeNamesMarkersJson) {
  TempFolder dir;
  write_case(dir / "case", small_case());
  write_text(dir / "case" / "markers.json",
             R"({"markers": [{"name": "a", "source_vertex": 0, "target_vertex": 16,
                              "region": "lower"}]})");
  EXPECT_INPUT_ERROR(read_case(dir / "case"), "markers.json", "marker 0 'a'", "target_vertex 16",
                     "out of range");
  write_text(dir / "case" / "markers.json",
             R"({"markers": [{"name": "a", "source_vertex": 99, "target_vertex": 1,
                              "region": "lower"}]})");
  EXPECT_INPUT_ERROR(read_case(dir / "case"), "markers.json", "source_vertex 99", "out of range");
}

TEST(RetargetCase, ShapeVertexCountMismatchNamesTheShapeFile) {
  TempFolder dir;
  write_case(dir / "case", small_case());
  write_text(dir / "case" / "target" / "shapes" / "jawOpen.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_case(dir / "case"), "jawOpen.obj", "3 vertices", "16");
}

TEST(RetargetCase, MissingTargetNeutralNamesIt) {
  TempFolder dir;
  write_case(dir / "case", small_case());
  std::filesystem::remove(dir / "case" / "target" / "neutral.obj");
  EXPECT_INPUT_ERROR(read_case(dir / "case"), "target/neutral.obj", "no such file");
}

TEST(RetargetCase, SourceMarkerThatIsNotInTheMocapIsAnError) {
  RetargetCase c = small_case();
  c.source_neutral.reset();
  c.source = Animation{};
  c.source.kind = Animation::Kind::MarkersOnly;
  c.source.marker_names = {"LMouth"};
  c.source.frame_numbers = {1};
  c.source.frames = {Positions::Zero(1, 3)};
  c.markers.markers = {{"a", -1, "Chin", 1, "lower"}};
  TempFolder dir;
  EXPECT_INPUT_ERROR(write_case(dir / "case", c), "markers.json", "'Chin'");
}

TEST(RetargetCase, GlbSourceAnimationIsEvaluatedIntoFrames) {
  const RetargetCase c = small_case();
  TempFolder dir;
  write_case(dir / "case", c);
  std::filesystem::remove_all(dir / "case" / "source" / "frames");
  std::filesystem::remove(dir / "case" / "case.json");  // the rate comes from the glb
  Rig source;
  source.neutral = *c.source_neutral;
  Positions lift = Positions::Zero(16, 3);
  lift.col(2).setConstant(0.5);
  source.add_shape_delta("lift", lift, "test");
  Weights w;
  w.shape_names = {"lift"};
  w.frame_numbers = {1, 2, 3, 4};
  w.W = Eigen::Vector4d(0.0, 0.25, 0.5, 1.0);
  GltfWriteOptions options;
  options.fps = 48.0;
  write_gltf(dir / "case" / "source" / "animation.glb", source, &w, options);

  const RetargetCase back = read_case(dir / "case");
  EXPECT_EQ(back.source.kind, Animation::Kind::FullMesh);
  EXPECT_EQ(back.source.fps, 48.0);
  EXPECT_EQ(back.source.frame_numbers, w.frame_numbers);
  ASSERT_EQ(back.source.num_frames(), 4);
  const Positions expected = (c.source_neutral->V + 0.5 * lift).cast<float>().cast<double>();
  EXPECT_TRUE(back.source.frames[2].isApprox(expected, 1e-6));
}

TEST(RetargetCase, TrcSourceAndTwoSourcesIsAnError) {
  RetargetCase c = small_case();
  c.source_neutral.reset();
  c.source = Animation{};
  c.source.kind = Animation::Kind::MarkersOnly;
  c.source.marker_names = {"LMouth", "RMouth", "Nose"};
  c.source.frame_numbers = {1};
  c.source.frames = {Positions::Zero(3, 3)};
  c.markers.markers = {{"a", -1, "LMouth", 1, "lower"}, {"b", -1, "Nose", 6, "upper"}};
  TempFolder dir;
  write_case(dir / "case", c);
  std::filesystem::copy_file(testing::fixture("markers.trc"),
                             dir / "case" / "source" / "markers.trc");
  EXPECT_INPUT_ERROR(read_case(dir / "case"), "source", "more than one source animation",
                     "markers.csv", "markers.trc");
  std::filesystem::remove(dir / "case" / "source" / "markers.csv");
  const RetargetCase back = read_case(dir / "case");
  EXPECT_EQ(back.source.fps, 120.0);
  EXPECT_EQ(back.source.num_frames(), 4);
  EXPECT_EQ(back.markers.markers[1].source_marker, "Nose");
}

TEST(RetargetCase, RewritingACaseLeavesNoStaleFramesOrShapes) {
  RetargetCase c = small_case();
  TempFolder dir;
  write_case(dir / "case", c);
  c.source.frames.pop_back();
  c.source.frame_numbers.pop_back();
  c.truth.reset();
  c.target.shape_names.pop_back();
  c.target.deltas.pop_back();
  write_case(dir / "case", c);
  const RetargetCase back = read_case(dir / "case");
  EXPECT_EQ(back.source.frame_numbers, (std::vector<int>{1, 2}));
  EXPECT_EQ(back.target.shape_names, (std::vector<std::string>{"jawOpen"}));
  EXPECT_FALSE(back.truth);
}

}  // namespace
}  // namespace fg
