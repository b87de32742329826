// Stage 7, merging by rules a (similar normals), b (enclosed fracture) and
// c (cylinder), on column bands of grids (tests/grids.h).
#include "sherd/merging.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sherd {
namespace {

/// Per-vertex 0/1 from a predicate on the column.
std::vector<std::uint8_t> by_column(const test::Grid& g, const std::function<bool(int)>& on) {
  std::vector<std::uint8_t> out(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) out[v] = on(g.col(v));
  return out;
}

MergeResult merge(const test::Grid& g, const FaceLabels& labels, const std::vector<std::uint8_t>& fracture,
                  const std::vector<std::uint8_t>& rough, const MergingParams& params = {}) {
  return merge_faces(labels, fracture, g.mesh.positions, g.normals(), g.neighbours, rough, params);
}

/// Flat 11×5 grid: face 0 = columns 0..4, face 1 = columns 5..10.
struct FlatPair {
  test::Grid g = test::grid(10, 4);
  FaceLabels labels = g.labels([](int i, int) { return i <= 4 ? 0 : 1; });
};

TEST(Merging, CoplanarOriginalFacesMergeByRuleA) {
  // Normals equal: angle 0 < γ = 20 → one face by rule a. γ = 0 (0 < 0 is
  // false) or rule a off keeps two; the cylinder rule is off there, as the
  // smooth seam would merge them too.
  FlatPair c;
  const std::vector<std::uint8_t> smooth(c.g.size(), 0);
  const MergeResult r = merge(c.g, c.labels, {0, 0}, smooth);
  EXPECT_EQ(r.labels.count, 1);
  EXPECT_EQ(r.similar_merges, 1u);
  EXPECT_EQ(r.labels.face_of_vertex, std::vector<std::int32_t>(c.g.size(), 0));
  EXPECT_EQ(merge(c.g, c.labels, {0, 0}, smooth, {.gamma = 0, .cylinder_rule = false}).labels.count, 2);
  EXPECT_EQ(
      merge(c.g, c.labels, {0, 0}, smooth, {.similar_normals = false, .cylinder_rule = false}).labels.count,
      2);
}

TEST(Merging, OriginalAndFractureDoNotMergeByRuleA) {
  // Same normal, different types: not rule a; the fracture face's only
  // neighbour is original, not rule b; not both original, not rule c.
  FlatPair c;
  const MergeResult r = merge(c.g, c.labels, {0, 1}, by_column(c.g, [](int i) { return i >= 5; }));
  EXPECT_EQ(r.labels.count, 2);
  EXPECT_EQ(r.fracture, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(r.similar_merges + r.enclosed_merges + r.cylinder_merges, 0u);
}

TEST(Merging, EnclosedFractureFaceMergesByRuleB) {
  // Ridge profile z = 0 (i ≤ 6), i − 6 (6..12), 18 − i (i ≥ 12): A =
  // columns 0..5 original (+z), F1 = columns 6..11 fracture (rising, ≈45°),
  // F2 = columns 12..18 fracture (falling, ≈−45°). F1–F2 differ by ≈80-90°,
  // far over γ, but F2's only neighbour is F1, a fracture face → merged by
  // rule b. F1 has two neighbours (A, F2) and A–F1 differ in type: nothing
  // else merges. Without rule b the three faces stay.
  const auto g = test::grid(18, 4, 1.0, [](int i, int) {
    return i <= 6 ? 0.0 : i <= 12 ? i - 6.0 : 18.0 - i;
  });
  const FaceLabels labels = g.labels([](int i, int) { return i <= 5 ? 0 : i <= 11 ? 1 : 2; });
  const auto rough = by_column(g, [](int i) { return i >= 6; });
  const MergeResult r = merge(g, labels, {0, 1, 1}, rough);
  EXPECT_EQ(r.labels.count, 2);
  EXPECT_EQ(r.enclosed_merges, 1u);
  EXPECT_EQ(r.similar_merges, 0u);
  EXPECT_EQ(r.fracture, (std::vector<std::uint8_t>{0, 1}));
  for (std::uint32_t v = 0; v < g.size(); ++v) EXPECT_EQ(r.labels.face_of_vertex[v], g.col(v) <= 5 ? 0 : 1);
  EXPECT_EQ(merge(g, labels, {0, 1, 1}, rough, {.enclosed_fracture = false}).labels.count, 3);
}

/// 13×7 grid folded 60° at column 6: A = columns 0..6 (≈ +z), B = columns
/// 7..12 (60°): ≈55° apart, over γ. The seam is A's column 6 and B's
/// column 7: 14 vertices.
struct Fold {
  test::Grid g = test::folded_grid(12, 6, 6, std::sqrt(3.0));
  FaceLabels labels = g.labels([](int i, int) { return i <= 6 ? 0 : 1; });
};

TEST(Merging, CylinderRuleMergesOriginalFacesAcrossASmoothSeam) {
  Fold c;
  const std::vector<std::uint8_t> smooth(c.g.size(), 0), rough(c.g.size(), 1);
  // Smooth seam: share 14/14 > ρ = 0.5 → one face by rule c.
  const MergeResult r = merge(c.g, c.labels, {0, 0}, smooth);
  EXPECT_EQ(r.labels.count, 1);
  EXPECT_EQ(r.cylinder_merges, 1u);
  EXPECT_EQ(r.similar_merges, 0u);
  // Rough seam: share 0 → two faces.
  EXPECT_EQ(merge(c.g, c.labels, {0, 0}, rough).labels.count, 2);
  // Rough on A's seam column only: 7/14 = 0.5, not above ρ = 0.5; above 0.4.
  const auto half = by_column(c.g, [](int i) { return i == 6; });
  EXPECT_EQ(merge(c.g, c.labels, {0, 0}, half, {.rho = 0.5}).labels.count, 2);
  EXPECT_EQ(merge(c.g, c.labels, {0, 0}, half, {.rho = 0.4}).labels.count, 1);
}

TEST(Merging, CylinderRuleNeverMergesFractureFaces) {
  // Smooth seam, but fracture on one or both sides (rule b off, as two lone
  // fracture faces would merge by it).
  Fold c;
  const std::vector<std::uint8_t> smooth(c.g.size(), 0);
  const MergingParams no_b{.enclosed_fracture = false};
  EXPECT_EQ(merge(c.g, c.labels, {1, 1}, smooth, no_b).labels.count, 2);
  EXPECT_EQ(merge(c.g, c.labels, {0, 1}, smooth, no_b).labels.count, 2);
  EXPECT_EQ(merge(c.g, c.labels, {1, 0}, smooth, no_b).labels.count, 2);
}

TEST(Merging, DeterministicWithCompactIds) {
  // Flat 12×3 grid, six bands of two columns, types O O F F O O, ids
  // shuffled (band b has id {4,2,5,0,3,1}[b]); rough exactly on F bands.
  // Rule a joins bands 0+1, 2+3, 4+5 (equal normals, same type); the
  // middle fracture face has two neighbours (no rule b) and the two
  // original faces do not touch (no rule c). Compacted by first vertex:
  // bands → 0 0 1 1 2 2, types 0 1 0.
  const auto g = test::grid(11, 2);
  constexpr int id_of_band[6] = {4, 2, 5, 0, 3, 1};
  const FaceLabels labels = g.labels([&](int i, int) { return id_of_band[i / 2]; });
  const std::vector<std::uint8_t> fracture = {1, 0, 0, 0, 0, 1};  // by id: ids 0 and 5 are bands 3 and 2
  const auto rough = by_column(g, [](int i) { return i / 2 == 2 || i / 2 == 3; });
  const MergeResult r = merge(g, labels, fracture, rough);
  EXPECT_EQ(r.labels.count, 3);
  EXPECT_EQ(r.similar_merges, 3u);
  EXPECT_EQ(r.fracture, (std::vector<std::uint8_t>{0, 1, 0}));
  for (std::uint32_t v = 0; v < g.size(); ++v) EXPECT_EQ(r.labels.face_of_vertex[v], g.col(v) / 4) << v;
  const MergeResult again = merge(g, labels, fracture, rough);
  EXPECT_EQ(again.labels.face_of_vertex, r.labels.face_of_vertex);
  EXPECT_EQ(again.fracture, r.fracture);
}

// A face that grew in a pass must be re-checked even when it kept its id
// (a bug this test found, now fixed): below, B∪C keeps root B; judged on
// the state before that merge, A–B (16°) would be taken, and A would join
// B∪C although they are 21° apart (> γ = 20), depending on which root union
// by rank keeps.
TEST(Merging, BestPairFirstAndRecheckedAfterAMerge) {
  // Flat 12×3 grid, three bands of 4 columns (12 vertices each), normals by
  // hand: A +16°, B 0°, C −10° (about y). Candidates: B–C 10°, A–B 16°.
  // Best first: B–C merge, their normal is the bisector −5°; A–B is then
  // checked against B∪C: 21° ≥ γ = 20, refused. Two faces. (Taking A–B
  // first would give A∪B at +8° and then 18° < 20 to C: one face.)
  const auto g = test::grid(11, 2);
  const auto tilt = [](float degrees) {
    const float r = degrees * std::numbers::pi_v<float> / 180;
    return Vec3(std::sin(r), 0, std::cos(r));
  };
  std::vector<Vec3> normals(g.size());
  std::vector<std::int32_t> expected(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    normals[v] = tilt(g.col(v) < 4 ? 16.0f : g.col(v) < 8 ? 0.0f : -10.0f);
    expected[v] = g.col(v) < 4 ? 0 : 1;
  }
  const std::vector<std::uint8_t> smooth(g.size(), 0);
  // Ids A 0, B 1, C 2 (B∪C keeps root B: fails), and A 0, B 2, C 1 (B∪C
  // keeps root C, so A–B is re-checked: passes). Same faces, same answer.
  for (const bool swapped : {false, true}) {
    const FaceLabels labels = g.labels([&](int i, int) { return swapped && i >= 4 ? 3 - i / 4 : i / 4; });
    const MergeResult r = merge_faces(labels, std::vector<std::uint8_t>{0, 0, 0}, g.mesh.positions, normals, g.neighbours,
                                      smooth, {.cylinder_rule = false});
    EXPECT_EQ(r.labels.count, 2) << (swapped ? "B, C ids swapped" : "ids A 0, B 1, C 2");
    EXPECT_EQ(r.similar_merges, 1u);
    EXPECT_EQ(r.labels.face_of_vertex, expected);
  }
}

}  // namespace
}  // namespace sherd

