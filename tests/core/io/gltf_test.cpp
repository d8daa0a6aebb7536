#include "core/io/gltf.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "core/error.hpp"
#include "core/io/rig.hpp"
#include "tests/support/gltf_validator.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

Positions as_float32(const Positions& P) {
  return P.cast<float>().cast<double>();
}

Weights ramp_weights(const Rig& rig, int frames) {
  Weights w;
  w.shape_names = rig.shape_names;
  w.W.resize(frames, rig.num_shapes());
  for (int f = 0; f < frames; ++f) {
    w.frame_numbers.push_back(f + 1);
    for (int k = 0; k < rig.num_shapes(); ++k)
      w.W(f, k) = std::fmod(0.137 * (f + 1) * (k + 1), 1.0);
  }
  return w;
}

void expect_rig_matches_float32(const Rig& back, const Rig& rig) {
  ASSERT_EQ(back.num_vertices(), rig.num_vertices());
  EXPECT_EQ(back.neutral.V, as_float32(rig.neutral.V));
  // glTF has no quads: the neutral comes back fan-triangulated.
  const Triangles T = rig.neutral.triangulate();
  ASSERT_EQ(back.neutral.num_faces(), T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(back.neutral.face_vertices[static_cast<size_t>(t * 3 + c)], T(t, c));
  ASSERT_EQ(back.shape_names, rig.shape_names);
  for (int k = 0; k < rig.num_shapes(); ++k)
    EXPECT_EQ(back.deltas[static_cast<size_t>(k)], as_float32(rig.deltas[static_cast<size_t>(k)]))
        << rig.shape_names[static_cast<size_t>(k)];
}

class GltfRoundTrip : public ::testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(GltfRoundTrip, RigAndAnimationAreExactToFloat32) {
  const auto [file, separate] = GetParam();
  const Rig rig = testing::grid_rig(4);
  const Weights weights = ramp_weights(rig, 12);
  TempFolder dir;
  GltfWriteOptions options;
  options.fps = 24.0;
  options.separate_buffer = separate;
  write_gltf(dir / file, rig, &weights, options);
  if (separate) {
    EXPECT_TRUE(std::filesystem::exists(dir / "face.bin"));
  }

  expect_rig_matches_float32(read_gltf_rig(dir / file), rig);
  expect_rig_matches_float32(read_rig(dir / file), rig);

  const Weights back = read_gltf_weights(dir / file);
  EXPECT_EQ(back.shape_names, rig.shape_names);
  EXPECT_EQ(back.frame_numbers, weights.frame_numbers);
  EXPECT_EQ(back.W, weights.W.cast<float>().cast<double>());

  const Animation animation = read_gltf_animation(dir / file);
  EXPECT_EQ(animation.kind, Animation::Kind::FullMesh);
  EXPECT_EQ(animation.fps, 24.0);
  EXPECT_EQ(animation.frame_numbers, weights.frame_numbers);
  ASSERT_EQ(animation.num_frames(), 12);
  const Rig back_rig = read_gltf_rig(dir / file);
  EXPECT_TRUE(animation.frames[5].isApprox(back_rig.evaluate(back.W.row(5).transpose()), 1e-12));
}

TEST(WriteGltf, DenseAndSparseTargetsReadBackTheSame) {
  Rig rig = testing::grid_rig(4);
  Positions local = Positions::Zero(rig.num_vertices(), 3);
  local(7, 1) = 0.3;
  rig.add_shape_delta("local", local, "test");
  rig.add_shape_delta("still", Positions::Zero(rig.num_vertices(), 3), "test");
  TempFolder dir;
  GltfWriteOptions dense;
  dense.sparse_targets = false;
  write_gltf(dir / "dense.gltf", rig, nullptr, dense);
  write_gltf(dir / "sparse.gltf", rig);
  EXPECT_EQ(testing::read_text(dir / "dense.gltf").find("\"sparse\""), std::string::npos);
  EXPECT_NE(testing::read_text(dir / "sparse.gltf").find("\"sparse\""), std::string::npos);
  expect_rig_matches_float32(read_gltf_rig(dir / "dense.gltf"), rig);
  expect_rig_matches_float32(read_gltf_rig(dir / "sparse.gltf"), rig);
}

INSTANTIATE_TEST_SUITE_P(Containers, GltfRoundTrip,
                         ::testing::Values(std::pair{"face.glb", false},
                                           std::pair{"face.gltf", false},
                                           std::pair{"face.gltf", true}));

TEST(WriteGltf, StepInterpolationAndColumnsInAnyOrder) {
  const Rig rig = testing::grid_rig(2);
  Weights w;
  w.shape_names = {"browInnerUp", "jawOpen"};  // a subset, in another order
  w.frame_numbers = {0, 2, 5};
  w.W.resize(3, 2);
  w.W << 0.25, 0.5, 0.75, 1.0, 0.0, 0.125;
  TempFolder dir;
  GltfWriteOptions options;
  options.interpolation = GltfWriteOptions::Interpolation::Step;
  write_gltf(dir / "step.gltf", rig, &w, options);
  EXPECT_NE(testing::read_text(dir / "step.gltf").find("\"STEP\""), std::string::npos);
  const Weights back = read_gltf_weights(dir / "step.gltf");
  EXPECT_EQ(back.frame_numbers, w.frame_numbers);
  ASSERT_EQ(back.shape_names, rig.shape_names);
  EXPECT_EQ(back.W(1, rig.find_shape("jawOpen")), 1.0);
  EXPECT_EQ(back.W(1, rig.find_shape("browInnerUp")), 0.75);
  EXPECT_EQ(back.W(1, rig.find_shape("mouthSmile_L")), 0.0);
}

TEST(WriteGltf, SeparateBufferNameIsAValidUri) {
  const Rig rig = testing::grid_rig(2);
  TempFolder dir;
  GltfWriteOptions options;
  options.separate_buffer = true;
  write_gltf(dir / "my face.gltf", rig, nullptr, options);
  EXPECT_TRUE(std::filesystem::exists(dir / "my face.bin"));
  EXPECT_NE(testing::read_text(dir / "my face.gltf").find("\"my%20face.bin\""), std::string::npos);
  expect_rig_matches_float32(read_gltf_rig(dir / "my face.gltf"), rig);
}

TEST(WriteGltf, RigWithoutAnimationHasNoAnimations) {
  const Rig rig = testing::grid_rig(2);
  TempFolder dir;
  write_gltf(dir / "rig.glb", rig);
  expect_rig_matches_float32(read_gltf_rig(dir / "rig.glb"), rig);
  EXPECT_INPUT_ERROR(read_gltf_weights(dir / "rig.glb"), "rig.glb", "no animation");
}

TEST(WriteGltf, RejectsUnknownColumnsAndExtensions) {
  const Rig rig = testing::grid_rig(2);
  Weights w;
  w.shape_names = {"pucker"};
  w.frame_numbers = {1};
  w.W = Eigen::MatrixXd::Constant(1, 1, 0.5);
  TempFolder dir;
  EXPECT_INPUT_ERROR(write_gltf(dir / "x.glb", rig, &w), "x.glb", "'pucker'");
  EXPECT_INPUT_ERROR(write_gltf(dir / "x.fbx", rig), "x.fbx", ".gltf or .glb");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

TEST(ReadGltf, MissingFileNamesIt) {
  EXPECT_INPUT_ERROR(read_gltf_rig("/nonexistent/rig.glb"), "/nonexistent/rig.glb", "no such file");
}

TEST(ReadGltf, MalformedJsonNamesTheFile) {
  TempFolder dir;
  write_text(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  EXPECT_INPUT_ERROR(read_gltf_rig(dir / "bad.gltf"), "bad.gltf", "cannot read glTF");
}

TEST(ReadGltf, PrimitiveWithoutPositionsIsAnError) {
  TempFolder dir;
  // A valid buffer with one normal; the primitive has NORMAL but no POSITION.
  write_text(dir / "nopos.gltf", R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 12, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAIA/"}],
    "bufferViews": [{"buffer": 0, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 1, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"NORMAL": 0}}]}]
  })");
  EXPECT_INPUT_ERROR(read_gltf_rig(dir / "nopos.gltf"), "nopos.gltf", "mesh 0",
                     "primitive 0 has no POSITION");
}

