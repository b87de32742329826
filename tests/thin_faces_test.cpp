// Stage 5b, thin faces: strips of a grid
// (tests/grids.h) whose ring distances from the seam are column differences.
#include "sherd/thin_faces.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sherd {
namespace {

Vec3 tilted(float degrees) {
  const float r = degrees * std::numbers::pi_v<float> / 180;
  return {std::sin(r), 0, std::cos(r)};
}

/// 13×7 flat grid: A = columns 0..5 (id 0), S = column 6 (id 1, one ring
/// wide: every vertex has a neighbour in A and in B), B = columns 7..12
/// (id 2). Normals by hand (the stage reads only these): A +z, B tilted 40°;
/// S tilted 10° (closer to A) on even rows, 30° (closer to B) on odd rows.
struct StripCase {
  test::Grid g = test::grid(12, 6);
  FaceLabels labels = g.labels([](int i, int) { return i <= 5 ? 0 : i == 6 ? 1 : 2; });
  std::vector<Vec3> normals = [this] {
    std::vector<Vec3> n(g.size());
    for (std::uint32_t v = 0; v < g.size(); ++v) {
      const int i = g.col(v), j = g.row(v);
      n[v] = i <= 5 ? tilted(0) : i >= 7 ? tilted(40) : tilted(j % 2 ? 30 : 10);
    }
    return n;
  }();
};

TEST(ThinFaces, StripBetweenTwoWideFacesSplitsBetweenThem) {
  // With min_width 3: A reaches 5 rings (column 0), B 5 (column 12): both
  // stay; S reaches 0: dissolved. Face normals before: A +z, B 40°. An even
  // S vertex (10°) is 10° from A and 30° from B → A; an odd one (30°) is
  // 30° from A, 10° from B → B. Compacted: A 0, B 1 (first vertex 7).
  StripCase c;
  EXPECT_EQ(dissolve_thin_faces(c.labels, c.normals, c.g.neighbours, {.min_width = 3}), 1u);
  EXPECT_EQ(c.labels.count, 2);
  for (std::uint32_t v = 0; v < c.g.size(); ++v) {
    const int i = c.g.col(v), j = c.g.row(v);
    const int expected = i <= 5 ? 0 : i >= 7 ? 1 : j % 2;
    EXPECT_EQ(c.labels.face_of_vertex[v], expected) << "vertex (" << i << "," << j << ")";
  }
}

TEST(ThinFaces, FaceReachingMinWidthRingsSurvives) {
  // 11×3 grid: A = columns 0..3, B = columns 4..10. A's column 0 is 3 rings
  // from the seam (column 3 is ring 0): kept with min_width 3, thin with 4
  // (B reaches 6 rings and stays); its vertices then all go to B, their
  // only neighbour: one face.
  const auto g = test::grid(10, 2);
  const FaceLabels split = g.labels([](int i, int) { return i <= 3 ? 0 : 1; });
  const auto normals = g.normals();
  FaceLabels three = split;
  EXPECT_EQ(dissolve_thin_faces(three, normals, g.neighbours, {.min_width = 3}), 0u);
  EXPECT_EQ(three.face_of_vertex, split.face_of_vertex);
  FaceLabels four = split;
  EXPECT_EQ(dissolve_thin_faces(four, normals, g.neighbours, {.min_width = 4}), 1u);
  EXPECT_EQ(four.count, 1);
  EXPECT_EQ(four.face_of_vertex, std::vector<std::int32_t>(g.size(), 0));
}

TEST(ThinFaces, NothingChangesWhenEveryFaceIsThin) {
  // 4×3 grid in two faces of two columns: each reaches 1 ring < 3.
  const auto g = test::grid(3, 2);
  FaceLabels labels = g.labels([](int i, int) { return i <= 1 ? 0 : 1; });
  const FaceLabels before = labels;
  EXPECT_EQ(dissolve_thin_faces(labels, g.normals(), g.neighbours, {.min_width = 3}), 0u);
  EXPECT_EQ(labels.face_of_vertex, before.face_of_vertex);
  EXPECT_EQ(labels.count, 2);
}

TEST(ThinFaces, MinWidthZeroDisables) {
  StripCase c;
  const FaceLabels before = c.labels;
  EXPECT_EQ(dissolve_thin_faces(c.labels, c.normals, c.g.neighbours, {.min_width = 0}), 0u);
  EXPECT_EQ(c.labels.face_of_vertex, before.face_of_vertex);
  EXPECT_EQ(c.labels.count, 3);
}

}  // namespace
}  // namespace sherd
