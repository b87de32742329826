// CSR adjacency, mean edge length and boundary detection on meshes whose
// answers are counted by hand.
#include "sherd/mesh.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <random>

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

TEST(Mesh, VertexTrianglesOfALargeMeshAreInTriangleOrderOnAnyNumberOfThreads) {
  // 720 × 400 cells (576,000 triangles: counted in runs on several
  // threads), the triangles shuffled so that no row comes out ordered by
  // chance; each row must list its triangles ascending, as one pass does.
  constexpr std::uint32_t nx = 720, ny = 400;
  Mesh m;
  for (std::uint32_t j = 0; j <= ny; ++j)
    for (std::uint32_t i = 0; i <= nx; ++i) m.positions.emplace_back(float(i), float(j), 0.0f);
  const auto at = [&](std::uint32_t i, std::uint32_t j) { return j * (nx + 1) + i; };
  for (std::uint32_t j = 0; j < ny; ++j)
    for (std::uint32_t i = 0; i < nx; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  std::shuffle(m.triangles.begin(), m.triangles.end(), std::mt19937(7));
  std::vector<std::vector<std::uint32_t>> expected(m.vertex_count());
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t)
    for (std::uint32_t c : m.triangles[t]) expected[c].push_back(t);
  for (const int threads : {1, 4}) {
    const Csr rows = tbb::task_arena(threads).execute([&] { return vertex_triangles(m); });
    ASSERT_EQ(rows.rows(), m.vertex_count());
    for (std::uint32_t v = 0; v < m.vertex_count(); ++v)
      ASSERT_EQ(std::vector<std::uint32_t>(rows[v].begin(), rows[v].end()), expected[v])
          << "vertex " << v << ", " << threads << " threads";
  }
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

TEST(Mesh, RowsOfALargeMeshWithAFinAreItsDistinctNeighbours) {
  // A 150 × 150 grid (several blocks of rows) with a fin: two triangles on
  // one of its edges, which is then shared by four.
  Mesh m;
  const int side = 151;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) m.positions.emplace_back(float(i), float(j), 0.0f);
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * side + i); };
  for (int j = 0; j + 1 < side; ++j)
    for (int i = 0; i + 1 < side; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const auto fin = static_cast<std::uint32_t>(m.positions.size());
  m.positions.emplace_back(70.5f, 70.5f, 1.0f);
  m.triangles.push_back({at(70, 70), at(71, 71), fin});
  m.triangles.push_back({at(71, 71), at(70, 70), fin});
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;  // (v, u): triangles with edge v–u
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      ++uses[{t[k], t[(k + 1) % 3]}];
      ++uses[{t[(k + 1) % 3], t[k]}];
    }
  std::vector<std::uint8_t> boundary;
  const Csr n = vertex_neighbours(m, &boundary);
  ASSERT_EQ(n.rows(), m.vertex_count());
  ASSERT_EQ(n.items.size(), uses.size());
  auto it = uses.begin();
  for (std::uint32_t v = 0; v < n.rows(); ++v)
    for (std::size_t k = 0; k < n.degree(v); ++k, ++it) {
      ASSERT_EQ(it->first, (std::pair{v, n[v][k]}));
      EXPECT_EQ(boundary[n.offsets[v] + k], it->second == 1) << v << "–" << n[v][k];
    }
  EXPECT_EQ(uses.at({at(70, 70), at(71, 71)}), 4);
}

TEST(Mesh, EmptyMeshHasNoRows) {
  const Mesh m;
  EXPECT_EQ(vertex_neighbours(m).rows(), 0u);
  EXPECT_EQ(mean_edge_length(m, vertex_neighbours(m)), 0.0);
}

}  // namespace
}  // namespace sherd