namespace sherd {
namespace {

TEST(Merging, SplinterJoinsItsLongestSeamNeighbourAndTakesItsType) {
  // Flat 21×11 grid (231 vertices). A = everything but a 3×3 block, original;
  // C = the block (9 vertices), fracture, rough. No rule a–c applies (types
  // differ, C's only neighbour is original). splinter_share 0.05 → limit
  // 11.55 vertices: C joins A and is original. splinter_share 0 keeps it.
  const auto g = test::grid(20, 10);
  const FaceLabels labels = g.labels([](int i, int j) { return i >= 9 && i <= 11 && j >= 4 && j <= 6 ? 1 : 0; });
  const auto rough = by_column(g, [](int) { return true; });
  const MergeResult joined = merge(g, labels, {0, 1}, rough, {.splinter_share = 0.05});
  EXPECT_EQ(joined.labels.count, 1);
  EXPECT_EQ(joined.fracture, (std::vector<std::uint8_t>{0}));
  EXPECT_EQ(joined.splinter_merges, 1u);
  EXPECT_EQ(merge(g, labels, {0, 1}, rough, {.splinter_share = 0}).labels.count, 2);
  // A limit below C's size (0.03 → 6.9 vertices) keeps it too.
  EXPECT_EQ(merge(g, labels, {0, 1}, rough, {.splinter_share = 0.03}).labels.count, 2);
}

TEST(Merging, SplinterJoinsANeighbourOfItsOwnTypeFirst) {
  // Flat 21×11 grid. C = columns 9..11 × rows 3..7 (15 vertices, fracture),
  // B = columns 12..20 × rows 4..6 (27, fracture), A = the rest (original).
  // C's seam with A runs round three sides, with B along rows 4..6 only,
  // yet C keeps its type and joins B. Rule a is off here (C and B are
  // coplanar and would merge by it first); splinter_share 0.1 → limit 23.1
  // vertices: C is a splinter, B is not.
  const auto g = test::grid(20, 10);
  const FaceLabels labels = g.labels([](int i, int j) {
    if (i >= 9 && i <= 11 && j >= 3 && j <= 7) return 1;
    if (i >= 12 && j >= 4 && j <= 6) return 2;
    return 0;
  });
  const auto rough = by_column(g, [](int) { return true; });
  const MergeResult r =
      merge(g, labels, {0, 1, 1}, rough, {.splinter_share = 0.1, .similar_normals = false});
  ASSERT_EQ(r.labels.count, 2);
  EXPECT_EQ(r.splinter_merges, 1u);
  for (std::uint32_t v = 0; v < g.size(); ++v)
    EXPECT_EQ(r.fracture[r.labels.face_of_vertex[v]], labels.face_of_vertex[v] != 0 ? 1 : 0) << "vertex " << v;
}

/// A pot's wall break at the analysis scale: a strip three rings wide
/// (rows 2..4 of a 19×6 grid) between the outer and inner wall (rows 0..1
/// and 5..6, original), split in two at column 9.5 into fracture pieces A
/// and B whose vertex normals the roundings on either side have tilted
/// ±35° about the strip's length (70° apart, over γ). The strip's relief
/// is a checkerboard of ±0.2. `fold` raises everything right of the split
/// with that slope.
struct WallBreak {
  explicit WallBreak(double fold)
      : g(test::grid(19, 6, 1.0, [fold](int i, int j) {
          return (j >= 2 && j <= 4 ? ((i + j) % 2 ? -0.2 : 0.2) : 0.0) + (i > 9 ? fold * (i - 9) : 0.0);
        })) {
    labels = g.labels([](int i, int j) { return j <= 1 ? 0 : j >= 5 ? 1 : i <= 9 ? 2 : 3; });
    normals = g.normals();
    const float tilt = 35.0f * std::numbers::pi_v<float> / 180.0f;
    for (std::uint32_t v = 0; v < g.size(); ++v)
      if (labels.face_of_vertex[v] >= 2)
        normals[v] = Vec3(0, labels.face_of_vertex[v] == 2 ? std::sin(tilt) : -std::sin(tilt), std::cos(tilt));
  }
  [[nodiscard]] std::size_t fracture_faces(const MergingParams& params = {}) const {
    const std::vector<std::uint8_t> smooth(g.size(), 0);
    const MergeResult r = merge_faces(labels, std::vector<std::uint8_t>{0, 0, 1, 1}, g.mesh.positions, normals,
                                      g.neighbours, smooth, params);
    return test::count_nonzero(r.fracture);
  }
  test::Grid g;
  FaceLabels labels;
  std::vector<Vec3> normals;
};

TEST(Merging, PiecesOfOneNarrowBreakPlaneMergeByRuleE) {
  // Flat: A and B lie on z = ±0.2, each 0.1997 off its least-squares plane
  // and the union 0.1999 (ratio 1.001 ≤ 1.5): one break face. Rule e off,
  // nothing else joins them (70° apart, each with three neighbours).
  const WallBreak flat(0.0);
  EXPECT_EQ(flat.fracture_faces(), 1u);
  EXPECT_EQ(flat.fracture_faces({.plane_ratio = 0}), 2u);
  // Faces that reach `strip_rings` rings from another face are not strips:
  // A and B reach ring 1 only.
  EXPECT_EQ(flat.fracture_faces({.strip_rings = 1}), 2u);
}

TEST(Merging, TwoBreaksMeetingAtACornerStayApartUnderRuleE) {
  // B rises at 45°: A is 0.1997 off its plane, B 0.1414, their union 0.8165
  // (ratio 4.09 > 1.5): two breaks meeting at the strip's corner.
  EXPECT_EQ(WallBreak(1.0).fracture_faces(), 2u);
}

/// A 30×20 grid folded at column 15 by `degrees`, with a checkerboard
/// relief of ±0.05 (each half is then 0.05 off its plane): rows 0..1 an
/// original face, the rest one face of type `fracture`.
struct BentBreak {
  explicit BentBreak(double degrees)
      : g(test::grid(30, 20, 1.0, [degrees](int i, int j) {
          return ((i + j) % 2 ? -0.05 : 0.05) + (i > 15 ? std::tan(degrees * std::numbers::pi / 180.0) * (i - 15) : 0.0);
        })) {}
  [[nodiscard]] MergeResult split(std::uint8_t fracture, const MergingParams& params = {}) const {
    const FaceLabels two = g.labels([](int, int j) { return j <= 1 ? 0 : 1; });
    return merge(g, two, {0, fracture}, std::vector<std::uint8_t>(g.size(), 1), params);
  }
  test::Grid g;
};

TEST(Merging, BreakBentIntoTwoPlanesSplitsByRuleF) {
  // Folded by 40°: one plane is 1.73 off the break, the halves 0.050 and
  // 0.038 off theirs (ratio 35 ≥ 2), their normals 40° apart (≥ γ), each
  // touching the original face: two break faces, the fold between them;
  // columns up to 14 in one, from 16 in the other (15, on the fold, fits
  // both).
  const BentBreak bent(40.0);
  const MergeResult r = bent.split(1);
  ASSERT_EQ(r.labels.count, 3);
  EXPECT_EQ(r.plane_splits, 1u);
  EXPECT_EQ(r.fracture, (std::vector<std::uint8_t>{0, 1, 1}));
  const std::int32_t left = r.labels.face_of_vertex[bent.g.at(0, 10)];
  for (std::uint32_t v = 0; v < bent.g.size(); ++v) {
    if (bent.g.row(v) <= 1) {
      EXPECT_EQ(r.labels.face_of_vertex[v], 0) << "vertex " << v;
    } else if (bent.g.col(v) < 15) {
      EXPECT_EQ(r.labels.face_of_vertex[v], left) << "vertex " << v;
    } else if (bent.g.col(v) > 15) {
      EXPECT_NE(r.labels.face_of_vertex[v], left) << "vertex " << v;
    }
  }
  // Off, or with parts required over half the vertices: one break face.
  EXPECT_EQ(bent.split(1, {.split_ratio = 0}).labels.count, 2);
  EXPECT_EQ(bent.split(1, {.split_share = 0.5}).labels.count, 2);
  // Original faces are not breaks: rule f leaves them.
  EXPECT_EQ(bent.split(0).plane_splits, 0u);
}

TEST(Merging, FlatOrGentlyBentBreakStaysOneFaceUnderRuleF) {
  // Flat: two planes fit the relief no better than one. Folded by 10°, the
  // halves' normals are under γ = 20° apart: rule a would join them again.
  EXPECT_EQ(BentBreak(0.0).split(1).labels.count, 2);
  EXPECT_EQ(BentBreak(10.0).split(1).labels.count, 2);
  // With γ at 5°, the 10° fold is two planes: one is 0.40 off, 8 times the
  // halves (0.050, 0.049).
  EXPECT_EQ(BentBreak(10.0).split(1, {.gamma = 5}).labels.count, 3);
}


/// A break's edge at the analysis scale: a 30×20 grid, rows 0..1 and
/// columns 0..1 an original face, rows 2..3 a narrow fracture strip (a
/// rounding typed fracture, or a piece region growing cut off), rows 4..19
/// the break, a wide fracture face; the strip's and the break's relief a checkerboard
/// of ±0.05. The strip's normals are tilted 35° about its length (over γ:
/// rule a does not join it). `rise` lifts rows 0..3 with that slope
/// towards row 0; `fold` bends everything right of column 15 up by that
/// slope, and then the strip ends at column 12 (the break takes rows 2..3
/// beyond it), so that it lies on the left half.
struct BreakEdge {
  BreakEdge(double rise, double fold = 0)
      : g(test::grid(30, 20, 1.0, [rise, fold](int i, int j) {
          return (j >= 2 ? ((i + j) % 2 ? -0.05 : 0.05) : 0.0) + (j < 4 ? rise * (4 - j) : 0.0) +
                 (i > 15 ? fold * (i - 15) : 0.0);
        })) {
    const int strip_end = fold > 0 ? 12 : 29;
    labels = g.labels([strip_end](int i, int j) { return i <= 1 || j <= 1 ? 0 : j <= 3 && i <= strip_end ? 1 : 2; });
    normals = g.normals();
    const float tilt = 35.0f * std::numbers::pi_v<float> / 180.0f;
    for (std::uint32_t v = 0; v < g.size(); ++v)
      if (labels.face_of_vertex[v] == 1) normals[v] = Vec3(0, std::sin(tilt), std::cos(tilt));
  }
  [[nodiscard]] MergeResult merge(const MergingParams& params = {}) const {
    return merge_faces(labels, std::vector<std::uint8_t>{0, 1, 1}, g.mesh.positions, normals, g.neighbours,
                       std::vector<std::uint8_t>(g.size(), 1), params);
  }
  test::Grid g;
  FaceLabels labels;
  std::vector<Vec3> normals;
};

TEST(Merging, NarrowPieceOnAWideBreaksPlaneJoinsItByRuleE) {
  // The strip lies on the break's plane: their union is about as far off
  // one plane as the break alone: one break face beside the original one.
  // Rule e off, or with narrow pieces joined to narrow ones only,
  // the strip stays a face of its own.
  const BreakEdge flat(0.0, 0.0);
  const MergeResult r = flat.merge();
  EXPECT_EQ(r.labels.count, 2);
  EXPECT_EQ(r.plane_merges, 1u);
  EXPECT_EQ(r.labels.face_of_vertex[flat.g.at(10, 2)], r.labels.face_of_vertex[flat.g.at(10, 10)]);
  EXPECT_EQ(flat.merge({.plane_ratio = 0}).labels.count, 3);
  // Rising at 45° the strip is a break of its own meeting this one at a
  // corner: the union is far off any one plane.
  EXPECT_EQ(BreakEdge(1.0, 0.0).merge().labels.count, 3);
}

TEST(Merging, NarrowPieceJoinsTheBreakAfterRuleFSplitsIt) {
  // Folded by 40° at column 15, the break is two planes, and rule f splits
  // it; then the strip joins the left part, whose plane it lies on. Faces:
  // the original one and the two breaks.
  const BreakEdge folded(0.0, std::tan(40.0 * std::numbers::pi / 180.0));
  const MergeResult r = folded.merge();
  EXPECT_EQ(r.plane_splits, 1u);
  EXPECT_EQ(r.labels.count, 3);
  EXPECT_EQ(r.labels.face_of_vertex[folded.g.at(5, 2)], r.labels.face_of_vertex[folded.g.at(5, 10)]);
  EXPECT_NE(r.labels.face_of_vertex[folded.g.at(5, 10)], r.labels.face_of_vertex[folded.g.at(25, 10)]);
}

}  // namespace
}  // namespace sherd
