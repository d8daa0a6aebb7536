#include "core/io/animation.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/io/obj.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

Animation three_frames(const Mesh& mesh, std::vector<int> numbers) {
  Animation a;
  a.fps = 25.0;
  a.frame_numbers = std::move(numbers);
  for (size_t f = 0; f < a.frame_numbers.size(); ++f) {
    Positions P = mesh.V;
    P.col(1).array() += 0.01 * static_cast<double>(f + 1);
    a.frames.push_back(P);
  }
  return a;
}

TEST(ObjSequence, WrittenFramesReadBackByFolderAndByPattern) {
  const Mesh mesh = testing::grid_rig(2).neutral;
  const Animation a = three_frames(mesh, {1, 2, 10});
  TempFolder dir;
  write_obj_sequence(dir / "frames", mesh, a);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "frame_0010.obj"));
  for (const auto& source : {dir / "frames", dir / "frames" / "frame_%04d.obj"}) {
    const Animation back = read_obj_sequence(source, 25.0);
    EXPECT_EQ(back.kind, Animation::Kind::FullMesh);
    EXPECT_EQ(back.fps, 25.0);
    EXPECT_EQ(back.frame_numbers, a.frame_numbers) << source;
    for (size_t f = 0; f < 3; ++f) EXPECT_EQ(back.frames[f], a.frames[f]);
  }
}

TEST(ObjSequence, PatternSelectsOnlyItsFiles) {
  const Mesh mesh = testing::grid_rig(2).neutral;
  TempFolder dir;
  write_obj(dir / "shot_7.obj", mesh);
  write_obj(dir / "shot_12.obj", mesh);
  write_obj(dir / "other_3.obj", mesh);
  write_text(dir / "shot_5.txt", "not a frame");
  EXPECT_EQ(read_obj_sequence(dir / "shot_%d.obj").frame_numbers, (std::vector<int>{7, 12}));
  EXPECT_EQ(read_obj_sequence(dir.path()).frame_numbers.size(), 3u);
}

TEST(ObjSequence, ErrorsNameTheFrameOrPattern) {
  const Mesh mesh = testing::grid_rig(2).neutral;
  TempFolder dir;
  write_obj(dir / "f_0001.obj", mesh);
  write_text(dir / "f_0002.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "f_%04d.obj"), "f_0002.obj", "3 vertices",
                     "f_0001.obj has 9");
  write_obj(dir / "f_2.obj", mesh);
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "f_%d.obj"), "frame 2 appears twice");
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "g_%04d.obj"), "g_%04d.obj", "no numbered OBJ");
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "f_%d_%d.obj"), "exactly one %d");
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "plain.obj"), "plain.obj", "frame pattern");
  write_text(dir / "bad" / "frame_0001.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_INPUT_ERROR(read_obj_sequence(dir / "bad"), "frame_0001.obj:4", "out of range");
}

TEST(ObjSequence, WriteRefusesMarkerAnimationsAndWrongVertexCounts) {
  const Mesh mesh = testing::grid_rig(2).neutral;
  TempFolder dir;
  Animation markers = three_frames(mesh, {1, 2, 3});
  markers.kind = Animation::Kind::MarkersOnly;
  EXPECT_INPUT_ERROR(write_obj_sequence(dir / "a", mesh, markers), "full-mesh");
  const Mesh other = testing::grid_rig(3).neutral;
  EXPECT_INPUT_ERROR(write_obj_sequence(dir / "b", other, three_frames(mesh, {1, 2, 3})),
                     "9 vertices", "16");
}

}  // namespace
}  // namespace fg
