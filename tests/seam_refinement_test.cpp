// Stage 7b, seam refinement: on a grid (tests/grids.h) every column is one
// ring from the next, so which columns change face follows by hand from
// the normals set per column (the stage reads only these).
#include "sherd/seam_refinement.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace sherd {
namespace {

Vec3 tilted(double degrees) {
  const double r = degrees * std::numbers::pi / 180;
  return Vec3(float(std::sin(r)), 0, float(std::cos(r)));
}

/// 21×5 grid: face 0 = columns 0..`last_of_first`, face 1 the rest;
/// normal of column i tilted by `angle(i)` degrees about y.
struct SeamCase {
  test::Grid g = test::grid(20, 4);
  FaceLabels labels;
  std::vector<std::uint8_t> fracture;
  std::vector<Vec3> normals;

  SeamCase(int last_of_first, bool second_is_fracture, const std::function<double(int)>& angle)
      : labels(g.labels([=](int i, int) { return i <= last_of_first ? 0 : 1; })),
        fracture{0, std::uint8_t(second_is_fracture)} {
    for (std::uint32_t v = 0; v < g.size(); ++v) normals.push_back(tilted(angle(g.col(v))));
  }
  /// First column of face 1, checked to be the same on every row.
  int seam_column() const {
    int first = -1;
    for (int j = 0; j <= g.ny; ++j) {
      int i = 0;
      while (i <= g.nx && labels.face_of_vertex[g.at(i, j)] == 0) ++i;
      for (int k = i; k <= g.nx; ++k) EXPECT_EQ(labels.face_of_vertex[g.at(k, j)], 1) << "(" << k << "," << j << ")";
      if (first < 0) first = i;
      EXPECT_EQ(i, first) << "row " << j;
    }
    return first;
  }
};

/// A rounded edge: 0° up to column 5, 60° from column 13, turning 7.5° per
/// column in between.
double rounded(int i) { return std::clamp(i - 5, 0, 8) * 7.5; }

TEST(SeamRefinement, RoundedEdgeSeamMovesTowardsTheTurn) {
  // Grown seam: original face 0 holds columns 0..11. Its band (rings 2..4:
  // columns 9, 8, 7 at 30°, 22.5°, 15°) points at 22.5°; the fracture
  // band (columns 14..16) at 60°. Ring 0: column 11 (45°) is 22.5° from
  // its own band and 15° from the other → moves; column 12 (52.5°) stays.
  // Ring 1: column 10 (37.5°), 15° from its own band, 22.5° from the
  // other → stays. Seam now between columns 10 and 11.
  SeamCase c(11, true, rounded);
  EXPECT_EQ(refine_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.rings = 1}), 5u);
  EXPECT_EQ(c.seam_column(), 11);
  EXPECT_EQ(c.labels.count, 2);
  EXPECT_EQ(c.fracture, (std::vector<std::uint8_t>{0, 1}));
}

TEST(SeamRefinement, SharpCreaseStays) {
  // 0° up to column 10, 60° after: the ring-0 and ring-1 vertices each sit
  // on their own band's normal.
  SeamCase c(10, true, [](int i) { return i <= 10 ? 0.0 : 60.0; });
  EXPECT_EQ(refine_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.rings = 1}), 0u);
  EXPECT_EQ(c.seam_column(), 11);
}

TEST(SeamRefinement, OnlyOriginalFractureSeamsMove) {
  // The rounded edge of the first test between two original faces: the
  // cylinder rule and merging own those seams, refinement leaves them.
  SeamCase c(11, false, rounded);
  EXPECT_EQ(refine_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.rings = 1}), 0u);
  EXPECT_EQ(c.seam_column(), 12);
}

/// A sharper turn: 0° up to column 8, then 10°, 20°, 50°, 55°, and 60°
/// from column 13.
double sharper(int i) { return i <= 8 ? 0.0 : i == 9 ? 10.0 : i == 10 ? 20.0 : i == 11 ? 50.0 : i == 12 ? 55.0 : 60.0; }

TEST(SeamRefinement, RingsBoundHowFarTheSeamMoves) {
  // The sharper turn. Face 0 holds columns 0..12; its band (columns 10, 9,
  // 8) points at 10°, the fracture band (columns 15..17) at 60°. Ring 0,
  // column 12 (55°), and ring 1, column 11 (50°), are both closer to 60°:
  // rings 0 moves one column, rings 1 two, off (−1) none.
  for (int rings : {-1, 0, 1}) {
    SeamCase c(12, true, sharper);
    const std::size_t moved = refine_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.rings = rings});
    EXPECT_EQ(moved, 5u * std::size_t(rings + 1)) << "rings " << rings;
    EXPECT_EQ(c.seam_column(), 12 - rings) << "rings " << rings;
  }
}

TEST(SeamRefinement, MovesThatWouldSplitAFaceAreUndone) {
  // The sharper turn, with face 0 also holding a one-row peninsula,
  // vertices (13..16, 2), whose base (13, 2) points at 60° and the rest at
  // 0°. The base and columns 11..12 would move to face 1, cutting the
  // peninsula off face 0: all moves out of face 0 are undone.
  SeamCase c(12, true, sharper);
  for (int i = 13; i <= 16; ++i) {
    c.labels.face_of_vertex[c.g.at(i, 2)] = 0;
    if (i > 13) c.normals[c.g.at(i, 2)] = tilted(0);
  }
  // The faces handed in are one region each (the peninsula is joined).
  ASSERT_EQ(split_faces(c.labels, c.g.neighbours), (std::vector<std::uint8_t>{0, 0}));
  const FaceLabels before = c.labels;
  EXPECT_EQ(refine_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.rings = 1}), 0u);
  EXPECT_EQ(c.labels.face_of_vertex, before.face_of_vertex);
}

TEST(Faces, SplitFacesFindsFacesOfSeveralRegions) {
  // 11×3 grid: face 0 = columns 0..2 and 8..10 (two regions), face 1 =
  // columns 3..7 (one).
  const auto g = test::grid(10, 2);
  const FaceLabels labels = g.labels([](int i, int) { return i >= 3 && i <= 7 ? 1 : 0; });
  EXPECT_EQ(split_faces(labels, g.neighbours), (std::vector<std::uint8_t>{1, 0}));
  // Restricted to face 1, face 0 is not walked.
  const std::vector<std::uint8_t> only_second{0, 1};
  EXPECT_EQ(split_faces(labels, g.neighbours, only_second), (std::vector<std::uint8_t>{0, 0}));
}

}  // namespace
}  // namespace sherd
