#include "core/io/mocap.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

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

// An occluded marker (its fields empty in frame 3) is filled linearly between frames 2 and 4,
// and the fill is recorded; with max_gap 0 the same gap is filled but recorded as dropped.
TEST(MarkerTrc, GapsAreFilledUpToMaxGap) {
  TempFolder dir;
  std::string text = testing::read_text(testing::fixture("markers.trc"));
  const size_t row = text.find("3\t0.016667");
  text.replace(text.find("25.7\t-40.6\t80.5", row), 15, "\t\t");
  write_text(dir / "gap.trc", text);
  const Animation a = read_marker_trc(dir / "gap.trc");
  const Animation full = read_marker_trc(testing::fixture("markers.trc"));
  EXPECT_TRUE(a.frames[2].row(1).isApprox(0.5 * (full.frames[1].row(1) + full.frames[3].row(1))));
  EXPECT_EQ(a.frames[2].row(0), full.frames[2].row(0)) << "other markers are untouched";
  ASSERT_EQ(a.gap_fills.size(), 1u);
  EXPECT_EQ(a.gap_fills[0].marker, "RMouth");
  EXPECT_EQ(a.gap_fills[0].first_frame, 3);
  EXPECT_EQ(a.gap_fills[0].last_frame, 3);
  EXPECT_EQ(a.gap_fills[0].method, "linear");
  const Animation dropped = read_marker_trc(dir / "gap.trc", 0);
  EXPECT_EQ(dropped.frames[2], a.frames[2]) << "the placeholder positions are the same fill";
  ASSERT_EQ(dropped.gap_fills.size(), 1u);
  EXPECT_EQ(dropped.gap_fills[0].method, "dropped");
}

// A gap at the end of the take is held at the last recorded position; trailing empty markers may
// be left out of a row, but a marker cut inside (a truncated row) is an error.
TEST(MarkerTrc, EndGapsAreHeldAndTruncatedRowsRefused) {
  TempFolder dir;
  std::string text = testing::read_text(testing::fixture("markers.trc"));
  text.replace(text.find("\t0.0\t0.3\t100.1"), 15, "");
  write_text(dir / "end.trc", text);
  const Animation a = read_marker_trc(dir / "end.trc");
  EXPECT_EQ(a.frames[3].row(2), a.frames[2].row(2));
  ASSERT_EQ(a.gap_fills.size(), 1u);
  EXPECT_EQ(a.gap_fills[0].method, "hold");
  text = testing::read_text(testing::fixture("markers.trc"));
  text.replace(text.find("\t0.3\t100.1"), 10, "");
  write_text(dir / "cut.trc", text);
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "cut.trc"), "cut.trc:10", "marker 'Nose' is missing");
}

TEST(MarkerTrc, DuplicateMarkerNamesAreErrors) {
  TempFolder dir;
  std::string text = testing::read_text(testing::fixture("markers.trc"));
  std::string same = text, cased = text;
  same.replace(same.find("RMouth"), 6, "LMouth");
  write_text(dir / "same.trc", same);
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "same.trc"), "same.trc:4", "'LMouth' appears twice");
  cased.replace(cased.find("RMouth"), 6, "lmouth");
  write_text(dir / "cased.trc", cased);
  EXPECT_INPUT_ERROR(read_marker_trc(dir / "cased.trc"), "cased.trc:4",
                     "markers 'LMouth' and 'lmouth' differ only in case");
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

// A marker missing in frames 2-3 of 5 (one empty coordinate is enough) is interpolated between
// frames 1 and 4; with max_gap 1 that gap is dropped, the one at the end still held unless it
// is longer too. A marker never recorded is refused.
TEST(MarkerCsv, GapsAreFilledLinearlyInFrameNumber) {
  TempFolder dir;
  write_text(dir / "g.csv",
             "frame,time,A_x,A_y,A_z,B_x,B_y,B_z\n1,0,0,0,0,9,9,9\n2,0.1,,,,9,9,9\n"
             "3,0.2,0,,0,9,9,9\n4,0.3,3,6,9,9,9,9\n5,0.4,,,,9,9,9\n");
  const Animation a = read_marker_csv(dir / "g.csv");
  EXPECT_EQ(a.frames[1].row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(a.frames[2].row(0), Eigen::RowVector3d(2, 4, 6));
  EXPECT_EQ(a.frames[4].row(0), Eigen::RowVector3d(3, 6, 9));
  ASSERT_EQ(a.gap_fills.size(), 2u);
  EXPECT_EQ(a.gap_fills[0].first_frame, 2);
  EXPECT_EQ(a.gap_fills[0].last_frame, 3);
  EXPECT_EQ(a.gap_fills[1].method, "hold");
  const Animation short_gaps = read_marker_csv(dir / "g.csv", std::nullopt, 1);
  ASSERT_EQ(short_gaps.gap_fills.size(), 2u);
  EXPECT_EQ(short_gaps.gap_fills[0].method, "dropped");
  EXPECT_EQ(short_gaps.gap_fills[1].method, "hold");
  EXPECT_EQ(read_marker_csv(dir / "g.csv", std::nullopt, 0).gap_fills[1].method, "dropped");
  write_text(dir / "never.csv", "time,A_x,A_y,A_z\n0,,,\n0.1,,,\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "never.csv"), "never.csv", "no recorded frame");
}

TEST(MarkerCsv, ColumnProblemsAreErrors) {
  TempFolder dir;
  write_text(dir / "a.csv", "frame,A_x,A_y,A_z\n1,0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "a.csv"), "a.csv:1", "'time'");
  write_text(dir / "b.csv", "time,A_x,A_y\n0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "b.csv"), "b.csv:1", "'A'", "_z");
  write_text(dir / "c.csv", "time,A_x,A_y,A_z\n0,0,0,0\n,0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "c.csv"), "c.csv:3", "column 'time' is empty");
  write_text(dir / "f.csv", "time,A_x,A_y,A_z,a_x,a_y,a_z\n0,0,0,0,1,1,1\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "f.csv"), "f.csv:1",
                     "markers 'A' and 'a' differ only in case");
  write_text(dir / "d.csv", "time,A_x,A_y,A_z\n0.1,0,0,0\n0.1,0,0,0\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "d.csv"), "d.csv:3", "does not follow");
  write_text(dir / "e.csv", "time,A_x,A_y,A_z,junk\n0,0,0,0,1\n");
  EXPECT_INPUT_ERROR(read_marker_csv(dir / "e.csv"), "e.csv:1", "'junk'");
  EXPECT_INPUT_ERROR(read_mocap(dir / "x.bvh"), "x.bvh", ".csv or .trc");
}

}  // namespace
}  // namespace fg
