// Per-face descriptors on a grid split in two (every number by hand) and on
// a box labelled with its six true sides.
#include "sherd/descriptors.h"

#include "grids.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sherd {
namespace {

TEST(Descriptors, GridSplitInTwo) {
  // 7×5 grid (6×4 cells), h = 0.5: face 0 = rows 0..1 (original), face 1 =
  // rows 2..4 (fracture); roughness = row index.
  //  vertices: 2·7 = 14 and 3·7 = 21;
  //  area: cell row 0 is face 0 (6 cells of 0.25); in cell row 1 each
  //   (a,b,c) has two corners on row 1 → face 0, each (a,c,d) → face 1
  //   (6 halves of 0.125 each side); cell rows 2, 3 are face 1:
  //   0 → 1.5 + 0.75 = 2.25, 1 → 0.75 + 3 = 3.75 (sum 3 × 2 = 6);
  //  mean normal +z; mean roughness (0+1)/2 = 0.5 and (2+3+4)/3 = 3;
  //  one line between them, of length 5·0.5 + 0.5·√2 (edge_lines_test).
  const auto g = test::grid(6, 4, 0.5);
  const FaceLabels labels = g.labels([](int, int j) { return j <= 1 ? 0 : 1; });
  const std::vector<std::uint8_t> fracture = {0, 1};
  std::vector<float> roughness(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) roughness[v] = float(g.row(v));
  const auto tf = triangle_faces(g.mesh.triangles, labels);
  const auto lines = edge_lines(g.mesh, g.neighbours, g.triangles_of_vertex, tf, fracture);
  const auto d = describe_faces(g.mesh, labels, fracture, tf, roughness, lines);
  ASSERT_EQ(d.size(), 2u);
  const double boundary = 5 * 0.5 + 0.5 * std::sqrt(2.0);
  const std::size_t vertices[2] = {14, 21};
  const double area[2] = {2.25, 3.75}, rough[2] = {0.5, 3.0};
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(d[f].id, f);
    EXPECT_EQ(d[f].fracture, f == 1);
    EXPECT_EQ(d[f].vertex_count, vertices[f]);
    EXPECT_NEAR(d[f].area, area[f], 1e-6);
    EXPECT_LT((d[f].mean_normal - Vec3::UnitZ()).norm(), 1e-6f);
    EXPECT_NEAR(d[f].mean_roughness, rough[f], 1e-6);
    EXPECT_EQ(d[f].neighbours, std::vector<std::int32_t>{1 - f});
    EXPECT_NEAR(d[f].boundary_length, boundary, 1e-5);
  }
}

TEST(Descriptors, BoxWithItsSixSides) {
  // Box 2×1.5×1, faces = the builder's patches (−z, +z, −y, +y, −x, +x; a
  // box-edge vertex belongs to the first patch that made it, so a triangle
  // along a box edge may go to the neighbouring side). Still: the areas sum
  // to the surface, 2(2·1.5 + 1.5·1 + 1·2) = 13; each mean normal is unit
  // and close to its side's axis (the strays are one thin row of triangles
  // per box edge); each side touches the four others but not its opposite
  // (patch p ^ 1), symmetrically; its boundary length is its lines' sum.
  auto builder = test::box(2.0, 1.5, 1.0, 0.25);
  const Mesh& m = builder.mesh();
  FaceLabels labels{
      std::vector<std::int32_t>(builder.patch_of_vertex().begin(), builder.patch_of_vertex().end()), 6};
  const std::vector<std::uint8_t> fracture(6, 0);
  const std::vector<float> roughness(m.vertex_count(), 0.0f);
  const auto tf = triangle_faces(m.triangles, labels);
  const auto lines = edge_lines(m, vertex_neighbours(m), vertex_triangles(m), tf, fracture);
  const auto d = describe_faces(m, labels, fracture, tf, roughness, lines);
  ASSERT_EQ(d.size(), 6u);
  const Vec3 axis[6] = {-Vec3::UnitZ(), Vec3::UnitZ(),  -Vec3::UnitY(),
                        Vec3::UnitY(),  -Vec3::UnitX(), Vec3::UnitX()};
  double area = 0;
  for (int f = 0; f < 6; ++f) {
    area += d[f].area;
    EXPECT_NEAR(d[f].mean_normal.norm(), 1.0f, 1e-5f);
    EXPECT_GT(d[f].mean_normal.dot(axis[f]), 0.95f) << "face " << f;
    std::vector<std::int32_t> expected;
    for (int g = 0; g < 6; ++g)
      if (g != f && g != (f ^ 1)) expected.push_back(g);
    EXPECT_EQ(d[f].neighbours, expected) << "face " << f;
    for (std::int32_t g : d[f].neighbours) {
      const auto& back = d[g].neighbours;
      EXPECT_TRUE(std::ranges::binary_search(back, f)) << f << " and " << g;
    }
    double sum = 0;
    for (const EdgeLine& line : lines)
      if (line.face_a == f || line.face_b == f) sum += line.length;
    EXPECT_NEAR(d[f].boundary_length, sum, 1e-9) << "face " << f;
    EXPECT_GT(sum, 0.0);
  }
  EXPECT_NEAR(area, 13.0, 1e-4);
}

}  // namespace
}  // namespace sherd
