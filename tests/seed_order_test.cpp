// Stage 3, flatness and seed order.
#include "sherd/seed_order.h"

#include "grids.h"

#include <gtest/gtest.h>

namespace sherd {
namespace {

TEST(SeedOrder, FlatnessIsZeroOnAPlane) {
  // Every grid triangle's cross product is (0,0,h²): every normal is exactly
  // +z, every angle 0.
  const auto g = test::grid(5, 4, 0.5);
  const auto f = flatness(g.normals(), g.neighbours);
  ASSERT_EQ(f.size(), g.size());
  for (float x : f) EXPECT_EQ(x, 0.0f);
}

TEST(SeedOrder, FlatnessIsTheLargestNeighbourAngle) {
  // Path 0–1–2 with normals z, x, (x+z)/√2: vertex 0 sees 90°, vertex 1
  // sees 90° (to 0) and 45° (to 2) → 90, vertex 2 sees 45°.
  const Csr path{{0, 1, 3, 4}, {1, 0, 2, 1}};
  const std::vector<Vec3> n = {Vec3::UnitZ(), Vec3::UnitX(), Vec3(1, 0, 1).normalized()};
  const auto f = flatness(n, path);
  EXPECT_NEAR(f[0], 90.0f, 1e-4f);
  EXPECT_NEAR(f[1], 90.0f, 1e-4f);
  EXPECT_NEAR(f[2], 45.0f, 1e-3f);
}

TEST(SeedOrder, AscendingWithTiesByIndexWithoutIsolatedVertices) {
  // Two triangles on vertices 0..4 and 6; vertex 5 is used by none.
  // Flatness 0.3, 0.1, 0.3, 0.1, 0.2, 0.0 (isolated), 0.1:
  // ascending → the 0.1s (1, 3, 6 by index), 0.2 (4), the 0.3s (0, 2);
  // vertex 5 is left out although it is the flattest.
  Mesh m;
  m.positions.resize(7, Vec3::Zero());
  m.triangles = {{0, 1, 2}, {3, 4, 6}};
  const Csr n = vertex_neighbours(m);
  ASSERT_EQ(n.degree(5), 0u);
  const std::vector<float> f = {0.3f, 0.1f, 0.3f, 0.1f, 0.2f, 0.0f, 0.1f};
  EXPECT_EQ(seed_order(f, n), (std::vector<std::uint32_t>{1, 3, 6, 4, 0, 2}));
}

TEST(SeedOrder, LargeFlatnessSortsAfterSmall) {
  // Values spanning decades (sorting by float bits must still order them).
  Mesh m;
  m.positions.resize(4, Vec3::Zero());
  m.triangles = {{0, 1, 2}, {1, 2, 3}};
  const std::vector<float> f = {170.0f, 1e-6f, 2.5f, 0.0f};
  EXPECT_EQ(seed_order(f, vertex_neighbours(m)), (std::vector<std::uint32_t>{3, 1, 2, 0}));
}

}  // namespace
}  // namespace sherd
