// Stage 5, noise faces: hand-made labels on grids (tests/grids.h). With
// K = 10, a face of fewer than 10 vertices is noise.
#include "sherd/noise_faces.h"

#include "grids.h"

#include <gtest/gtest.h>

namespace sherd {
namespace {

TEST(NoiseFaces, SmallFaceInsideALargeOneMergesIntoIt) {
  // 11×11 vertices: face 1 = {(5,5), (6,5), (6,6)} (3 < K), face 0 the
  // other 118. Its only neighbour is face 0.
  const auto g = test::grid(10, 10);
  FaceLabels labels =
      g.labels([](int i, int j) { return (j == 5 && (i == 5 || i == 6)) || (i == 6 && j == 6); });
  ASSERT_EQ(labels.count, 2);
  EXPECT_EQ(merge_noise_faces(labels, g.normals(), g.neighbours), 1u);
  EXPECT_EQ(labels.count, 1);
  EXPECT_EQ(labels.face_of_vertex, std::vector<std::int32_t>(g.size(), 0));
}

/// Folded 13×7 grid (crease at column 6, slope 1): A = columns 0..6 (id 0,
/// normal +z, the crease column's bent normals included), B = columns 7..12
/// (id 1, normal (−1,0,1)/√2 exactly: every triangle around column 7 or
/// beyond lies in the rising plane). Two noise faces straddle the crease,
/// each touching both A and B:
///   C1 (id 2) = (6,1), (7,1), (7,2): normal sum n(6,1) + 2·n_B, within
///      about 15° of n_B and 30° or more from A's → joins B;
///   C2 (id 3) = (6,4), (5,4), (5,5): n(6,4) + 2·z, closer to A → joins A.
/// Neither the smallest id nor the larger face would send C1 to B.
struct FoldedCase {
  test::Grid g = test::folded_grid(12, 6, 6, 1.0);
  FaceLabels labels = g.labels([](int i, int j) {
    if ((i == 6 && j == 1) || (i == 7 && (j == 1 || j == 2))) return 2;
    if ((i == 6 && j == 4) || (i == 5 && (j == 4 || j == 5))) return 3;
    return i <= 6 ? 0 : 1;
  });
};

TEST(NoiseFaces, SmallFaceGoesToTheFaceWithTheClosestNormal) {
  FoldedCase c;
  ASSERT_EQ(c.labels.count, 4);
  EXPECT_EQ(merge_noise_faces(c.labels, c.g.normals(), c.g.neighbours), 2u);
  EXPECT_EQ(c.labels.count, 2);
  // Compacted in order of first vertex: A has vertex 0, B vertex (7,0) = 7.
  for (auto [i, j] : {std::pair{6, 1}, {7, 1}, {7, 2}}) EXPECT_EQ(c.labels.face_of_vertex[c.g.at(i, j)], 1);
  for (auto [i, j] : {std::pair{6, 4}, {5, 4}, {5, 5}}) EXPECT_EQ(c.labels.face_of_vertex[c.g.at(i, j)], 0);
}

TEST(NoiseFaces, AdjacentNoiseFacesGoToTheirOwnRealNeighbours) {
  // Flat 12×3 strip: A = columns 0..4 (id 2), N1 = column 5 (id 1),
  // N2 = column 6 (id 0), B = columns 7..11 (id 3). N1 touches A and N2,
  // N2 touches N1 and B. All normals are equal, so were noise faces allowed
  // to join each other, N1's tie would go to the smallest id, N2. Expected:
  // N1 → A, N2 → B; compacted, columns 0..5 are face 0 and 6..11 face 1.
  const auto g = test::grid(11, 2);
  FaceLabels labels = g.labels([](int i, int) { return i <= 4 ? 2 : i == 5 ? 1 : i == 6 ? 0 : 3; });
  EXPECT_EQ(merge_noise_faces(labels, g.normals(), g.neighbours), 2u);
  EXPECT_EQ(labels.count, 2);
  for (std::uint32_t v = 0; v < g.size(); ++v)
    EXPECT_EQ(labels.face_of_vertex[v], g.col(v) <= 5 ? 0 : 1) << v;
}

TEST(NoiseFaces, NoiseFaceWithoutRealNeighbourIsRetried) {
  // 7×3 strip: A = columns 0..4 (15 vertices), N1 = column 5, N2 = column 6.
  // N2 touches only N1: nothing to join in the first round; once N1 is part
  // of A, N2 joins A too. One face, two merges.
  const auto g = test::grid(6, 2);
  FaceLabels labels = g.labels([](int i, int) { return i <= 4 ? 0 : i - 4; });
  EXPECT_EQ(merge_noise_faces(labels, g.normals(), g.neighbours), 2u);
  EXPECT_EQ(labels.count, 1);
  EXPECT_EQ(labels.face_of_vertex, std::vector<std::int32_t>(g.size(), 0));
}

TEST(NoiseFaces, MeshOfNoiseFacesOnlyKeepsOneFacePerConnectedGroup) {
  // Two separate 3×3 grids (9 vertices each, components), each cut into
  // three one-row faces of 3 vertices: every face is noise and none has a
  // real neighbour. Each component becomes one face: 0 and 1.
  auto g = test::grid(2, 2);
  Mesh m = g.mesh;
  for (const Vec3& p : g.mesh.positions) m.positions.push_back(p + Vec3(10, 0, 0));
  for (const Triangle& t : g.mesh.triangles) m.triangles.push_back({t[0] + 9, t[1] + 9, t[2] + 9});
  const Csr n = vertex_neighbours(m);
  FaceLabels labels{{}, 6};
  for (std::uint32_t v = 0; v < 18; ++v) labels.face_of_vertex.push_back(static_cast<std::int32_t>(v / 3));
  merge_noise_faces(labels, vertex_normals(m.positions, m.triangles, vertex_triangles(m)), n);
  EXPECT_EQ(labels.count, 2);
  for (std::uint32_t v = 0; v < 18; ++v) EXPECT_EQ(labels.face_of_vertex[v], v < 9 ? 0 : 1) << v;
}

TEST(NoiseFaces, KOfOneChangesNothing) {
  // No face has fewer than one vertex. The folded case's ids are already in
  // first-vertex order (A 0, B 7, C1 19, C2 57), so compaction keeps them.
  FoldedCase c;
  const FaceLabels before = c.labels;
  EXPECT_EQ(merge_noise_faces(c.labels, c.g.normals(), c.g.neighbours, {.min_vertices = 1}), 0u);
  EXPECT_EQ(c.labels.face_of_vertex, before.face_of_vertex);
  EXPECT_EQ(c.labels.count, 4);
}

}  // namespace
}  // namespace sherd
