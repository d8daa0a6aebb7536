// The Maya .anim writer, read back by a small parser of the format written here.
#include "core/io/maya_anim.hpp"

#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;

struct AnimFile {
  std::map<std::string, std::string> header;  // "timeUnit" → "ntsc", ...
  struct Curve {
    std::string attribute, leaf, node;
    std::vector<std::pair<double, double>> keys;  // (time, value)
    std::vector<std::string> tangents;            // "in/out" per key
  };
  std::vector<Curve> curves;
};

// Statements end in ';'; "anim ...;" opens a curve whose "keys { ... }" block follows.
AnimFile parse_anim(const std::string& text) {
  AnimFile file;
  std::istringstream in(text);
  std::string line;
  bool in_keys = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (in_keys) {
      if (first == "}") {
        in_keys = false;
        continue;
      }
      std::string value, in_tangent, out_tangent;
      words >> value >> in_tangent >> out_tangent;
      file.curves.back().keys.emplace_back(std::stod(first), std::stod(value));
      file.curves.back().tangents.push_back(in_tangent + "/" + out_tangent);
    } else if (first == "anim") {
      AnimFile::Curve c;
      words >> c.attribute >> c.leaf >> c.node;
      file.curves.push_back(c);
    } else if (first == "keys") {
      in_keys = true;
    } else if (file.curves.empty() && line.back() == ';') {
      std::string value;
      words >> value;
      file.header[first] = value.substr(0, value.size() - 1);
    }
  }
  return file;
}

Weights three_shapes() {
  Weights w;
  w.shape_names = {"jawOpen", "mouthSmile_L", "supplemental_0"};
  w.frame_numbers = {1, 2, 4};
  w.W.resize(3, 3);
  w.W << 0.1, 1.0 / 3, 0, 0.5, 0.123456789012345678, 1, 0, 0.75, 1e-9;
  return w;
}

TEST(WriteMayaAnim, OneLinearCurvePerShapeReadsBack) {
  TempFolder dir;
  const Weights w = three_shapes();
  MayaAnimOptions o;
  o.node = "faceShapes";
  write_maya_anim(dir / "w.anim", w, o);
  const AnimFile file = parse_anim(testing::read_text(dir / "w.anim"));
  EXPECT_EQ(file.header.at("animVersion"), "1.1");
  EXPECT_EQ(file.header.at("timeUnit"), "ntsc");  // 30 fps: keys on frame numbers
  EXPECT_EQ(file.header.at("startTime"), "1");
  EXPECT_EQ(file.header.at("endTime"), "4");
  ASSERT_EQ(file.curves.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const AnimFile::Curve& c = file.curves[k];
    EXPECT_EQ(c.attribute, "weight." + w.shape_names[k]);
    EXPECT_EQ(c.leaf, w.shape_names[k]);
    EXPECT_EQ(c.node, "faceShapes");
    ASSERT_EQ(c.keys.size(), 3u);
    for (int f = 0; f < 3; ++f) {
      EXPECT_EQ(c.keys[f].first, w.frame_numbers[f]);
      EXPECT_EQ(c.keys[f].second, w.W(f, k)) << "shortest exact digits";
      EXPECT_EQ(c.tangents[f], "linear/linear");
    }
  }
}

TEST(WriteMayaAnim, RatesMayaHasNoUnitForAreMilliseconds) {
  TempFolder dir;
  MayaAnimOptions o;
  o.fps = 120;
  write_maya_anim(dir / "a.anim", three_shapes(), o);
  EXPECT_EQ(parse_anim(testing::read_text(dir / "a.anim")).header.at("timeUnit"), "120fps");
  o.fps = 29.97;
  write_maya_anim(dir / "b.anim", three_shapes(), o);
  const AnimFile b = parse_anim(testing::read_text(dir / "b.anim"));
  EXPECT_EQ(b.header.at("timeUnit"), "millisec");
  EXPECT_NEAR(b.curves[0].keys[2].first, 4 / 29.97 * 1000, 1e-9);
}

TEST(WriteMayaAnim, BadInputsNameTheFile) {
  TempFolder dir;
  Weights w = three_shapes();
  MayaAnimOptions o;
  o.node = "blend shape";
  EXPECT_INPUT_ERROR(write_maya_anim(dir / "w.anim", w, o), "w.anim", "'blend shape'",
                     "not a Maya name");
  w.shape_names[1] = "2smile";
  EXPECT_INPUT_ERROR(write_maya_anim(dir / "w.anim", w), "w.anim", "'2smile'");
  w = three_shapes();
  w.frame_numbers = {1, 1, 2};
  EXPECT_INPUT_ERROR(write_maya_anim(dir / "w.anim", w), "w.anim", "increasing");
  testing::write_text(dir / "blocker", "");
  EXPECT_INPUT_ERROR(write_maya_anim(dir / "blocker" / "w.anim", three_shapes()), "blocker/w.anim");
  EXPECT_FALSE(std::filesystem::exists(dir / "w.anim"));
}

}  // namespace
}  // namespace fg
