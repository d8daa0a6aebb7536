#include "core/mesh_topology.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "core/io/obj.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg {
namespace {

TEST(MeshTopology, QuadGridAdjacencyUsesPolygonEdgesOnly) {
  const Mesh mesh = testing::grid_mesh(3, 2);  // 4×3 vertices
  const VertexAdjacency adjacency = vertex_adjacency(mesh);
  ASSERT_EQ(adjacency.num_vertices(), 12);
  EXPECT_EQ(adjacency.degree(0), 2);  // corner
  EXPECT_EQ(adjacency.degree(5), 4);  // interior: no quad diagonals
  const std::vector<int> expected{1, 4, 6, 9};
  EXPECT_EQ(std::vector<int>(adjacency.neighbours.begin() + adjacency.offsets[5],
                             adjacency.neighbours.begin() + adjacency.offsets[6]),
            expected);
  EXPECT_EQ(adjacency.neighbours.size(), 2u * 17u);  // 17 edges
}

TEST(MeshTopology, RingsGrowByHops) {
  const Mesh mesh = testing::grid_mesh(6, 6);  // 7×7, centre vertex 24
  const VertexAdjacency adjacency = vertex_adjacency(mesh);
  EXPECT_EQ(vertex_rings(adjacency, {24}, 1).size(), 4u);
  EXPECT_EQ(vertex_rings(adjacency, {24}, 2).size(), 12u);  // diamond |di|+|dj| ≤ 2, minus seed
  EXPECT_TRUE(vertex_rings(adjacency, {24}, 0).empty());
  const std::vector<int> distance = ring_distance(adjacency, {0, 0}, 3);
  EXPECT_EQ(distance[0], 0);
  EXPECT_EQ(distance[8], 2);
  EXPECT_EQ(distance[3], 3);
  EXPECT_EQ(distance[4], -1);
  EXPECT_THROW(vertex_rings(adjacency, {49}, 1), InputError);
  EXPECT_THROW(vertex_rings(adjacency, {0}, -1), InputError);
}

TEST(MeshTopology, RegionBorderAndBoundaryLoops) {
  const Mesh mesh = testing::grid_mesh(4, 4);  // 5×5
  const VertexAdjacency adjacency = vertex_adjacency(mesh);
  // Region: the 3×3 interior block; all but its centre touch the outside.
  const std::vector<int> region{6, 7, 8, 11, 12, 13, 16, 17, 18};
  const std::vector<int> expected{6, 7, 8, 11, 13, 16, 17, 18};
  EXPECT_EQ(region_border(adjacency, region), expected);

  const auto loops = boundary_loops(mesh);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 16u);
  // Counter-clockwise faces: the loop runs 0 → 1 → … along the bottom row.
  const auto start = std::find(loops[0].begin(), loops[0].end(), 0) - loops[0].begin();
  EXPECT_EQ(loops[0][(start + 1) % 16], 1);
}

TEST(MeshTopology, IctFaceHasFourBoundaryLoops) {
  const std::filesystem::path path =
      std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face" / "generic_neutral_mesh.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "ICT face data absent: " << path;
  const Mesh mesh = read_obj(path);
  const auto loops = boundary_loops(mesh, path.string());
  ASSERT_EQ(loops.size(), 4u);  // ../shared/data/README.md: rim 204, mouth 74, eyes 42 each
  EXPECT_EQ(loops[0].size(), 204u);
  EXPECT_EQ(loops[1].size(), 74u);
  EXPECT_EQ(loops[2].size(), 42u);
  EXPECT_EQ(loops[3].size(), 42u);
}

}  // namespace
}  // namespace fg
