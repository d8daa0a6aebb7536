#include "core/animation.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

Animation markers_animation() {
  Animation a;
  a.kind = Animation::Kind::MarkersOnly;
  a.fps = 60;
  a.marker_names = {"A", "B"};
  a.frame_numbers = {1, 2, 4};
  for (int f = 0; f < 3; ++f) a.frames.push_back(Positions::Constant(2, 3, f));
  return a;
}

TEST(Animation, Accessors) {
  const Animation a = markers_animation();
  EXPECT_EQ(a.num_frames(), 3);
  EXPECT_EQ(a.points_per_frame(), 2);
  EXPECT_EQ(a.find_marker("B"), 1);
  EXPECT_EQ(a.find_marker("C"), -1);
  EXPECT_EQ(Animation{}.points_per_frame(), 0);
  a.validate("ok");
}

TEST(Animation, ValidateNamesTheFrame) {
  EXPECT_INPUT_ERROR(Animation{}.validate("a.csv"), "a.csv", "no frames");
  Animation a = markers_animation();
  a.frame_numbers.pop_back();
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "2 frame numbers for 3 frames");
  a = markers_animation();
  a.fps = 0;
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "fps");
  a = markers_animation();
  a.marker_names.pop_back();
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "1 marker names for 2 markers");
  a = markers_animation();
  a.frames[2] = Positions::Zero(3, 3);
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "frame 4 has 3 points");
  a = markers_animation();
  a.frame_numbers[2] = 2;
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "frame 2 does not follow frame 2");
  a = markers_animation();
  a.frames[1](1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_INPUT_ERROR(a.validate("a.csv"), "a.csv: frame 2", "vertex 1");
}

}  // namespace
}  // namespace fg
