// Stage 6b, seam placement: on a grid (tests/grids.h) every column is one
// ring from the next, so which columns change face follows by hand from
// the normals set per column (the stage reads only these).
#include "sherd/seams.h"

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

TEST(SeamPlacementRings, RoundedEdgeSeamMovesTowardsTheTurn) {
  // Grown seam: original face 0 holds columns 0..11. Its band (rings 2..4:
  // columns 9, 8, 7 at 30°, 22.5°, 15°) points at 22.5°; the fracture
  // band (columns 14..16) at 60°. Ring 0: column 11 (45°) is 22.5° from
  // its own band and 15° from the other → moves; column 12 (52.5°) stays.
  // Ring 1: column 10 (37.5°), 15° from its own band, 22.5° from the
  // other → stays. Seam now between columns 10 and 11.
  SeamCase c(11, true, rounded);
  EXPECT_EQ(place_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.strip_width = 0, .rings = 1}).vertices_moved, 5u);
  EXPECT_EQ(c.seam_column(), 11);
  EXPECT_EQ(c.labels.count, 2);
  EXPECT_EQ(c.fracture, (std::vector<std::uint8_t>{0, 1}));
}

TEST(SeamPlacementRings, SharpCreaseStays) {
  // 0° up to column 10, 60° after: the ring-0 and ring-1 vertices each sit
  // on their own band's normal.
  SeamCase c(10, true, [](int i) { return i <= 10 ? 0.0 : 60.0; });
  EXPECT_EQ(place_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.strip_width = 0, .rings = 1}).vertices_moved, 0u);
  EXPECT_EQ(c.seam_column(), 11);
}

TEST(SeamPlacementRings, OnlyOriginalFractureSeamsMove) {
  // The rounded edge of the first test between two original faces: the
  // cylinder rule and merging own those seams, refinement leaves them.
  SeamCase c(11, false, rounded);
  EXPECT_EQ(place_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.strip_width = 0, .rings = 1}).vertices_moved, 0u);
  EXPECT_EQ(c.seam_column(), 12);
}

/// A sharper turn: 0° up to column 8, then 10°, 20°, 50°, 55°, and 60°
/// from column 13.
double sharper(int i) { return i <= 8 ? 0.0 : i == 9 ? 10.0 : i == 10 ? 20.0 : i == 11 ? 50.0 : i == 12 ? 55.0 : 60.0; }

TEST(SeamPlacementRings, RingsBoundHowFarTheSeamMoves) {
  // The sharper turn. Face 0 holds columns 0..12; its band (columns 10, 9,
  // 8) points at 10°, the fracture band (columns 15..17) at 60°. Ring 0,
  // column 12 (55°), and ring 1, column 11 (50°), are both closer to 60°:
  // rings 0 moves one column, rings 1 two, off (−1) none.
  for (int rings : {-1, 0, 1}) {
    SeamCase c(12, true, sharper);
    const std::size_t moved = place_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.strip_width = 0, .rings = rings}).vertices_moved;
    EXPECT_EQ(moved, 5u * std::size_t(rings + 1)) << "rings " << rings;
    EXPECT_EQ(c.seam_column(), 12 - rings) << "rings " << rings;
  }
}

TEST(SeamPlacementRings, MovesThatWouldSplitAFaceAreUndone) {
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
  EXPECT_EQ(place_seams(c.labels, c.fracture, c.normals, c.g.neighbours, {.strip_width = 0, .rings = 1}).vertices_moved, 0u);
  EXPECT_EQ(c.labels.face_of_vertex, before.face_of_vertex);
}

/// Step 1 alone.
constexpr SeamParams strips_only{.strip_width = 3, .rings = -1};

/// Columns of a 6-row grid as faces: `faces` gives each column's face id,
/// `degrees` its normal's tilt about y.
struct Columns {
  test::Grid g;
  FaceLabels labels;
  std::vector<Vec3> normals;
  Columns(const std::vector<int>& faces, const std::vector<float>& degrees)
      : g(test::grid(static_cast<int>(faces.size()) - 1, 5)), labels(g.labels([&](int i, int) { return faces[i]; })) {
    for (std::uint32_t v = 0; v < g.size(); ++v) normals.push_back(tilted(degrees[g.col(v)]));
  }
};

TEST(SeamPlacementStrips, RoundedEdgeSplitsBetweenItsOriginalAndFractureFaces) {
  // O = columns 0..9 (original, +z), S = 10..14 (the rounding, turning
  // 10°..50°), F = 15..24 (fracture, 60°). S reaches 2 rings (column 12):
  // a thin face at width 2 it is not, an edge strip at width 3 it is. Its
  // vertices go ring by ring from O and F to the closer normal: columns
  // 10–12 (25° is 25° from O, 35° from F) to O, 13–14 to F.
  std::vector<int> faces(25, 0);
  std::vector<float> degrees(25, 0);
  const float rounding[] = {10, 20, 25, 40, 50};
  for (int i = 10; i < 25; ++i) faces[i] = i < 15 ? 1 : 2, degrees[i] = i < 15 ? rounding[i - 10] : 60;
  Columns c(faces, degrees);
  std::vector<std::uint8_t> fracture{0, 1, 1};
  EXPECT_EQ(place_seams(c.labels, fracture, c.normals, c.g.neighbours, strips_only).strips_dissolved, 1u);
  ASSERT_EQ(c.labels.count, 2);
  EXPECT_EQ(fracture, (std::vector<std::uint8_t>{0, 1}));
  for (std::uint32_t v = 0; v < c.g.size(); ++v)
    EXPECT_EQ(c.labels.face_of_vertex[v], c.g.col(v) <= 12 ? 0 : 1) << "column " << c.g.col(v);
}

