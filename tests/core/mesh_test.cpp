#include "core/mesh.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

// A quad and a triangle sharing an edge: 5 vertices.
Mesh quad_and_triangle() {
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0.5, 0;
  m.face_sizes = {4, 3};
  m.face_vertices = {0, 1, 2, 3, 1, 4, 2};
  return m;
}

TEST(Mesh, OffsetsAndFanTriangulation) {
  const Mesh m = quad_and_triangle();
  EXPECT_EQ(m.face_offsets(), (std::vector<int>{0, 4, 7}));
  const Triangles T = m.triangulate();
  ASSERT_EQ(T.rows(), 3);
  EXPECT_EQ(T.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(T.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(T.row(2), Eigen::RowVector3i(1, 4, 2));
  m.validate("ok");
}

TEST(Mesh, WithPositionsAndSameTopology) {
  const Mesh m = quad_and_triangle();
  const Mesh moved = with_positions(m, m.V * 2.0);
  EXPECT_TRUE(same_topology(m, moved));
  EXPECT_EQ(moved.V(4, 0), 4.0);
  Mesh other = m;
  other.face_vertices[0] = 3;
  EXPECT_FALSE(same_topology(m, other));
}

TEST(Mesh, ValidateNamesTheProblem) {
  Mesh empty;
  EXPECT_INPUT_ERROR(empty.validate("e.obj"), "e.obj", "no vertices");
  Mesh no_faces = quad_and_triangle();
  no_faces.face_sizes.clear();
  no_faces.face_vertices.clear();
  EXPECT_INPUT_ERROR(no_faces.validate("n.obj"), "n.obj", "no faces");
  Mesh nan = quad_and_triangle();
  nan.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_INPUT_ERROR(nan.validate("nan.obj"), "nan.obj", "vertex 3", "NaN");
  Mesh inf = quad_and_triangle();
  inf.V(2, 2) = -std::numeric_limits<double>::infinity();
  EXPECT_INPUT_ERROR(inf.validate("inf.obj"), "vertex 2", "infinite");
  Mesh range = quad_and_triangle();
  range.face_vertices[5] = 5;
  EXPECT_INPUT_ERROR(range.validate("r.obj"), "r.obj", "face 1", "vertex index 5", "5 vertices");
  Mesh negative = quad_and_triangle();
  negative.face_vertices[0] = -1;
  EXPECT_INPUT_ERROR(negative.validate("m.obj"), "face 0", "-1");
  Mesh small = quad_and_triangle();
  small.face_sizes = {4, 2, 1};
  EXPECT_INPUT_ERROR(small.validate("s.obj"), "face 1", "2 corners");
  Mesh overrun = quad_and_triangle();
  overrun.face_sizes = {4, 4};
  EXPECT_INPUT_ERROR(overrun.validate("o.obj"), "face 1", "runs past");
  Mesh leftover = quad_and_triangle();
  leftover.face_vertices.push_back(0);
  EXPECT_INPUT_ERROR(leftover.validate("l.obj"), "1 corner indices are not used");
}

TEST(RequireFinite, NamesTheFirstBadRow) {
  Positions P = Positions::Zero(4, 3);
  require_finite(P, "fine");
  P(2, 0) = std::numeric_limits<double>::infinity();
  P(3, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_INPUT_ERROR(require_finite(P, "ctx"), "ctx: vertex 2");
}

}  // namespace
}  // namespace fg
