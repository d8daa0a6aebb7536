#include "core/rig_description.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/bounded_lsq.hpp"
#include "core/error.hpp"
#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "core/shape_weights.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::TempFolder;
using testing::write_text;

const std::vector<std::string> kIctNames = {
    "eyeBlink_L", "eyeBlink_R", "eyeWide_L",  "eyeWide_R",    "jawLeft",     "jawRight",
    "jawOpen",    "mouthLeft",  "mouthRight", "mouthSmile_L", "mouthFrown_L"};

using Group = std::vector<std::string>;

bool has_pair(const std::vector<SymmetryPair>& pairs, const std::string& a, const std::string& b) {
  for (const SymmetryPair& p : pairs)
    if (p.left == a && p.right == b) return true;
  return false;
}

TEST(RigDescription, DefaultRelationsForIctNames) {
  const RigDescription d = default_rig_description(kIctNames);
  EXPECT_EQ(d.exclusive, (std::vector<Group>{{"eyeBlink_L", "eyeWide_L"},
                                             {"eyeBlink_R", "eyeWide_R"},
                                             {"mouthSmile_L", "mouthFrown_L"},
                                             {"jawLeft", "jawRight"},
                                             {"mouthLeft", "mouthRight"}}));
  EXPECT_EQ(d.symmetry.size(), 2u);  // eyeBlink, eyeWide (mouthSmile_R is absent)
  EXPECT_TRUE(has_pair(d.symmetry, "eyeBlink_L", "eyeBlink_R"));
  EXPECT_TRUE(has_pair(d.symmetry, "eyeWide_L", "eyeWide_R"));
}

TEST(RigDescription, DefaultRelationsForArkitSpellings) {
  const RigDescription d =
      default_rig_description({"EyeBlinkLeft", "eyeWideLeft", "browDownLeft", "browDownRight"});
  EXPECT_EQ(d.exclusive, (std::vector<Group>{{"EyeBlinkLeft", "eyeWideLeft"}}));
  EXPECT_EQ(d.symmetry, (std::vector<SymmetryPair>{{"browDownLeft", "browDownRight", 1.0}}));
}

TEST(RigDescription, ResolvesExplicitEntriesBeforeDefaults) {
  RigDescription d;
  d.shapes["jawOpen"] = {0.0, 1.4, 1.0, 0.0};
  d.shapes["absent"] = {0.0, 2.0, 1.0, 0.0};  // not a shape of this list: skipped
  d.symmetry.push_back({"eyeBlink_R", "eyeBlink_L", 3.0});
  d.inactive = {"mouthLeft"};
  const ShapeRelations r = resolve_shape_relations(d, kIctNames);
  ASSERT_EQ(r.size(), static_cast<int>(kIctNames.size()));
  EXPECT_EQ(r.upper[6], 1.4);
  EXPECT_EQ(r.upper[0], 1.0);
  EXPECT_FALSE(r.active[7]);
  EXPECT_FALSE(r.default_limits());
  ASSERT_EQ(r.symmetry.size(), 2u);  // the explicit blink pair, then the default eyeWide pair
  EXPECT_EQ(r.symmetry[0].left, 1);
  EXPECT_EQ(r.symmetry[0].weight, 3.0);
  EXPECT_EQ(r.exclusive.size(), 5u);

  RigDescription plain;
  plain.default_relations = false;
  const ShapeRelations none = resolve_shape_relations(plain, kIctNames);
  EXPECT_TRUE(none.default_limits());
  EXPECT_TRUE(none.exclusive.empty());
  EXPECT_TRUE(none.symmetry.empty());
}

TEST(RigDescription, FileRoundTrips) {
  RigDescription d;
  d.default_relations = false;
  d.shapes["jawOpen"] = {-0.1, 1.4, 1.2, 0.05};
  d.exclusive = {{"eyeBlink_L", "eyeWide_L", "jawOpen"}};
  d.symmetry = {{"eyeBlink_L", "eyeBlink_R", 0.5}};
  d.inactive = {"mouthLeft"};
  TempFolder dir;
  write_rig_description(dir / "rig.json", d);
  EXPECT_EQ(read_rig_description(dir / "rig.json", kIctNames), d);
}

