// The real ICT-FaceKit face (../shared/data/ict-face): skipped where the shared data is absent.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/io/obj.hpp"
#include "core/io/rig.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

TEST(IctFace, NeutralAndExpressionRigLoad) {
  const auto neutral_path = testing::shared_data("ict-face/generic_neutral_mesh.obj");
  const auto expressions = testing::shared_data("ict-face/expressions");
  if (!std::filesystem::exists(neutral_path) || !std::filesystem::is_directory(expressions))
    GTEST_SKIP() << "ICT face data absent (" << neutral_path << ")";
  const Mesh neutral = read_obj(neutral_path);
  EXPECT_EQ(neutral.num_vertices(), 9409);
  EXPECT_EQ(neutral.num_faces(), 9230);
  EXPECT_TRUE(std::all_of(neutral.face_sizes.begin(), neutral.face_sizes.end(),
                          [](int s) { return s == 4; }));

  const Rig rig = read_rig_obj_folder(neutral_path, expressions);
  EXPECT_EQ(rig.num_shapes(), 57);
  EXPECT_EQ(rig.num_vertices(), 9409);
  EXPECT_EQ(rig.neutral.V, neutral.V);
  rig.validate("ICT rig");
  ASSERT_GE(rig.find_shape("jawOpen"), 0);
  ASSERT_GE(rig.find_shape("mouthSmile_L"), 0);
  // Every expression but the pupil dilations (the pupils are not in the face cut) moves the
  // face, and jawOpen moves the chin by centimetres.
  for (int k = 0; k < rig.num_shapes(); ++k) {
    const std::string& name = rig.shape_names[static_cast<size_t>(k)];
    if (name.starts_with("PupilDilate")) continue;
    EXPECT_GT(rig.deltas[static_cast<size_t>(k)].rowwise().norm().maxCoeff(), 1e-3) << name;
  }
  EXPECT_GT(rig.deltas[static_cast<size_t>(rig.find_shape("jawOpen"))].rowwise().norm().maxCoeff(),
            0.5);
}

}  // namespace
}  // namespace fg
