// Stage 1, Laplace smoothing: the umbrella operator with a Jacobi update on
// grids (tests/grids.h) where every answer is a mean of a few integers.
#include "sherd/smoothing.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace sherd {
namespace {

/// vertex_neighbours' open-boundary flag per CSR item of g.neighbours.
std::vector<std::uint8_t> boundary(const test::Grid& g) {
  std::vector<std::uint8_t> boundary_edge;
  (void)vertex_neighbours(g.mesh, &boundary_edge);
  return boundary_edge;
}

/// Whether vertex v has an open-boundary edge.
bool on_boundary(const test::Grid& g, const std::vector<std::uint8_t>& boundary_edge, std::uint32_t v) {
  for (std::uint32_t k = g.neighbours.offsets[v]; k < g.neighbours.offsets[v + 1]; ++k)
    if (boundary_edge[k]) return true;
  return false;
}

TEST(Smoothing, PlanarGridStaysPlanar) {
  // Every update is a mean (weights summing to 1), and a mean of points on
  // a plane lies on it: z = 0.5x + 0.25y holds after any number of steps,
  // corners included.
  const auto g = test::grid(10, 10, 1.0, [](int i, int j) { return 0.5 * i + 0.25 * j; });
  const auto out = laplace_smooth(g.mesh.positions, g.neighbours, boundary(g), {.iterations = 3});
  ASSERT_EQ(out.size(), g.size());
  for (const Vec3& p : out) EXPECT_NEAR(p.z(), 0.5f * p.x() + 0.25f * p.y(), 1e-5f);
}

TEST(Smoothing, SymmetricInteriorVertexDoesNotMove) {
  // The six neighbours of an interior grid vertex are symmetric about it.
  // Only the corners move (see BoundaryVerticesStayOnTheirLine), one ring
  // further per step, so after 3 steps the centre (5,5) is exactly where it
  // was.
  const auto g = test::grid(10, 10);
  const auto out = laplace_smooth(g.mesh.positions, g.neighbours, boundary(g), {.iterations = 3});
  EXPECT_EQ(out[g.at(5, 5)], Vec3(5, 5, 0));
  for (const Vec3& p : out) EXPECT_EQ(p.z(), 0.0f);
}

TEST(Smoothing, SpikeDropsAndNeighboursRiseByJacobi) {
  // Spike of height 1 at (3,3) of a flat 6×6 grid; its six neighbours are
  // interior, with six neighbours each. One Jacobi step: the spike takes the
  // mean of its neighbours' old heights, 0; each neighbour takes 1/6 (the
  // spike is one of its six). A Gauss–Seidel sweep in index order would have
  // raised (2,2), (3,2), (2,3) before the spike and left the spike at 1/12.
  const auto g = test::grid(6, 6, 1.0, [](int i, int j) { return i == 3 && j == 3 ? 1.0 : 0.0; });
  const auto b = boundary(g);
  const auto one = laplace_smooth(g.mesh.positions, g.neighbours, b, {.iterations = 1});
  const std::uint32_t spike = g.at(3, 3);
  EXPECT_FLOAT_EQ(one[spike].z(), 0.0f);
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    if (v == spike) continue;
    const bool ring = std::ranges::find(g.neighbours[spike], v) != g.neighbours[spike].end();
    EXPECT_FLOAT_EQ(one[v].z(), ring ? 1.0f / 6.0f : 0.0f) << "vertex " << v;
  }
  // Second step: the spike is the mean of six neighbours at 1/6.
  const auto two = laplace_smooth(g.mesh.positions, g.neighbours, b, {.iterations = 2});
  EXPECT_FLOAT_EQ(two[spike].z(), 1.0f / 6.0f);
}

/// 8×8 grid with random bumps inside and a flat straight border.
test::Grid bumpy_grid(int n) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> bump(-0.5, 0.5);
  return test::grid(n, n, 1.0,
                    [&](int i, int j) { return i == 0 || j == 0 || i == n || j == n ? 0.0 : bump(random); });
}

