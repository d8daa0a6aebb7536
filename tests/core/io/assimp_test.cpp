#include "core/io/assimp.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/rig.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(AssimpRig, HandWrittenFbxBlendShapesBecomeNamedShapes) {
  const Rig rig = read_rig(testing::fixture("morph_grid.fbx"));
  // FBX corners are unrolled by assimp and welded back: the 9 grid vertices, 4 quads.
  EXPECT_EQ(rig.num_vertices(), 9);
  ASSERT_EQ(rig.neutral.num_faces(), 4);
  for (int size : rig.neutral.face_sizes) EXPECT_EQ(size, 4);
  ASSERT_EQ(rig.shape_names, (std::vector<std::string>{"jawOpen", "smile_L"}));

  // Locate grid vertices by position: the welded order is assimp's corner order.
  const auto vertex_at = [&](double x, double y) {
    for (int v = 0; v < rig.num_vertices(); ++v)
      if (rig.neutral.V.row(v) == Eigen::RowVector3d(x, y, 0)) return v;
    return -1;
  };
  const int centre = vertex_at(1, 1);
  ASSERT_GE(centre, 0);
  EXPECT_EQ(rig.deltas[0].row(centre), Eigen::RowVector3d(0, 0, 0.5));
  EXPECT_EQ(rig.deltas[0].cwiseAbs().sum(), 0.5);
  EXPECT_EQ(rig.deltas[1].row(vertex_at(2, 0)), Eigen::RowVector3d(0.25, 0, 0));
  EXPECT_EQ(rig.deltas[1].row(vertex_at(2, 1)), Eigen::RowVector3d(0.25, 0, 0));
  EXPECT_EQ(rig.deltas[1].cwiseAbs().sum(), 0.5);
  // Every quad is a unit square of the grid.
  for (int f = 0; f < 4; ++f) {
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 4; ++k)
      sum += rig.neutral.V.row(rig.neutral.face_vertices[static_cast<size_t>(f * 4 + k)]);
    EXPECT_EQ((sum / 4).z(), 0.0);
    EXPECT_EQ(std::fmod(sum.x() / 4, 1.0), 0.5);
  }
}

TEST(AssimpRig, ColladaMorphsThatAssimpDropsAreAnErrorNotSilence) {
  EXPECT_INPUT_ERROR(read_rig(testing::fixture("morph_grid.dae")), "morph_grid.dae",
                     "morph controllers", "glTF");
}

TEST(AssimpRig, StaticColladaMeshIsARigWithoutShapes) {
  TempFolder dir;
  std::string text = testing::read_text(testing::fixture("morph_grid.dae"));
  // Drop the controller: the node instantiates the base geometry directly.
  text.erase(text.find("<library_controllers>"),
             text.find("</library_controllers>") + 21 - text.find("<library_controllers>"));
  text.replace(text.find("<instance_controller url=\"#base-morph\"/>"), 40,
               "<instance_geometry url=\"#base-mesh\"/>");
  write_text(dir / "static.dae", text);
  const Rig rig = read_assimp_rig(dir / "static.dae");
  EXPECT_EQ(rig.num_vertices(), 9);
  EXPECT_EQ(rig.neutral.num_faces(), 4);
  EXPECT_EQ(rig.num_shapes(), 0);
}

TEST(AssimpRig, MissingAndUnreadableFilesAreNamed) {
  EXPECT_INPUT_ERROR(read_assimp_rig("/nonexistent/face.fbx"), "/nonexistent/face.fbx",
                     "no such file");
  TempFolder dir;
  write_text(dir / "junk.fbx", "this is not an FBX file\n");
  EXPECT_INPUT_ERROR(read_rig(dir / "junk.fbx"), "junk.fbx", "cannot import");
}

}  // namespace
}  // namespace fg
