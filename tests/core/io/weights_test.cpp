#include "core/io/weights.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(WeightsCsv, RoundTripsExactly) {
  Weights w;
  w.shape_names = {"jawOpen", "mouthSmile_L", "browInnerUp_R"};
  w.frame_numbers = {1, 2, 5, 100};
  w.W.resize(4, 3);
  w.W << 0.1, 1.0 / 3.0, 0.0, 1.0, 2e-17, 0.7, 0.123456789012345678, 0.5, 1e-300, 0, 0, 0.999;
  TempFolder dir;
  write_weights_csv(dir / "w.csv", w);
  EXPECT_EQ(testing::read_text(dir / "w.csv").substr(0, 41),
            "frame,jawOpen,mouthSmile_L,browInnerUp_R\n");
  const Weights back = read_weights_csv(dir / "w.csv");
  EXPECT_EQ(back.shape_names, w.shape_names);
  EXPECT_EQ(back.frame_numbers, w.frame_numbers);
  EXPECT_EQ(back.W, w.W);
}

TEST(WeightsCsv, WrongFieldCountNamesTheLine) {
  TempFolder dir;
  write_text(dir / "w.csv", "frame,a,b\n1,0.5,0.5\n2,0.5\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "w.csv"), "w.csv:3", "2 fields", "3");
}

TEST(WeightsCsv, BadValuesNameTheLineAndColumn) {
  TempFolder dir;
  write_text(dir / "w.csv", "frame,a,b\n1,0.5,0.5\n\n2,0.5,x\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "w.csv"), "w.csv:4", "'b'", "'x'");
  write_text(dir / "n.csv", "frame,a\n1,nan\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "n.csv"), "n.csv:2", "NaN or infinite");
  write_text(dir / "f.csv", "frame,a\n1.5,0\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "f.csv"), "f.csv:2", "integer");
}

TEST(WeightsCsv, HeaderProblemsAreErrors) {
  TempFolder dir;
  write_text(dir / "w.csv", "time,a\n1,0.5\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "w.csv"), "w.csv:1", "'frame'");
  write_text(dir / "d.csv", "frame,a,a\n1,0.5,0.5\n");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "d.csv"), "d.csv:1", "'a' appears twice");
  write_text(dir / "e.csv", "");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "e.csv"), "e.csv", "empty");
  EXPECT_INPUT_ERROR(read_weights_csv(dir / "missing.csv"), "missing.csv", "no such file");
}

TEST(ArkitRule, LowersTheFirstLetterAndShortensSides) {
  EXPECT_EQ(arkit_rule_name("MouthSmileLeft"), "mouthSmile_L");
  EXPECT_EQ(arkit_rule_name("EyeBlinkRight"), "eyeBlink_R");
  EXPECT_EQ(arkit_rule_name("JawOpen"), "jawOpen");
  EXPECT_EQ(arkit_rule_name("MouthLeft"), "mouth_L");  // the rule itself; the rig decides
}

TEST(MapWeights, RuleDrivesBothHalvesAndReportsTheRest) {
  Weights capture;
  capture.shape_names = {"MouthSmileLeft", "BrowInnerUp", "CheekPuff", "JawOpen",
                         "MouthLeft",      "HeadYaw",     "TongueOut"};
  capture.frame_numbers = {1, 2};
  capture.W.resize(2, 7);
  capture.W << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1, 2, 3, 4, 5, 6, 7;
  const std::vector<std::string> rig = {"jawOpen",       "mouthSmile_L", "browInnerUp_L",
                                        "browInnerUp_R", "cheekPuff_L",  "cheekPuff_R",
                                        "mouthLeft",     "eyeBlink_L"};
  const MappedWeights m = map_weights_to_rig(capture, rig, {}, "test");
  EXPECT_EQ(m.weights.shape_names, rig);
  EXPECT_EQ(m.weights.frame_numbers, capture.frame_numbers);
  EXPECT_EQ(m.weights.W.row(0),
            (Eigen::RowVectorXd(8) << 0.4, 0.1, 0.2, 0.2, 0.3, 0.3, 0.5, 0).finished());
  EXPECT_EQ(m.unmapped_columns, (std::vector<std::string>{"HeadYaw", "TongueOut"}));
  EXPECT_EQ(m.undriven_shapes, (std::vector<std::string>{"eyeBlink_L"}));
}

TEST(MapWeights, MappingFileOverridesTheRuleCsvAndJson) {
  Weights capture;
  capture.shape_names = {"Smile", "Jaw", "HeadYaw", "Pout"};
  capture.frame_numbers = {7};
  capture.W.resize(1, 4);
  capture.W << 0.25, 0.5, 0.75, 1.0;
  const std::vector<std::string> rig = {"jawOpen", "smile_L", "smile_R", "pucker"};
  TempFolder dir;
  write_text(dir / "map.csv", "from,to\nSmile,smile_L\nSmile,smile_R\nJaw,jawOpen\nHeadYaw,\n");
  write_text(dir / "map.json", R"({"Smile": ["smile_L", "smile_R"], "Jaw": "jawOpen",
                                   "HeadYaw": []})");
  write_text(dir / "list.json", R"([{"from": "Smile", "to": ["smile_L", "smile_R"]},
                                    {"from": "Jaw", "to": "jawOpen"}, {"from": "HeadYaw", "to": ""}])");
  for (const char* file : {"map.csv", "map.json", "list.json"}) {
    const MappedWeights m = map_weights_to_rig(capture, rig, read_name_mapping(dir / file), file);
    EXPECT_EQ(m.weights.W.row(0), Eigen::RowVector4d(0.5, 0.25, 0.25, 0.0)) << file;
    EXPECT_EQ(m.unmapped_columns, (std::vector<std::string>{"Pout"})) << file;
    EXPECT_EQ(m.undriven_shapes, (std::vector<std::string>{"pucker"})) << file;
  }
}