TEST(ReadGltf, FileWithoutMeshesIsAnError) {
  TempFolder dir;
  write_text(dir / "empty.gltf", R"({"asset": {"version": "2.0"}})");
  EXPECT_INPUT_ERROR(read_gltf_rig(dir / "empty.gltf"), "empty.gltf", "no mesh");
}

TEST(ReadGltf, AccessorPastItsBufferIsAnError) {
  TempFolder dir;
  write_text(dir / "short.gltf", R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 12, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAIA/"}],
    "bufferViews": [{"buffer": 0, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]
  })");
  EXPECT_INPUT_ERROR(read_gltf_rig(dir / "short.gltf"), "short.gltf", "accessor 0", "runs past");
}

// The Khronos glTF validator (npm package gltf-validator) over every container written here
// (tests/support/gltf_validator.hpp: skipped when it is not installed, unless CI requires it).
TEST(WriteGltf, KhronosValidatorReportsNoErrors) {
  const Rig rig = testing::grid_rig(5);
  const Weights weights = ramp_weights(rig, 30);
  TempFolder dir;
  write_gltf(dir / "a.glb", rig, &weights);
  write_gltf(dir / "b.gltf", rig, &weights);
  GltfWriteOptions options;
  options.separate_buffer = true;
  options.interpolation = GltfWriteOptions::Interpolation::Step;
  write_gltf(dir / "c.gltf", rig, &weights, options);
  write_gltf(dir / "d.glb", rig);
  Rig local = testing::grid_rig(5);
  Positions one = Positions::Zero(local.num_vertices(), 3);
  one(3, 0) = -0.5;
  local.add_shape_delta("one_vertex", one, "test");
  local.add_shape_delta("still", Positions::Zero(local.num_vertices(), 3), "test");
  write_gltf(dir / "e.glb", local);
  FG_EXPECT_GLTF_VALID(
      {dir / "a.glb", dir / "b.gltf", dir / "c.gltf", dir / "d.glb", dir / "e.glb"});
}

}  // namespace
}  // namespace fg
