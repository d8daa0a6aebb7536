// The viewport's pure parts: orbit camera math (framing, orbit, pan, zoom, projection) and the
// triangle soup it uploads (fan triangulation, hidden diagonals, normals, regions).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "ui/views/camera.hpp"
#include "ui/views/render_geometry.hpp"

namespace fg::ui {
namespace {

const Eigen::Vector3d lo(-1.0, -2.0, 0.5), hi(3.0, 1.0, 2.5);

TEST(ViewsCamera, FramedBoxProjectsInsideTheViewAroundItsCentre) {
  for (const double aspect : {0.5, 1.0, 2.0})
    for (const double yaw : {0.0, 0.7, -2.5})
      for (const double pitch : {0.0, 0.6, -1.2}) {
        OrbitCamera camera;
        camera.yaw = yaw;
        camera.pitch = pitch;
        camera.frame(lo, hi, aspect);
        const int height = 400, width = int(std::lround(400 * aspect));
        const Eigen::Vector3d centre = camera.project(0.5 * (lo + hi), width, height);
        // The matrices are single precision (as GL takes them): a thousandth of a pixel.
        EXPECT_NEAR(centre.x(), width / 2.0, 1e-3);
        EXPECT_NEAR(centre.y(), height / 2.0, 1e-3);
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                                  (corner & 4) ? hi.z() : lo.z());
          const Eigen::Vector3d s = camera.project(c, width, height);
          EXPECT_GT(s.z(), camera.near_plane()) << "corner " << corner << " behind the near plane";
          EXPECT_GE(s.x(), 0);
          EXPECT_LE(s.x(), width);
          EXPECT_GE(s.y(), 0);
          EXPECT_LE(s.y(), height);
        }
      }
}

TEST(ViewsCamera, ViewMatrixPutsTheEyeAtTheOriginLookingDownMinusZ) {
  OrbitCamera camera;
  camera.target = Eigen::Vector3d(1, 2, 3);
  camera.distance = 5;
  camera.yaw = 0.4;
  camera.pitch = -0.3;
  const Eigen::Matrix4d view = camera.view_matrix().cast<double>();
  EXPECT_LT((view * camera.eye().homogeneous()).head<3>().norm(), 1e-5);
  EXPECT_LT(((view * camera.target.homogeneous()).head<3>() - Eigen::Vector3d(0, 0, -5)).norm(),
            1e-5);
  // Rotation part orthonormal.
  EXPECT_LT((view.topLeftCorner<3, 3>() * view.topLeftCorner<3, 3>().transpose() -
             Eigen::Matrix3d::Identity())
                .norm(),
            1e-5);
}

TEST(ViewsCamera, OrbitKeepsTheTargetAndDistanceAndStopsShortOfThePoles) {
  OrbitCamera camera;
  camera.target = Eigen::Vector3d(0.5, -1, 2);
  camera.distance = 4;
  camera.orbit(1.0, 0.3);
  EXPECT_NEAR((camera.eye() - camera.target).norm(), 4, 1e-12);
  EXPECT_NEAR(camera.yaw, 1.0, 1e-12);
  EXPECT_NEAR(camera.pitch, 0.3, 1e-12);
  camera.orbit(0, 10);
  EXPECT_LT(camera.pitch, std::numbers::pi / 2);
  EXPECT_GT(camera.eye().y(), camera.target.y());  // above, looking down
  EXPECT_TRUE(camera.up().allFinite());
  EXPECT_NEAR(camera.up().norm(), 1, 1e-9);
}

TEST(ViewsCamera, PanMovesTheContentByTheFractionOfTheViewHeight) {
  OrbitCamera camera;
  camera.frame(lo, hi, 1.5);
  const Eigen::Vector3d point = camera.target;
  const double before_forward = camera.forward().dot(point - camera.eye());
  camera.pan(0.1, -0.05);
  const Eigen::Vector3d s = camera.project(point, 600, 400);
  // The view moved right by 0.1 and down by 0.05 of its height: the old centre is seen that
  // much left of and above the middle.
  EXPECT_NEAR(s.x(), 300 - 0.1 * 400, 1e-3);
  EXPECT_NEAR(s.y(), 200 - 0.05 * 400, 1e-3);
  EXPECT_NEAR(camera.forward().dot(point - camera.eye()), before_forward, 1e-9);
}

TEST(ViewsCamera, ZoomScalesTheDistanceAndNeverReachesZero) {
  OrbitCamera camera;
  camera.distance = 2;
  camera.zoom(0.5);
  EXPECT_DOUBLE_EQ(camera.distance, 1);
  for (int i = 0; i < 2000; ++i) camera.zoom(0.5);
  EXPECT_GT(camera.distance, 0);
  const Eigen::Vector3d s = camera.project(camera.target + camera.right() * 1e-12, 100, 100);
  EXPECT_TRUE(s.allFinite());
}

TEST(ViewsGeometry, QuadBecomesTwoTrianglesWithItsDiagonalHidden) {
  Mesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  quad.face_sizes = {4};
  quad.face_vertices = {0, 1, 2, 3};
  const RenderGeometry g = build_render_geometry(quad, quad.V, {0, 0, 1, 1});
  ASSERT_EQ(g.corners.size(), 6u);
  for (const RenderVertex& c : g.corners) {
    EXPECT_NEAR(std::abs(c.normal[2]), 1, 1e-6);
    EXPECT_NEAR(c.normal[0], 0, 1e-6);
  }
  // Triangle (0,1,2): the diagonal (2,0) is opposite corner 1, so edge.y never reaches 0 there;
  // the outline edges (0,1) (opposite corner 2) and (1,2) (opposite corner 0) do.
  for (int i = 0; i < 3; ++i) EXPECT_GE(g.corners[i].edge[1], 1.0f);
  EXPECT_EQ(g.corners[0].edge[2], 0.0f);
  EXPECT_EQ(g.corners[1].edge[0], 0.0f);
  // Triangle (0,2,3): the diagonal (0,2) is opposite corner 2.
  for (int i = 3; i < 6; ++i) EXPECT_GE(g.corners[i].edge[2], 1.0f);
  EXPECT_EQ(g.corners[3].edge[1], 0.0f);
  EXPECT_EQ(g.corners[4].edge[0], 0.0f);
  EXPECT_EQ(g.corners[2].region, 1.0f);
  EXPECT_EQ(g.corners[0].region, 0.0f);
  EXPECT_EQ(g.hi, Eigen::Vector3d(1, 1, 0));
}

TEST(ViewsGeometry, NormalsPointOutOfAClosedMeshAndIgnoreIsolatedVertices) {
  // A tetrahedron with outward winding, plus one unused vertex.
  Mesh tet;
  tet.V.resize(5, 3);
  tet.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 9, 9, 9;
  tet.face_sizes = {3, 3, 3, 3};
  tet.face_vertices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const Positions N = vertex_normals(tet, tet.V);
  const Eigen::RowVector3d centre(0.25, 0.25, 0.25);
  for (int v = 0; v < 4; ++v) {
    EXPECT_NEAR(N.row(v).norm(), 1, 1e-12);
    EXPECT_GT(N.row(v).dot(tet.V.row(v) - centre), 0) << "vertex " << v;
  }
  EXPECT_EQ(N.row(4).norm(), 0);
  EXPECT_EQ(build_render_geometry(tet, tet.V, {}).corners.front().region, -1.0f);
}

}  // namespace
}  // namespace fg::ui