TEST(MapWeights, TwoColumnsOnOneShapeIsAnError) {
  Weights capture;
  capture.shape_names = {"A", "B"};
  capture.frame_numbers = {1};
  capture.W = Eigen::MatrixXd::Zero(1, 2);
  const NameMapping mapping = {{"A", {"jawOpen"}}, {"B", {"jawOpen"}}};
  EXPECT_INPUT_ERROR(map_weights_to_rig(capture, {"jawOpen"}, mapping, "map.csv"), "map.csv",
                     "'A' and 'B'", "'jawOpen'");
}

TEST(NameMapping, MalformedFilesNameTheLine) {
  TempFolder dir;
  write_text(dir / "m.csv", "from,to\nA,b\nC,d,e\n");
  EXPECT_INPUT_ERROR(read_name_mapping(dir / "m.csv"), "m.csv:3", "from,to");
  write_text(dir / "m.json", "{\"A\": \"b\",\n \"C\": }\n");
  EXPECT_INPUT_ERROR(read_name_mapping(dir / "m.json"), "m.json:2", "malformed JSON");
  write_text(dir / "n.json", R"({"A": 3})");
  EXPECT_INPUT_ERROR(read_name_mapping(dir / "n.json"), "n.json", "\"A\"", "name or a list");
}

// The ICT shape names (file stems of ict-face/expressions).
std::vector<std::string> ict_shape_names() {
  std::vector<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::shared_data("ict-face/expressions")))
    if (entry.path().extension() == ".obj") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ArkitCapture, DaoPerformanceMapsOntoTheIctShapes) {
  const auto csv = testing::shared_data("performance/dao_arkit_weights.csv");
  if (!std::filesystem::exists(csv) ||
      !std::filesystem::is_directory(testing::shared_data("ict-face/expressions")))
    GTEST_SKIP() << "shared data absent: " << csv << " and ict-face/expressions are needed";
  const Capture capture = read_capture_csv(csv);
  EXPECT_EQ(capture.fps, 60.0);
  ASSERT_EQ(capture.weights.num_frames(), 180);
  EXPECT_EQ(capture.weights.num_shapes(), 52 + 9);  // 52 ARKit weights + head and eye rotations
  EXPECT_EQ(capture.weights.frame_numbers.front(), 5375735);  // Live Link Face counts from midnight
  EXPECT_TRUE(
      std::is_sorted(capture.weights.frame_numbers.begin(), capture.weights.frame_numbers.end()));

  const std::vector<std::string> ict = ict_shape_names();
  ASSERT_EQ(ict.size(), 57u);
  const MappedWeights m = map_weights_to_rig(capture.weights, ict, {}, csv.string());
  EXPECT_EQ(m.unmapped_columns,
            (std::vector<std::string>{"TongueOut", "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw",
                                      "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw", "RightEyePitch",
                                      "RightEyeRoll"}));
  EXPECT_EQ(m.undriven_shapes, (std::vector<std::string>{"PupilDilate_L", "PupilDilate_R",
                                                         "cheekRaiser_L", "cheekRaiser_R"}));
  const auto column = [&](const std::vector<std::string>& names, const std::string& name) {
    return static_cast<Eigen::Index>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const Eigen::VectorXd smile =
      capture.weights.W.col(column(capture.weights.shape_names, "MouthSmileLeft"));
  EXPECT_EQ(m.weights.W.col(column(ict, "mouthSmile_L")), smile);
  const Eigen::VectorXd brow =
      capture.weights.W.col(column(capture.weights.shape_names, "BrowInnerUp"));
  EXPECT_EQ(m.weights.W.col(column(ict, "browInnerUp_L")), brow);
  EXPECT_EQ(m.weights.W.col(column(ict, "browInnerUp_R")), brow);
  EXPECT_GT(brow.maxCoeff(), 0.0);
}

// The ARKit export run through the project's own capture reader and forward rule.
TEST(ArkitExport, ReadsBackThroughTheCaptureReader) {
  Weights w;
  w.shape_names = {"jawOpen",       "mouthSmile_L", "mouthSmile_R",  "browInnerUp_L",
                   "browInnerUp_R", "jawLeft",      "supplemental_0"};
  w.frame_numbers = {10, 11, 13};
  w.W.resize(3, 7);
  w.W << 0.1, 0.2, 0.3, 0.4, 0.6, 0.05, 0.9,  //
      1.0 / 3, 0, 1, 0.25, 0.25, 0, 0.1,      //
      0.7, 0.123456789012345678, 0, 0, 1, 0.5, 0;
  TempFolder dir;
  const ArkitWeights arkit = write_arkit_csv(dir / "arkit.csv", w, 60.0);
  EXPECT_EQ(arkit.merged_channels, (std::vector<std::string>{"BrowInnerUp"}));
  EXPECT_EQ(arkit.uncarried_shapes, (std::vector<std::string>{"supplemental_0"}));
  EXPECT_EQ(arkit.undriven_channels.size(), 52u - 5u);  // JawOpen, JawLeft, smiles, BrowInnerUp

  const Capture back = read_capture_csv(dir / "arkit.csv");
  EXPECT_EQ(back.fps, 60.0);
  EXPECT_EQ(back.weights.frame_numbers, w.frame_numbers);
  ASSERT_EQ(back.weights.num_shapes(), 52 + 9);
  EXPECT_TRUE(std::equal(arkit_channel_names().begin(), arkit_channel_names().end(),
                         back.weights.shape_names.begin()));
  const MappedWeights m = map_weights_to_rig(back.weights, w.shape_names, {}, "arkit.csv");
  EXPECT_EQ(m.undriven_shapes, (std::vector<std::string>{"supplemental_0"}));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m.weights.W.col(k), w.W.col(k)) << w.shape_names[k];
  EXPECT_EQ(m.weights.W.col(5), w.W.col(5)) << "JawLeft is a direction: jawLeft, not jaw_L";
  const Eigen::VectorXd brow = (w.W.col(3) + w.W.col(4)) / 2;  // the pair's mean, both halves
  EXPECT_TRUE(m.weights.W.col(3).isApprox(brow, 1e-15));
  EXPECT_TRUE(m.weights.W.col(4).isApprox(brow, 1e-15));
}

