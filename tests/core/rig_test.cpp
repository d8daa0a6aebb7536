#include "core/rig.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

TEST(Rig, EvaluateIsNeutralPlusWeightedDeltas) {
  const Rig rig = testing::grid_rig(2);
  const Eigen::Vector3d w(0.5, 0.0, -1.0);
  const Positions P = rig.evaluate(w);
  EXPECT_TRUE(P.isApprox(rig.neutral.V + 0.5 * rig.deltas[0] - rig.deltas[2]));
  EXPECT_EQ(rig.evaluate(Eigen::Vector3d::Zero()), rig.neutral.V);
  EXPECT_EQ(rig.shape_positions(1), rig.neutral.V + rig.deltas[1]);
  EXPECT_EQ(rig.find_shape("mouthSmile_L"), 1);
  EXPECT_EQ(rig.find_shape("nope"), -1);
}

TEST(Rig, AddShapeChecksCountNameAndValues) {
  Rig rig = testing::grid_rig(2);
  EXPECT_INPUT_ERROR(rig.add_shape_positions("x", Positions::Zero(3, 3), "shapes/x.obj"),
                     "shapes/x.obj", "'x'", "3 vertices", "9");
  EXPECT_INPUT_ERROR(rig.add_shape_delta("jawOpen", Positions::Zero(9, 3), "ctx"), "'jawOpen'",
                     "twice");
  EXPECT_INPUT_ERROR(rig.add_shape_delta("", Positions::Zero(9, 3), "ctx"), "empty name");
  Positions bad = Positions::Zero(9, 3);
  bad(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_INPUT_ERROR(rig.add_shape_delta("nan", bad, "ctx"), "'nan'", "vertex 4");
  EXPECT_EQ(rig.num_shapes(), 3);
  rig.add_shape_positions("moved", rig.neutral.V.array() + 1.0, "ctx");
  EXPECT_TRUE(rig.deltas.back().isApprox(Positions::Ones(9, 3), 1e-15));
}

TEST(Rig, ValidateChecksShapesAndRegions) {
  Rig rig = testing::grid_rig(2);
  rig.validate("ok");
  Rig names = rig;
  names.shape_names.pop_back();
  EXPECT_INPUT_ERROR(names.validate("r"), "2 shape names for 3 shapes");
  Rig duplicate = rig;
  duplicate.shape_names[2] = "jawOpen";
  EXPECT_INPUT_ERROR(duplicate.validate("r"), "'jawOpen' appears twice");
  Rig rows = rig;
  rows.deltas[1] = Positions::Zero(4, 3);
  EXPECT_INPUT_ERROR(rows.validate("r"), "'mouthSmile_L' has 4 vertices");
  Rig regions = rig;
  regions.regions.names = {"upper", "lower"};
  regions.regions.vertex_region.assign(8, 0);
  EXPECT_INPUT_ERROR(regions.validate("r"), "8 region labels for 9 vertices");
  regions.regions.vertex_region.assign(9, 0);
  regions.regions.vertex_region[7] = 2;
  EXPECT_INPUT_ERROR(regions.validate("r"), "vertex 7", "region index 2");
  regions.regions.vertex_region[7] = 1;
  regions.validate("r");
  EXPECT_EQ(regions.regions.find("lower"), 1);
  EXPECT_EQ(regions.regions.vertices_of(1), (std::vector<int>{7}));
}

}  // namespace
}  // namespace fg
