// Stage 8 and beyond: edge points, triangle faces and edge polylines on
// grids (tests/grids.h, h = 1 unless said) whose boundary edges are traced
// by hand. In a grid cell (i,j) the triangle (a,b,c) has two corners on row
// j and (a,c,d) two on row j+1, so a split between rows zigzags along the
// cells' diagonals a–c and the vertical edges between cells; the line then
// cuts every tooth a→b→c whose ends share a mesh edge (edge_lines.h), walking
// from its end of smallest vertex id.
#include "sherd/edge_lines.h"

#include "sherd/edge_points.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sherd {
namespace {

const double sqrt2 = std::sqrt(2.0);

/// The two ends of a line, smaller id first.
std::pair<std::uint32_t, std::uint32_t> ends(std::uint32_t a, std::uint32_t b) { return std::minmax(a, b); }
std::pair<std::uint32_t, std::uint32_t> ends(const EdgeLine& line) {
  return ends(line.vertices.front(), line.vertices.back());
}

std::vector<EdgeLine> lines_of(const test::Grid& g, const FaceLabels& labels,
                               const std::vector<std::uint8_t>& fracture, double min_length = 0) {
  return edge_lines(g.mesh, g.neighbours, g.triangles_of_vertex, triangle_faces(g.mesh.triangles, labels),
                    fracture, min_length);
}

TEST(EdgeLines, TriangleTakesTheMajorityFace) {
  // Labels per vertex 0..8: 0 0 1 2 1 1 3 5 5.
  const FaceLabels labels{{0, 0, 1, 2, 1, 1, 3, 5, 5}, 6};
  const std::vector<Triangle> triangles = {
      {0, 1, 2},  // 0 0 1 → 0 (first two agree)
      {2, 0, 4},  // 1 0 1 → 1 (first and last)
      {3, 4, 5},  // 2 1 1 → 1 (last two)
      {6, 3, 2},  // 3 2 1 → all different: smallest, 1
      {0, 3, 6},  // 0 2 3 → 0
      {8, 6, 7},  // 5 3 5 → 5
  };
  EXPECT_EQ(triangle_faces(triangles, labels), (std::vector<std::int32_t>{0, 1, 1, 1, 0, 5}));
}

/// 7×5 grid (6×4 cells), h = 0.5: face 0 = rows 0..1, face 1 = rows 2..4.
/// The boundary edges zigzag (0,1) → (1,2) → (1,1) → (2,2) → … → (5,1) →
/// (6,2): 6 cell diagonals and the 5 inner vertical edges between rows 1 and
/// 2 (the two outer ones belong to one triangle only). Cutting the teeth
/// from (0,1): (0,1)→(1,2)→(1,1) becomes (0,1)→(1,1), and so on along row 1,
/// leaving (0,1), (1,1), …, (5,1), (6,2): 7 vertices, length 5·0.5 + 0.5·√2.
struct RowSplit {
  test::Grid g = test::grid(6, 4, 0.5);
  FaceLabels labels = g.labels([](int, int j) { return j <= 1 ? 0 : 1; });
};

TEST(EdgeLines, RowSplitIsOneOpenLineOfTheExpectedKind) {
  RowSplit c;
  const std::pair<std::vector<std::uint8_t>, LineKind> kinds[] = {{{0, 0}, LineKind::crease},
                                                                  {{0, 1}, LineKind::outline},
                                                                  {{1, 0}, LineKind::outline},
                                                                  {{1, 1}, LineKind::fracture_ridge}};
  for (const auto& [fracture, kind] : kinds) {
    const auto lines = lines_of(c.g, c.labels, fracture);
    ASSERT_EQ(lines.size(), 1u);
    const EdgeLine& line = lines[0];
    EXPECT_EQ(line.kind, kind);
    EXPECT_EQ(line.face_a, 0);
    EXPECT_EQ(line.face_b, 1);
    EXPECT_FALSE(line.closed);
    EXPECT_NEAR(line.length, 5 * 0.5 + 0.5 * sqrt2, 1e-5);
    ASSERT_EQ(line.vertices.size(), 7u);
    EXPECT_EQ(ends(line), ends(c.g.at(0, 1), c.g.at(6, 2)));
  }
  EXPECT_EQ(to_string(LineKind::outline), "outline");
}

TEST(EdgeLines, ThreeFacesGiveThreeLinesEndingAtTheJunction) {
  // 9×9 grid: face 0 = columns 0..3, face 1 = columns 4..8 × rows 0..3,
  // face 2 = columns 4..8 × rows 4..8. Cell (3,3) has corners of all three
  // faces: both its triangles go to 0 (all different → smallest; or two
  // corners in 0). Triangles of all three faces then meet at (4,3) only.
  // Boundary edges, and the lines once their teeth are cut:
  //   0|1: (3,0) → (4,1) → (3,1) → (4,2) → (3,2) → (4,3)
  //        → (3,0), (3,1), (3,2), (4,3): length 2 + √2;
  //   0|2: (4,3) → (4,4) → (3,4) → (4,5) → (3,5) → … → (3,7) → (4,8)
  //        → (4,3), (4,4), …, (4,8): length 5;
  //   1|2: (4,3) → (5,4) → (5,3) → (6,4) → … → (7,3) → (8,4)
  //        → (4,3), (5,3), (6,3), (7,3), (8,4): length 3 + √2.
  const auto g = test::grid(8, 8);
  const FaceLabels labels = g.labels([](int i, int j) { return i <= 3 ? 0 : j <= 3 ? 1 : 2; });
  const auto lines = lines_of(g, labels, {0, 0, 0});
  ASSERT_EQ(lines.size(), 3u);
  const std::pair<int, int> pairs[3] = {{0, 1}, {0, 2}, {1, 2}};
  const double lengths[3] = {2 + sqrt2, 5, 3 + sqrt2};
  const std::uint32_t far_ends[3] = {g.at(3, 0), g.at(4, 8), g.at(8, 4)};
  for (int k = 0; k < 3; ++k) {
    const EdgeLine& line = lines[k];
    EXPECT_EQ(std::pair(line.face_a, line.face_b), pairs[k]);
    EXPECT_FALSE(line.closed);
    EXPECT_NEAR(line.length, lengths[k], 1e-5) << "line " << k;
    EXPECT_EQ(ends(line), ends(g.at(4, 3), far_ends[k])) << "line " << k;
  }
}

TEST(EdgeLines, LinesShorterThanTheMinimumAreLeftOut) {
  // The three lines of the junction above measure 2 + √2, 5 and 3 + √2:
  // a minimum of 4 keeps the 0|2 and 1|2 lines, one of 5.5 none.
  const auto g = test::grid(8, 8);
  const FaceLabels labels = g.labels([](int i, int j) { return i <= 3 ? 0 : j <= 3 ? 1 : 2; });
  const auto kept = lines_of(g, labels, {0, 0, 0}, 4.0);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(std::pair(kept[0].face_a, kept[0].face_b), std::pair(0, 2));
  EXPECT_EQ(std::pair(kept[1].face_a, kept[1].face_b), std::pair(1, 2));
  EXPECT_TRUE(lines_of(g, labels, {0, 0, 0}, 5.5).empty());
}

TEST(EdgeLines, IslandFaceGivesOneClosedLine) {
  // 11×11 grid, face 1 = the 3×3 block of columns and rows 4..6, face 0
  // around it: two faces, no junction, so the boundary is one loop.
  const auto g = test::grid(10, 10);
  const FaceLabels labels = g.labels([](int i, int j) { return i >= 4 && i <= 6 && j >= 4 && j <= 6; });
  const auto lines = lines_of(g, labels, {0, 1});
  ASSERT_EQ(lines.size(), 1u);
  const EdgeLine& line = lines[0];
  EXPECT_TRUE(line.closed);
  EXPECT_EQ(line.vertices.front(), line.vertices.back());
  EXPECT_EQ(line.kind, LineKind::outline);
  EXPECT_EQ(std::pair(line.face_a, line.face_b), std::pair(0, 1));
}

TEST(EdgeLines, EdgePointsAreTheVerticesWithANeighbourInAnotherFace) {
  // Row split: row 1 vertices see row 2 and back; no other vertex sees
  // across (neighbours are at most one row away).
  RowSplit c;
  const auto edge = edge_points(c.labels, c.g.neighbours);
  for (std::uint32_t v = 0; v < c.g.size(); ++v)
    EXPECT_EQ(edge[v], c.g.row(v) == 1 || c.g.row(v) == 2) << "vertex " << v;
  // One face: no edge points at all.
  const FaceLabels one = c.g.labels([](int, int) { return 0; });
  EXPECT_EQ(test::count_nonzero(edge_points(one, c.g.neighbours)), 0u);
}

}  // namespace
}  // namespace sherd