TEST(ArkitExport, LayoutIsTheSharedCapturesAndIctWeightsSurvive) {
  const auto csv = testing::shared_data("performance/dao_arkit_weights.csv");
  if (!std::filesystem::exists(csv) ||
      !std::filesystem::is_directory(testing::shared_data("ict-face/expressions")))
    GTEST_SKIP() << "shared data absent: " << csv << " and ict-face/expressions are needed";
  const Capture capture = read_capture_csv(csv);
  const std::vector<std::string> ict = ict_shape_names();
  const MappedWeights ict_weights = map_weights_to_rig(capture.weights, ict, {}, csv.string());
  TempFolder dir;
  const ArkitWeights arkit = write_arkit_csv(dir / "arkit.csv", ict_weights.weights, capture.fps);
  EXPECT_EQ(arkit.merged_channels, (std::vector<std::string>{"BrowInnerUp", "CheekPuff"}));
  EXPECT_EQ(arkit.undriven_channels, (std::vector<std::string>{"TongueOut"}));
  EXPECT_EQ(arkit.uncarried_shapes, (std::vector<std::string>{"PupilDilate_L", "PupilDilate_R",
                                                              "cheekRaiser_L", "cheekRaiser_R"}));
  const std::string shared = testing::read_text(csv);
  const std::string header = shared.substr(0, shared.find_first_of("\r\n"));  // it has CRLFs
  const std::string ours = testing::read_text(dir / "arkit.csv");
  EXPECT_EQ(ours.substr(0, ours.find('\n')), header) << "the shared capture's columns, in order";
  const Capture back = read_capture_csv(dir / "arkit.csv");
  const MappedWeights again = map_weights_to_rig(back.weights, ict, {}, "arkit.csv");
  // Every channel the capture had comes back exactly (TongueOut has no ICT shape either way).
  EXPECT_EQ(again.weights.W, ict_weights.weights.W);
}

TEST(ArkitExport, BadInputsNameTheFile) {
  Weights w;
  w.shape_names = {"jawOpen"};
  w.frame_numbers = {1};
  w.W = Eigen::MatrixXd::Constant(1, 1, std::nan(""));
  TempFolder dir;
  EXPECT_INPUT_ERROR(write_arkit_csv(dir / "a.csv", w, 30), "a.csv",
                     "channel 'JawOpen' at frame 1");
  w.W(0, 0) = 0.5;
  EXPECT_INPUT_ERROR(write_arkit_csv(dir / "a.csv", w, 0), "a.csv", "fps must be positive");
  testing::write_text(dir / "blocker", "");
  EXPECT_INPUT_ERROR(write_arkit_csv(dir / "blocker" / "a.csv", w, 30), "blocker/a.csv");
}

}  // namespace
}  // namespace fg
