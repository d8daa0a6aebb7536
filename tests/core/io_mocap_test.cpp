#include "core/io_mocap.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(MarkerTrc, ReadsTheStandardHeaderBlock) {
  const Animation a = read_marker_trc(testing::fixture("markers.trc"));
  EXPECT_EQ(a.kind, Animation::Kind::MarkersOnly);
  EXPECT_EQ(a.fps, 120.0);
  EXPECT_EQ(a.marker_names, (std::vector<std::string>{"LMouth", "RMouth", "Nose"}));
  EXPECT_EQ(a.frame_numbers, (std::vector<int>{1, 2, 3, 4}));
  ASSERT_EQ(a.num_frames(), 4);
  EXPECT_EQ(a.frames[2].row(1), Eigen::RowVector3d(25.7, -40.6, 80.5));
  EXPECT_EQ(a.frames[3](2, 1), 0.3);
  EXPECT_EQ(read_mocap(testing::fixture("markers.trc")).frames[3], a.frames[3]);
}

TEST(MarkerTrc, GapNamesTheLineAndMarker) {
  TempFolder dir;
  std::string text = testing::read_text(testing::fixture("markers.trc"));
  const size_t row = text.find("3\t0.016667");
  text.replace(text.find("25.7", row), 4, "");
  write_text(dir / "gap.trc", text);
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "gap.trc"), "gap.trc:9", "'RMouth'", "gap");
}

TEST(MarkerTrc, HeaderErrorsNameTheFile) {
  TempFolder dir;
  write_text(dir / "not.trc", "hello\n");
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "not.trc"), "not.trc:1", "PathFileType");
  std::string text = testing::read_text(testing::fixture("markers.trc"));
  text.replace(text.find("\t3\tmm"), 5, "\t4\tmm");
  write_text(dir / "count.trc", text);
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "count.trc"), "count.trc:4", "NumMarkers is 4");
}

TEST(MarkerCsv, ReadsTimeAndXyzColumns) {
  const Animation a = read_marker_csv(testing::fixture("markers.csv"));
  EXPECT_EQ(a.marker_names, (std::vector<std::string>{"LMouth", "RMouth"}));
  EXPECT_EQ(a.fps, 25.0);
  EXPECT_EQ(a.frame_numbers, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(a.frames[1].row(0), Eigen::RowVector3d(-2.53, -4.02, 8.05));
}

TEST(MarkerCsv, RoundTripsThroughWriteMarkerCsv) {
  Animation a;
  a.kind = Animation::Kind::MarkersOnly;
  a.fps = 60.0;
  a.marker_names = {"A", "B"};
  a.frame_numbers = {3, 4, 7};
  for (int f = 0; f < 3; ++f) a.frames.push_back(Positions::Constant(2, 3, 1.0 / (f + 3)));
  TempFolder dir;
  write_marker_csv(dir / "m.csv", a);
  const Animation back = read_marker_csv(dir / "m.csv");
  EXPECT_EQ(back.marker_names, a.marker_names);
  EXPECT_EQ(back.frame_numbers, a.frame_numbers);
  EXPECT_EQ(back.fps, 60.0);
  for (size_t f = 0; f < 3; ++f) EXPECT_EQ(back.frames[f], a.frames[f]);
}

TEST(MarkerCsv, ColumnProblemsAreErrors) {
  TempFolder dir;
  write_text(dir / "a.csv", "frame,A_x,A_y,A_z\n1,0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "a.csv"), "a.csv:1", "'time'");
  write_text(dir / "b.csv", "time,A_x,A_y\n0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "b.csv"), "b.csv:1", "'A'", "_z");
  write_text(dir / "c.csv", "time,A_x,A_y,A_z\n0,0,0,0\n0.1,0,,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "c.csv"), "c.csv:3", "'A_y'");
  write_text(dir / "d.csv", "time,A_x,A_y,A_z\n0.1,0,0,0\n0.1,0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "d.csv"), "d.csv:3", "does not follow");
  write_text(dir / "e.csv", "time,A_x,A_y,A_z,junk\n0,0,0,0,1\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "e.csv"), "e.csv:1", "'junk'");
  EXPECT_INPUT_ERROR(read_mocap(dir / "x.bvh"), "x.bvh", ".csv or .trc");
}

}  // namespace
}  // namespace fg