TEST(RigDescription, ErrorsNameTheFileAndTheShape) {
  TempFolder dir;
  const auto path = dir / "rig.json";
  auto expect_error = [&](const std::string& text, std::initializer_list<std::string> parts) {
    write_text(path, text);
    try {
      read_rig_description(path, kIctNames);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      for (const std::string& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "message: " << e.what() << "\nmissing: " << part;
    }
  };
  expect_error(R"({"shapes": {"jawOpne": {"max": 2}}})", {"jawOpne", "does not have"});
  expect_error(R"({"shapes": {"jawOpen": {"min": 1, "max": 0.5}}})", {"jawOpen", "above max"});
  expect_error(R"({"shapes": {"jawOpen": {"maximum": 2}}})", {"jawOpen", "maximum", "unknown"});
  expect_error(R"({"shapes": {"jawOpen": {"multiplier": 0}}})", {"jawOpen", "multiplier"});
  expect_error(R"({"shapes": {"jawOpen": {"max": "big"}}})", {"jawOpen", "max", "number"});
  expect_error(R"({"limits": {}})", {"limits", "unknown"});
  expect_error(R"({"exclusive": [["jawOpen"]]})", {"exclusive group 0", "at least 2"});
  expect_error(R"({"exclusive": [["jawOpen", "jawOpen"]]})", {"jawOpen", "twice"});
  expect_error(R"({"symmetry": [{"left": "jawLeft", "right": "nope"}]})", {"nope", "symmetry"});
  expect_error(R"({"symmetry": [{"left": "jawLeft", "right": "jawRight", "weight": -1}]})",
               {"weight"});
  expect_error(R"({"inactive": ["x"]})", {"'x'"});
  expect_error("{\n\"shapes\": [\n", {":3", "malformed"});
}

TEST(RigDescription, ReadRigReadsTheFileBesideTheRig) {
  TempFolder dir;
  Rig rig = testing::grid_rig(3);
  write_rig_obj_folder(dir / "rig", rig);
  EXPECT_TRUE(read_rig(dir / "rig").description.empty());
  rig.description.shapes["jawOpen"] = {0.0, 1.5, 1.0, 0.0};
  write_rig_obj_folder(dir / "rig", rig);
  EXPECT_TRUE(std::filesystem::exists(dir / "rig" / "rig.json"));
  EXPECT_EQ(read_rig(dir / "rig").description, rig.description);
  write_text(dir / "rig" / "rig.json", R"({"shapes": {"jawOpen": {"max": 0.5, "min": 0.7}}})");
  EXPECT_INPUT_ERROR(read_rig(dir / "rig"), "rig.json", "jawOpen");
  rig.description = {};
  write_rig_obj_folder(dir / "rig", rig);  // a rig without a description removes the old file
  EXPECT_FALSE(std::filesystem::exists(dir / "rig" / "rig.json"));
  EXPECT_EQ(rig_description_path(dir / "rig"), dir / "rig" / "rig.json");
  EXPECT_EQ(rig_description_path(dir / "face.glb"), dir / "face.rig.json");
}

// A small well-posed problem: B #12×4, frames from known weights.
struct Problem {
  MatrixXd B, D, W_true;  // #rows×#K, #rows×#F, #F×#K
};

Problem make_problem(const MatrixXd& W_true) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Problem p;
  p.B.resize(12, W_true.cols());
  for (Eigen::Index i = 0; i < p.B.size(); ++i) p.B.data()[i] = normal(rng);
  p.W_true = W_true;
  p.D = p.B * W_true.transpose();
  return p;
}

ShapeRelations relations_for(const RigDescription& d, int K) {
  std::vector<std::string> names;
  for (int k = 0; k < K; ++k) names.push_back('s' + std::to_string(k));
  return resolve_shape_relations(d, names);
}

TEST(ShapeWeights, DefaultLimitsAreThePlainBoundedSolveBitForBit) {
  MatrixXd W_true(3, 4);
  W_true << 0.2, 1.3, -0.2, 0.5, 0.9, 0.1, 0.4, 1.0, 0.0, 0.6, 0.7, 0.3;
  const Problem p = make_problem(W_true);
  const WeightSolveOptions o{1e-4, 0.0};
  const MatrixXd W = solve_shape_weights(p.B, p.D, o, relations_for({}, 4));
  BoundedLsqOptions bo;
  bo.l2 = 1e-4 * p.B.colwise().squaredNorm().mean();
  const MatrixXd plain = solve_bounded_lsq_batch(BoundedLsqSolver(p.B, bo), p.D).W;
  EXPECT_EQ(W, plain);
  EXPECT_LE(W.maxCoeff(), 1.0);
  EXPECT_GE(W.minCoeff(), 0.0);
}

