#include "core/mesh_symmetry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.hpp"
#include "tests/support/grid_mesh.hpp"

namespace {

// A curved sheet symmetric about x = 0 only (its height is even in x, not in y), vertex (i, j) at
// row j·21 + i, so vertex (i, j)'s mirror is (20 − i, j).
fg::Mesh symmetric_sheet() {
  fg::Mesh mesh = fg::testing::grid_mesh(20, 12, 0.25);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const double x = mesh.V(v, 0), y = mesh.V(v, 1);
    mesh.V(v, 2) = 0.3 * std::cos(x) + 0.2 * y + 0.1 * y * y;
  }
  return mesh;
}

int vertex(int i, int j) {
  return j * 21 + i;
}

// A smooth bump of displacement `d` centred at vertex (i, j).
fg::Positions bump(const fg::Mesh& mesh, int i, int j, const Eigen::RowVector3d& d) {
  fg::Positions field = fg::Positions::Zero(mesh.V.rows(), 3);
  const Eigen::RowVector3d centre = mesh.V.row(vertex(i, j));
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    field.row(v) = d * std::exp(-(mesh.V.row(v) - centre).squaredNorm() / 0.2);
  return field;
}

fg::Positions mirrored_bump(const fg::Mesh& mesh, int i, int j, const Eigen::RowVector3d& d) {
  return bump(mesh, 20 - i, j, Eigen::RowVector3d(-d(0), d(1), d(2)));
}

TEST(MeshSymmetry, FindsThePlaneOfAMovedSymmetricMesh) {
  const fg::Mesh sheet = symmetric_sheet();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(3, -1, 2);
  fg::Mesh moved = sheet;
  moved.V = (sheet.V * R.transpose()).rowwise() + t;

  const fg::MeshSymmetry s = fg::find_mesh_symmetry(moved);
  const Eigen::Vector3d expected = R * Eigen::Vector3d::UnitX();
  EXPECT_GT(std::abs(s.normal.dot(expected)), 1 - 1e-6);
  // The plane passes through the moved origin (x = 0 of the sheet).
  EXPECT_NEAR(s.normal.dot(t.transpose()), s.offset, 1e-6);
  EXPECT_LT(s.mismatch, 1e-6);
}

TEST(MeshSymmetry, MirrorsAFieldOntoTheOtherSide) {
  const fg::Mesh sheet = symmetric_sheet();
  const fg::MeshSymmetry s = fg::find_mesh_symmetry(sheet);
  const Eigen::RowVector3d d(1.0, 0.5, 0.2);
  const fg::Positions image = fg::mirror_field(s, bump(sheet, 15, 6, d));
  EXPECT_LT((image - mirrored_bump(sheet, 15, 6, d)).cwiseAbs().maxCoeff(), 1e-6);
  // Twice is the identity.
  EXPECT_LT((fg::mirror_field(s, image) - bump(sheet, 15, 6, d)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(fg::mirror_field(s, fg::Positions::Zero(3, 3)), fg::InputError);
}

TEST(MeshSymmetry, AMeshWithoutFacesIsAnError) {
  fg::Mesh points;
  points.V = fg::Positions::Random(10, 3);
  EXPECT_THROW(fg::find_mesh_symmetry(points), fg::InputError);
}

TEST(MeshSymmetry, MirroredNamesFollowTheSideConventions) {
  const std::pair<const char*, const char*> cases[] = {
      {"eyeBlink_L", "eyeBlink_R"},
      {"eyeBlink_R", "eyeBlink_L"},
      {"browDownLeft", "browDownRight"},
      {"jawLeft", "jawRight"},
      {"mouthRight", "mouthLeft"},
      {"L_cheek", "R_cheek"},
      {"left_brow", "right_brow"},
      {"LEFT_EYE", "RIGHT_EYE"},
      {"brow.L", "brow.R"},
      {"eyeBlinkL", "eyeBlinkR"},
      {"Lip_L", "Lip_R"},
      {"smile_l", "smile_r"},
      {"jawOpen", ""},
      {"cleft", ""},
      {"mouthRollLower", ""},
      {"r", ""},
      {"leftEyeWide", "rightEyeWide"},
  };
  for (const auto& [name, mirrored] : cases)
    EXPECT_EQ(fg::mirrored_shape_name(name), mirrored) << name;
}

TEST(MeshSymmetry, CandidatesAreTheMirrorImagesTheRigLacks) {
  fg::Rig rig;
  rig.neutral = symmetric_sheet();
  const Eigen::RowVector3d d(0.3, 0.1, 0.4);
  rig.add_shape_delta("smile_L", bump(rig.neutral, 16, 3, d), "test");
  rig.add_shape_delta("smile_R", mirrored_bump(rig.neutral, 16, 3, d), "test");
  rig.add_shape_delta("blink_L", bump(rig.neutral, 14, 10, d), "test");
  rig.add_shape_delta("open", bump(rig.neutral, 10, 2, Eigen::RowVector3d(0, 0, -0.5)), "test");
  rig.add_shape_delta("squint", bump(rig.neutral, 4, 9, d), "test");  // no side in its name
  // The name says the counterpart is there, though it moves elsewhere: it is the rig's own.
  rig.add_shape_delta("brow_L", bump(rig.neutral, 17, 11, d), "test");
  rig.add_shape_delta("brow_R", bump(rig.neutral, 1, 7, d), "test");
  rig.add_shape_delta("still", fg::Positions::Zero(rig.num_vertices(), 3), "test");

  const std::vector<fg::MirrorCandidate> c =
      fg::missing_mirror_shapes(rig, fg::find_mesh_symmetry(rig.neutral));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "blink_R");
  EXPECT_EQ(c[0].source_shape, rig.find_shape("blink_L"));
  EXPECT_LT((c[0].delta - mirrored_bump(rig.neutral, 14, 10, d)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(c[1].name, "squint_mirror");
  EXPECT_EQ(c[1].source_shape, rig.find_shape("squint"));
}

}  // namespace