TEST(Smoothing, BoundaryVerticesStayOnTheirLine) {
  // A border vertex averages only its two border neighbours, on its own
  // line: it stays on it and, by symmetry, in place, whatever the bumps
  // inside. A corner's two border neighbours lie on different lines, so the
  // corner cuts in: (0,0), whose border neighbours are (1,0) and (0,1),
  // goes to (0.5, 0.5, 0). (Vertices next to the other two corners are in
  // BorderVertexIgnoresInteriorChord.)
  const int n = 8;
  const auto g = bumpy_grid(n);
  const auto one = laplace_smooth(g.mesh.positions, g.neighbours, boundary(g), {.iterations = 1});
  for (int k = 2; k <= n - 2; ++k)
    for (std::uint32_t v : {g.at(k, 0), g.at(k, n), g.at(0, k), g.at(n, k)})
      EXPECT_EQ(one[v], g.mesh.positions[v]) << "vertex " << v;
  for (std::uint32_t v : {g.at(1, 0), g.at(0, 1), g.at(n - 1, n), g.at(n, n - 1)})
    EXPECT_EQ(one[v], g.mesh.positions[v]) << "vertex " << v;
  EXPECT_EQ(one[g.at(0, 0)], Vec3(0.5f, 0.5f, 0.0f));
  EXPECT_EQ(one[g.at(n, n)], Vec3(n - 0.5f, n - 0.5f, 0.0f));
}

// A border vertex must not average a neighbour that is a border vertex
// across an *interior* edge (a bug this test found, now fixed). Corner (0,n) has one triangle, (0,n−1), (1,n), (0,n); its edge
// (0,n−1)–(1,n) is the diagonal of cell (0,n−1), shared by the cell's two
// triangles, so it is interior although both ends are on the border (same
// at corner (n,0) with (n−1,0)–(n,1)). Along the border, the neighbours of
// (1,n) are (0,n) and (2,n): by the rule it stays at (1,n,0).
// Testing "u is a border vertex" instead of "u–v is a border edge", (1,n)
// also takes (0,n−1) and moves inwards to (2/3, n−1/3, 0): the open border
// shrinks, which the rule is there to prevent. After 3 steps the cut then
// reaches (3,n), (n,3), (5,0), (0,5), which a border-edge rule leaves in
// place (a corner's own cut reaches one border vertex further per step).
TEST(Smoothing, BorderVertexIgnoresInteriorChord) {
  const int n = 8;
  const auto g = bumpy_grid(n);
  const auto b = boundary(g);
  ASSERT_TRUE(on_boundary(g, b, g.at(0, n - 1)) && on_boundary(g, b, g.at(1, n)));
  const auto one = laplace_smooth(g.mesh.positions, g.neighbours, b, {.iterations = 1});
  for (std::uint32_t v : {g.at(1, n), g.at(0, n - 1), g.at(n, 1), g.at(n - 1, 0)})
    EXPECT_EQ(one[v], g.mesh.positions[v]) << "vertex " << v;
  // The corner itself cuts in by the rule: (0,n−1), (1,n) → (0.5, n−0.5).
  EXPECT_EQ(one[g.at(0, n)], Vec3(0.5f, n - 0.5f, 0.0f));
  const auto three = laplace_smooth(g.mesh.positions, g.neighbours, b, {.iterations = 3});
  for (int k = 3; k <= n - 3; ++k)
    for (std::uint32_t v : {g.at(k, 0), g.at(k, n), g.at(0, k), g.at(n, k)})
      EXPECT_EQ(three[v], g.mesh.positions[v]) << "vertex " << v;
}

TEST(Smoothing, ZeroIterationsReturnsTheInput) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> bump(-1, 1);
  const auto g = test::grid(4, 4, 0.3, [&](int, int) { return bump(random); });
  const auto out = laplace_smooth(g.mesh.positions, g.neighbours, boundary(g), {.iterations = 0});
  EXPECT_EQ(out, g.mesh.positions);
}

TEST(Smoothing, IsolatedVertexStaysPut) {
  auto g = test::grid(2, 2);
  g.mesh.positions.emplace_back(7, 8, 9);  // no triangle uses it
  g.neighbours = vertex_neighbours(g.mesh);
  g.triangles_of_vertex = vertex_triangles(g.mesh);
  const auto out = laplace_smooth(g.mesh.positions, g.neighbours, boundary(g), {.iterations = 3});
  EXPECT_EQ(out.back(), Vec3(7, 8, 9));
}

}  // namespace
}  // namespace sherd