TEST(ShapeWeights, PerShapeLimitsLetWeightsLeaveTheUnitRangeOnlyWhereGiven) {
  MatrixXd W_true(2, 4);
  W_true << 0.2, 1.3, -0.2, 0.5, 0.9, 1.2, 0.4, 1.1;
  const Problem p = make_problem(W_true);
  RigDescription d;
  d.shapes["s1"] = {0.0, 1.5, 1.0, 0.0};
  d.shapes["s2"] = {-0.5, 1.0, 1.0, 0.0};
  const MatrixXd W = solve_shape_weights(p.B, p.D, {0.0, 0.0}, relations_for(d, 4));
  // s1 and s2 reach their true values; s3 is capped at 1 in the second frame.
  EXPECT_NEAR(W(0, 1), 1.3, 1e-9);
  EXPECT_NEAR(W(0, 2), -0.2, 1e-9);
  EXPECT_NEAR(W(0, 0), 0.2, 1e-9);
  EXPECT_EQ(W(1, 3), 1.0);
  EXPECT_LE(W.col(1).maxCoeff(), 1.5);
}

TEST(ShapeWeights, GainsAreFoldedIntoTheObjective) {
  MatrixXd W_true(2, 3);
  W_true << 0.2, 0.5, 0.3, 0.6, 0.9, 0.1;
  const Problem p = make_problem(W_true);
  RigDescription d;
  d.shapes["s0"] = {0.0, 1.0, 2.0, 0.1};  // output 2w + 0.1: 0.5 and 1.3 → capped at 1
  d.shapes["s2"] = {0.0, 1.0, 0.5, 0.0};  // output w / 2
  const MatrixXd W = solve_shape_weights(p.B, p.D, {0.0, 0.0}, relations_for(d, 3));
  EXPECT_NEAR(W(0, 0), 0.5, 1e-9);
  EXPECT_NEAR(W(0, 1), 0.5, 1e-9);
  EXPECT_NEAR(W(0, 2), 0.15, 1e-9);
  EXPECT_EQ(W(1, 0), 1.0);  // within its bounds, unlike a gain applied after the solve (1.3)
  // The second frame is the bounded fit in the fitted weights w = (u − 0.1) / 2 ≤ 0.45.
  BoundedLsqOptions bo;
  bo.upper_bounds = VectorXd::Ones(3);
  bo.upper_bounds[0] = 0.45;
  bo.lower_bounds = VectorXd::Zero(3);
  bo.lower_bounds[0] = -0.05;
  bo.upper_bounds[2] = 2.0;
  const VectorXd w = BoundedLsqSolver(p.B, bo).solve(p.D.col(1)).w;
  EXPECT_NEAR(W(1, 1), w[1], 1e-9);
  EXPECT_NEAR(W(1, 2), 0.5 * w[2], 1e-9);
}

TEST(ShapeWeights, InactiveShapesRestAndTheOthersAbsorbTheData) {
  MatrixXd W_true(1, 3);
  W_true << 0.2, 0.5, 0.3;
  const Problem p = make_problem(W_true);
  RigDescription d;
  d.inactive = {"s1"};
  d.shapes["s1"] = {0.2, 1.0, 1.0, 0.0};  // rests at clamp(0, 0.2, 1)
  const MatrixXd W = solve_shape_weights(p.B, p.D, {0.0, 0.0}, relations_for(d, 3));
  EXPECT_EQ(W(0, 1), 0.2);
  // The others fit d − 0.2·b1 by bounded least squares.
  MatrixXd B2(p.B.rows(), 2);
  B2 << p.B.col(0), p.B.col(2);
  const VectorXd w = BoundedLsqSolver(B2).solve(p.D.col(0) - 0.2 * p.B.col(1)).w;
  EXPECT_NEAR(W(0, 0), w[0], 1e-9);
  EXPECT_NEAR(W(0, 2), w[1], 1e-9);
  EXPECT_THROW(solve_shape_weights(p.B, p.D, {}, relations_for(d, 2)), InputError);
}

}  // namespace
}  // namespace fg
