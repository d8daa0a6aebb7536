#include "core/io/rig.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/obj.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(RigObjFolder, RoundTripsAndSortsShapesByName) {
  const Rig rig = testing::grid_rig(3);
  TempFolder dir;
  write_rig_obj_folder(dir / "rig", rig);
  const Rig back = read_rig(dir / "rig");
  EXPECT_EQ(back.shape_names, (std::vector<std::string>{"browInnerUp", "jawOpen", "mouthSmile_L"}));
  EXPECT_EQ(back.neutral.V, rig.neutral.V);
  EXPECT_TRUE(same_topology(back.neutral, rig.neutral));
  for (int k = 0; k < back.num_shapes(); ++k) {
    const int original = rig.find_shape(back.shape_names[static_cast<size_t>(k)]);
    EXPECT_EQ(back.shape_positions(k), rig.shape_positions(original));
  }
}

TEST(RigObjFolder, ShapesBesideTheNeutralWithoutAShapesFolder) {
  const Rig rig = testing::grid_rig(2);
  TempFolder dir;
  write_obj(dir / "flat" / "neutral.obj", rig.neutral);
  write_obj(dir / "flat" / "b.obj", with_positions(rig.neutral, rig.shape_positions(1)));
  write_obj(dir / "flat" / "a.obj", with_positions(rig.neutral, rig.shape_positions(0)));
  const Rig back = read_rig(dir / "flat");
  EXPECT_EQ(back.shape_names, (std::vector<std::string>{"a", "b"}));
}

TEST(RigObjFolder, ShapeVertexCountMismatchNamesTheFile) {
  const Rig rig = testing::grid_rig(2);
  TempFolder dir;
  write_rig_obj_folder(dir / "rig", rig);
  write_text(dir / "rig" / "shapes" / "jawOpen.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_rig(dir / "rig"), "shapes/jawOpen.obj", "3 vertices",
                     "neutral.obj has 9");
}

TEST(RigObjFolder, ShapeWithOtherFacesNamesTheFile) {
  Rig rig = testing::grid_rig(2);
  TempFolder dir;
  write_rig_obj_folder(dir / "rig", rig);
  Mesh shuffled = rig.neutral;
  std::swap(shuffled.face_vertices[0], shuffled.face_vertices[1]);
  write_obj(dir / "rig" / "shapes" / "jawOpen.obj", shuffled);
  EXPECT_INPUT_ERROR(read_rig(dir / "rig"), "jawOpen.obj", "faces differ");
}

TEST(RigObjFolder, MissingPiecesAreNamed) {
  TempFolder dir;
  std::filesystem::create_directories(dir / "empty");
  EXPECT_INPUT_ERROR(read_rig(dir / "empty"), "empty", "neutral.obj");
  EXPECT_INPUT_ERROR(read_rig(dir / "nothing"), "nothing", "no such file");
  const Rig rig = testing::grid_rig(2);
  write_obj(dir / "n.obj", rig.neutral);
  EXPECT_INPUT_ERROR(read_rig_obj_folder(dir / "n.obj", dir / "none"), "none", "no such folder");
}

TEST(RigObjFolder, UnwritableShapeNameIsAnError) {
  Rig rig = testing::grid_rig(2);
  rig.shape_names[0] = "../escape";
  TempFolder dir;
  EXPECT_INPUT_ERROR(write_rig_obj_folder(dir / "rig", rig), "'../escape'", "file name");
}

}  // namespace
}  // namespace fg
