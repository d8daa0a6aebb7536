#include "core/io/case_json.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(MarkersJson, RoundTripsVertexAndMocapMarkers) {
  MarkerSet set;
  set.markers = {{"lip_corner_L", 812, "", 640, "lower"}, {"brow_L", -1, "LBrow", 12, "upper"}};
  TempFolder dir;
  write_markers_json(dir / "markers.json", set);
  const std::string text = testing::read_text(dir / "markers.json");
  EXPECT_NE(text.find("\"source_marker\": \"LBrow\""), std::string::npos);
  EXPECT_EQ(text.find("\"source_vertex\": -1"), std::string::npos);
  const MarkerSet back = read_markers_json(dir / "markers.json");
  ASSERT_EQ(back.size(), 2);
  EXPECT_EQ(back.markers[0].name, "lip_corner_L");
  EXPECT_EQ(back.markers[0].source_vertex, 812);
  EXPECT_EQ(back.markers[0].target_vertex, 640);
  EXPECT_EQ(back.markers[0].region, "lower");
  EXPECT_EQ(back.markers[1].source_vertex, -1);
  EXPECT_EQ(back.markers[1].source_marker, "LBrow");
  EXPECT_EQ(back.region_names(), (std::vector<std::string>{"lower", "upper"}));
}

TEST(MarkersJson, MalformedJsonNamesTheLine) {
  TempFolder dir;
  write_text(dir / "m.json", "{\"markers\": [\n  {\"name\": \"a\",\n   \"region\" \"lower\"}]}");
  EXPECT_INPUT_ERROR(read_markers_json(dir / "m.json"), "m.json:3", "malformed JSON");
}

TEST(MarkersJson, FieldErrorsNameTheMarker) {
  TempFolder dir;
  const auto check = [&](const std::string& item, std::initializer_list<std::string> parts) {
    write_text(dir / "m.json",
               "{\"markers\": [{\"name\": \"ok\", \"source_vertex\": 1, "
               "\"target_vertex\": 1, \"region\": \"r\"}, " +
                   item + "]}");
    try {
      read_markers_json(dir / "m.json");
      ADD_FAILURE() << "no error for " << item;
    } catch (const InputError& e) {
      for (const std::string& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what() << " / " << part;
    }
  };
  check(R"({"source_vertex": 2, "target_vertex": 2, "region": "r"})",
        {"m.json", "marker 1", "\"name\""});
  check(R"({"name": "b", "source_vertex": -3, "target_vertex": 2, "region": "r"})",
        {"marker 1 'b'", "source_vertex", "non-negative"});
  check(R"({"name": "b", "source_vertex": 2, "target_vertex": "x", "region": "r"})",
        {"marker 1 'b'", "target_vertex"});
  check(R"({"name": "b", "target_vertex": 2, "region": "r"})", {"'b'", "exactly one"});
  check(R"({"name": "ok", "source_vertex": 2, "target_vertex": 2, "region": "r"})",
        {"'ok'", "appears twice"});
  check(R"({"name": "b", "source_vertex": 2, "target_vertex": 1, "region": "r"})",
        {"'b'", "target_vertex 1", "already used"});
  check(R"({"name": "b", "source_vertex": 2, "target_vertex": 3})", {"'b'", "\"region\""});
  write_text(dir / "n.json", R"({"points": []})");
  EXPECT_INPUT_ERROR(read_markers_json(dir / "n.json"), "n.json", "\"markers\"");
  EXPECT_INPUT_ERROR(read_markers_json(dir / "absent.json"), "absent.json", "no such file");
}

TEST(RegionsJson, RoundTripsOnOneLinePerArray) {
  Regions regions;
  regions.names = {"upper", "lower", "eyes"};
  regions.vertex_region = {0, 0, 1, 2, 1};
  TempFolder dir;
  write_regions_json(dir / "regions.json", regions);
  const std::string text = testing::read_text(dir / "regions.json");
  EXPECT_NE(text.find("\"target_vertex_region\": [0,0,1,2,1]"), std::string::npos) << text;
  const Regions back = read_regions_json(dir / "regions.json");
  EXPECT_EQ(back.names, regions.names);
  EXPECT_EQ(back.vertex_region, regions.vertex_region);
  EXPECT_EQ(back.vertices_of(1), (std::vector<int>{2, 4}));
}

TEST(RegionsJson, LabelOutOfRangeNamesTheElement) {
  TempFolder dir;
  write_text(dir / "r.json",
             R"({"regions": ["upper", "lower"], "target_vertex_region": [0, 1, 2]})");
  EXPECT_INPUT_ERROR(read_regions_json(dir / "r.json"), "r.json", "target_vertex_region[2]",
                     "2 regions");
  write_text(dir / "d.json", R"({"regions": ["upper", "upper"], "target_vertex_region": []})");
  EXPECT_INPUT_ERROR(read_regions_json(dir / "d.json"), "d.json", "'upper' appears twice");
  Regions bad;
  bad.names = {"a"};
  bad.vertex_region = {0, 1};
  EXPECT_INPUT_ERROR(write_regions_json(dir / "w.json", bad), "w.json", "vertex 1");
}

}  // namespace
}  // namespace fg
