// CSR adjacency, mean edge length and boundary detection on meshes whose
// answers are counted by hand.
#include "sherd/mesh.h"

#include <gtest/gtest.h>

namespace sherd {
namespace {

/// Two triangles sharing the diagonal of the unit square: 0-1-2, 0-2-3.
Mesh unit_square() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(Mesh, NeighboursAreDistinctAndSorted) {
  const Mesh m = unit_square();
  const Csr n = vertex_neighbours(m);
  ASSERT_EQ(n.rows(), 4u);
  EXPECT_EQ(std::vector<std::uint32_t>(n[0].begin(), n[0].end()), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(std::vector<std::uint32_t>(n[1].begin(), n[1].end()), (std::vector<std::uint32_t>{0, 2}));
  EXPECT_EQ(n.degree(2), 3u);
  EXPECT_EQ(n.degree(3), 2u);
}

TEST(Mesh, VertexTrianglesListIncidence) {
  const Csr t = vertex_triangles(unit_square());
  EXPECT_EQ(t.degree(0), 2u);
  EXPECT_EQ(t.degree(1), 1u);
  EXPECT_EQ(t.degree(3), 1u);
}

TEST(Mesh, MeanEdgeLengthCountsEachEdgeOnce) {
  const Mesh m = unit_square();
  // Four unit sides and one diagonal of length sqrt(2).
  EXPECT_NEAR(mean_edge_length(m, vertex_neighbours(m)), (4.0 + std::sqrt(2.0)) / 5.0, 1e-6);
}

TEST(Mesh, OpenSquareHasEveryEdgeButTheDiagonalOnBoundary) {
  const Mesh m = unit_square();
  std::vector<std::uint8_t> b;
  const Csr n = vertex_neighbours(m, &b);
  ASSERT_EQ(b.size(), n.items.size());
  // Rows: 0:{1,2,3} 1:{0,2} 2:{0,1,3} 3:{0,2}; only 0–2 has two triangles.
  EXPECT_EQ(b, (std::vector<std::uint8_t>{1, 0, 1, 1, 1, 0, 1, 1, 1, 1}));
}

TEST(Mesh, ClosedTetrahedronHasNoBoundary) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  std::vector<std::uint8_t> b;
  (void)vertex_neighbours(m, &b);
  EXPECT_EQ(b, std::vector<std::uint8_t>(12, 0));
}

TEST(Mesh, EmptyMeshHasNoRows) {
  const Mesh m;
  EXPECT_EQ(vertex_neighbours(m).rows(), 0u);
  EXPECT_EQ(mean_edge_length(m, vertex_neighbours(m)), 0.0);
}

}  // namespace
}  // namespace sherd
