#include "core/markers.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

MarkerSet three_markers() {
  MarkerSet set;
  set.markers = {{"brow_L", 10, "", 100, "upper"},
                 {"lip_L", 20, "", 200, "lower"},
                 {"lip_R", 30, "", 300, "lower"}};
  return set;
}

TEST(MarkerSet, RegionsAndIndexLists) {
  const MarkerSet set = three_markers();
  EXPECT_EQ(set.region_names(), (std::vector<std::string>{"upper", "lower"}));
  EXPECT_EQ(set.indices_in_region("lower"), (std::vector<int>{1, 2}));
  EXPECT_EQ(set.source_vertices(), (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(set.target_vertices(), (std::vector<int>{100, 200, 300}));
  set.validate("ok", 31, 301);
  set.validate("unknown counts", -1, -1);
}

TEST(MarkerSet, ValidateNamesTheMarker) {
  EXPECT_INPUT_ERROR(MarkerSet{}.validate("m.json", -1, -1), "m.json", "no markers");
  const MarkerSet good = three_markers();
  EXPECT_INPUT_ERROR(good.validate("m.json", 30, -1), "marker 2 'lip_R'", "source_vertex 30",
                     "out of range", "30 vertices");
  EXPECT_INPUT_ERROR(good.validate("m.json", -1, 300), "marker 2 'lip_R'", "target_vertex 300");
  MarkerSet set = three_markers();
  set.markers[1].name = "brow_L";
  EXPECT_INPUT_ERROR(set.validate("m.json", -1, -1), "marker 1 'brow_L' appears twice");
  set = three_markers();
  set.markers[2].target_vertex = 100;
  EXPECT_INPUT_ERROR(set.validate("m.json", -1, -1), "'lip_R'", "already used");
  set = three_markers();
  set.markers[0].source_vertex = -1;
  EXPECT_INPUT_ERROR(set.validate("m.json", -1, -1), "'brow_L'", "neither");
  set.markers[0].source_marker = "LBrow";
  set.validate("mocap", -1, -1);
  set.markers[1].region.clear();
  EXPECT_INPUT_ERROR(set.validate("m.json", -1, -1), "'lip_L' has no region");
  set = three_markers();
  set.markers[0].target_vertex = -1;
  EXPECT_INPUT_ERROR(set.validate("m.json", -1, -1), "'brow_L'", "target_vertex -1");
}

}  // namespace
}  // namespace fg
