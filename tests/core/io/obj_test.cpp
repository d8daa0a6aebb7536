#include "core/io/obj.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;
using testing::write_text;

TEST(ReadObj, KeepsQuadsOfAHandWrittenCube) {
  const Mesh cube = read_obj(testing::fixture("quad_cube.obj"));
  EXPECT_EQ(cube.num_vertices(), 8);
  ASSERT_EQ(cube.num_faces(), 6);
  for (int size : cube.face_sizes) EXPECT_EQ(size, 4);
  EXPECT_EQ(cube.face_vertices[0], 0);
  EXPECT_EQ(cube.face_vertices[1], 3);
  EXPECT_EQ(cube.V.row(6), Eigen::RowVector3d(1, 1, 1));
  EXPECT_EQ(cube.triangulate().rows(), 12);
}

TEST(ReadObj, MixedFacesSlashIndicesNegativeIndicesAndGroups) {
  TempFolder dir;
  write_text(dir / "m.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\r\nv 2 0 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n"
             "g a\nf 1/1/1 2/1/1 3/1/1 4/1/1\ng b\nf -4 -3 -1\nf 2//1 5//1 3//1\n");
  const Mesh m = read_obj(dir / "m.obj");
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.face_sizes, (std::vector<int>{4, 3, 3}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3, 1, 2, 4, 1, 4, 2}));
}

TEST(ObjRoundTrip, IsBitExact) {
  Mesh mesh;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  mesh.V.resize(200, 3);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    for (int a = 0; a < 3; ++a) mesh.V(i, a) = uniform(rng) * std::pow(10.0, (i % 9) - 4);
  mesh.V(0, 0) = 0.1;
  mesh.V(1, 1) = -0.0;
  mesh.V(2, 2) = 1e-300;
  mesh.V(3, 0) = std::numeric_limits<double>::denorm_min();
  for (int f = 0; f + 3 < 200; f += 2) {
    mesh.face_sizes.push_back(f % 4 == 0 ? 4 : 3);
    for (int k = 0; k < mesh.face_sizes.back(); ++k) mesh.face_vertices.push_back(f + k);
  }
  TempFolder dir;
  write_obj(dir / "sub" / "m.obj", mesh);
  const Mesh back = read_obj(dir / "sub" / "m.obj");
  ASSERT_EQ(back.V.rows(), mesh.V.rows());
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    for (int a = 0; a < 3; ++a) ASSERT_EQ(back.V(i, a), mesh.V(i, a)) << "vertex " << i;
  EXPECT_TRUE(same_topology(back, mesh));
  EXPECT_TRUE(std::signbit(back.V(1, 1)));
}

TEST(ReadObj, MissingFileNamesIt) {
  EXPECT_INPUT_ERROR(read_obj("/nonexistent/face.obj"), "/nonexistent/face.obj", "no such file");
}

TEST(ReadObj, GarbageCoordinateNamesTheLine) {
  TempFolder dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 abc 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "bad.obj"), "bad.obj:3", "abc");
}

TEST(ReadObj, TooFewCoordinatesNamesTheLine) {
  TempFolder dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0\nv 1 1 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "bad.obj"), "bad.obj:2", "3 coordinates");
}

TEST(ReadObj, ZeroFaceIndexIsUnparsable) {
  TempFolder dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "bad.obj"), "bad.obj:4", "unparsable face");
  write_text(dir / "word.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 two 3\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "word.obj"), "word.obj:4", "unparsable face");
}

TEST(ReadObj, NanAndInfCoordinatesNameTheLine) {
  TempFolder dir;
  write_text(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 1 1 0\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "nan.obj"), "nan.obj:2", "vertex 1", "NaN or infinite");
  write_text(dir / "inf.obj", "v 0 0 0\nv 1 0 0\nv 1 1 -inf\nf 1 2 3\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "inf.obj"), "inf.obj:3", "vertex 2", "NaN or infinite");
}

TEST(ReadObj, FaceIndexOutOfRangeNamesTheLine) {
  TempFolder dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n\nf 1 2 9\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "bad.obj"), "bad.obj:6", "face index 9 out of range",
                     "3 vertices");
  write_text(dir / "neg.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -1 -2 -5\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "neg.obj"), "neg.obj:4", "out of range");
}

TEST(ReadObj, ShortFaceNamesTheLine) {
  TempFolder dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "bad.obj"), "bad.obj:4", "at least 3 corners");
}

TEST(ReadObj, EmptyMeshIsAnError) {
  TempFolder dir;
  write_text(dir / "empty.obj", "# nothing here\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "empty.obj"), "empty.obj", "empty mesh");
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n");
  EXPECT_INPUT_ERROR(read_obj(dir / "points.obj"), "points.obj", "no faces");
}

TEST(WriteObj, RefusesAnInvalidMeshAndLeavesNoFile) {
  Mesh mesh;
  mesh.V = Positions::Zero(3, 3);
  mesh.face_sizes = {3};
  mesh.face_vertices = {0, 1, 5};
  TempFolder dir;
  EXPECT_INPUT_ERROR(write_obj(dir / "m.obj", mesh), "m.obj", "out of range");
  EXPECT_FALSE(std::filesystem::exists(dir / "m.obj"));
}

}  // namespace
}  // namespace fg