TEST(SeamPlacementStrips, BreakAcrossAThinWallStays) {
  // A fracture strip between two wide original faces (a pot wall's break
  // seen edge-on) is no rounded edge: it stays, with its type.
  std::vector<int> faces(25, 0);
  for (int i = 10; i < 25; ++i) faces[i] = i < 15 ? 1 : 2;
  Columns c(faces, std::vector<float>(25, 0));
  std::vector<std::uint8_t> fracture{0, 1, 0};
  const FaceLabels before = c.labels;
  EXPECT_EQ(place_seams(c.labels, fracture, c.normals, c.g.neighbours, strips_only).strips_dissolved, 0u);
  EXPECT_EQ(c.labels.face_of_vertex, before.face_of_vertex);
  EXPECT_EQ(fracture, (std::vector<std::uint8_t>{0, 1, 0}));
}

TEST(SeamPlacementStrips, StripWhoseFractureSideIsNarrowStays) {
  // O (0..9) | S (10..14) | N (15..17, fracture, 1 ring) | F (18..27): S
  // touches no wide fracture face and N no wide original one — the break
  // of a thin wall cut lengthwise — so both stay.
  std::vector<int> faces(28, 0);
  for (int i = 10; i < 28; ++i) faces[i] = i < 15 ? 1 : i < 18 ? 2 : 3;
  Columns c(faces, std::vector<float>(28, 0));
  std::vector<std::uint8_t> fracture{0, 1, 1, 1};
  EXPECT_EQ(place_seams(c.labels, fracture, c.normals, c.g.neighbours, strips_only).strips_dissolved, 0u);
  EXPECT_EQ(c.labels.count, 4);
}

TEST(SeamPlacement, RingsCorrectWhereTheStripWasSplitByFaceNormals) {
  // O = columns 0..9, curved: its normal turns from −30° to 0°, so its mean
  // normal is −15°. S = 10..14 (10°, 20°, 25°, 40°, 50°), F = 15..24
  // (55°, 58°, then 60°; mean about 59°). Step 1 fills S from both sides
  // and decides only where the two fronts meet, column 12 (25°): 40° from
  // O's mean, 34° from F's: to F. Step 2 then judges by the bands next to
  // the seam instead: O's (columns 9, 8, 7) points at about −3°, F's
  // (columns 14..16) at about 54°. Column 12 is 28° from that and 29° from
  // O's band: it goes to O (6 vertices, one per row). Column 11 (20°) and
  // column 13 (40°) stay. The seam ends between 25° and 40°, half-way
  // round from the one band to the other (about 26°).
  std::vector<int> faces(25, 0);
  std::vector<float> degrees(25, 0);
  const float rounding[] = {10, 20, 25, 40, 50, 55, 58};
  for (int i = 0; i < 25; ++i) {
    faces[i] = i < 10 ? 0 : i < 15 ? 1 : 2;
    degrees[i] = i < 10 ? -30.0f + 30.0f * float(i) / 9 : i < 17 ? rounding[i - 10] : 60;
  }
  Columns c(faces, degrees);
  std::vector<std::uint8_t> fracture{0, 1, 1};
  FaceLabels after_step_1 = c.labels;
  std::vector<std::uint8_t> fracture_1 = fracture;
  EXPECT_EQ(place_seams(after_step_1, fracture_1, c.normals, c.g.neighbours, strips_only).strips_dissolved, 1u);
  for (std::uint32_t v = 0; v < c.g.size(); ++v)
    EXPECT_EQ(after_step_1.face_of_vertex[v], c.g.col(v) <= 11 ? 0 : 1) << "step 1, column " << c.g.col(v);

  const SeamCounts counts = place_seams(c.labels, fracture, c.normals, c.g.neighbours);
  EXPECT_EQ(counts.strips_dissolved, 1u);
  EXPECT_EQ(counts.vertices_moved, 6u);
  ASSERT_EQ(c.labels.count, 2);
  EXPECT_EQ(fracture, (std::vector<std::uint8_t>{0, 1}));
  for (std::uint32_t v = 0; v < c.g.size(); ++v)
    EXPECT_EQ(c.labels.face_of_vertex[v], c.g.col(v) <= 12 ? 0 : 1) << "column " << c.g.col(v);
}

}  // namespace
}  // namespace sherd
