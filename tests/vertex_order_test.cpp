// Internal vertex order: the Morton order of the positions, ties by index.
#include "sherd/vertex_order.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace sherd {
namespace {

/// Mesh with the given positions and one triangle (spatial_order reads the
/// triangles only to order them).
Mesh points(std::vector<Vec3> positions) {
  Mesh m;
  m.positions = std::move(positions);
  m.triangles = {{0, 1, 2}};
  return m;
}

TEST(VertexOrder, CubeCornersInZOrder) {
  // The code interleaves x, y, z from the lowest bit: corners come z-major,
  // then y, then x.
  std::vector<Vec3> corners;
  for (int z = 1; z >= 0; --z)
    for (int x = 1; x >= 0; --x)
      for (int y = 0; y <= 1; ++y) corners.emplace_back(float(x), float(y), float(z));
  const VertexOrder order = spatial_order(points(corners));
  ASSERT_EQ(order.input_vertex.size(), 8u);
  for (std::uint32_t i = 0; i < 8; ++i) {
    const Vec3& p = corners[order.input_vertex[i]];
    EXPECT_EQ(p, Vec3(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1))) << i;
  }
}

TEST(VertexOrder, ToInputOrderUndoesThePermutationOnAnyNumberOfThreads) {
  // 300,000 values through a shuffled order: out[input[i]] = internal[i].
  std::vector<std::uint32_t> input(300000);
  std::iota(input.begin(), input.end(), 0u);
  std::shuffle(input.begin(), input.end(), std::mt19937(3));
  std::vector<std::int32_t> internal(input.size());
  for (std::size_t i = 0; i < internal.size(); ++i) internal[i] = static_cast<std::int32_t>(3 * i + 1);
  for (const int threads : {1, 4}) {
    const auto out = tbb::task_arena(threads).execute([&] { return to_input_order(internal, input); });
    ASSERT_EQ(out.size(), internal.size());
    for (std::size_t i = 0; i < input.size(); ++i) ASSERT_EQ(out[input[i]], internal[i]) << i;
  }
}

TEST(VertexOrder, SamePositionKeepsInputOrder) {
  // Vertices 1, 3, 4 share a position (one cell): they stay in index order.
  const std::vector<Vec3> p = {Vec3(1, 1, 1), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0)};
  const VertexOrder order = spatial_order(points(p));
  EXPECT_EQ(order.input_vertex, (std::vector<std::uint32_t>{1, 3, 4, 2, 0}));
}

TEST(VertexOrder, SameOrderOfPositionsWhateverTheFileOrder) {
  // A 100 × 100 × 3 lattice, distinct cells, in two shuffled file orders.
  std::vector<Vec3> lattice;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 100; ++x) lattice.emplace_back(float(x), float(y), float(z));
  std::mt19937 rng(3);
  std::vector<std::vector<Vec3>> ordered;
  for (int shuffle = 0; shuffle < 2; ++shuffle) {
    std::shuffle(lattice.begin(), lattice.end(), rng);
    const VertexOrder order = spatial_order(points(lattice));
    std::vector<std::uint32_t> sorted = order.input_vertex;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> all(lattice.size());
    std::iota(all.begin(), all.end(), 0u);
    ASSERT_EQ(sorted, all);  // a permutation
    std::vector<Vec3> positions;
    for (std::uint32_t v : order.input_vertex) positions.push_back(lattice[v]);
    ordered.push_back(positions);
  }
  EXPECT_EQ(ordered[0], ordered[1]);
}

}  // namespace
}  // namespace sherd
