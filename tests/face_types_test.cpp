// Stage 6, end: original or fracture face by the share of rough points,
// with the seam rings left out; and the seam distance it relies on. Faces
// are column bands of grids (tests/grids.h), where the ring distance from
// the seam is the column difference.
#include "sherd/face_types.h"

#include "grids.h"

#include <gtest/gtest.h>

namespace sherd {
namespace {

TEST(FaceTypes, RoughShareAboveTauIsFracture) {
  // One face of 100 vertices (10×10, no seam: all interior), rough on the
  // first r vertices: share r/100 against τ = 0.5 — 51 → fracture, 50 (not
  // above) and 40 → original; with τ = 0.3, 40 → fracture.
  const auto g = test::grid(9, 9);
  const FaceLabels one = g.labels([](int, int) { return 0; });
  const auto judge = [&](std::size_t r, double tau) {
    std::vector<std::uint8_t> rough(g.size(), 0);
    std::fill_n(rough.begin(), r, 1);
    return classify_faces(one, g.neighbours, rough, {.tau = tau})[0];
  };
  EXPECT_EQ(judge(51, 0.5), 1);
  EXPECT_EQ(judge(50, 0.5), 0);
  EXPECT_EQ(judge(40, 0.5), 0);
  EXPECT_EQ(judge(40, 0.3), 1);
}

TEST(FaceTypes, RoughSeamOnlyIsOriginalWithSeamRings) {
  // 14×7 grid: A = columns 0..6, B = columns 7..13. A's columns 6, 5, 4, 3
  // are rings 0..3 from the seam, columns 2..0 rings 4..6. Rough: A's
  // columns 3..6 only. All of A: 4/7 = 0.57 > τ → fracture (the paper's rule,
  // seam_rings = 0). Leaving out rings 0..3: A's interior is columns 0..2,
  // none rough → original. B (smooth) is original either way.
  const auto g = test::grid(13, 6);
  const FaceLabels labels = g.labels([](int i, int) { return i <= 6 ? 0 : 1; });
  std::vector<std::uint8_t> rough(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) rough[v] = g.col(v) >= 3 && g.col(v) <= 6;
  EXPECT_EQ(classify_faces(labels, g.neighbours, rough, {.seam_rings = 4}),
            (std::vector<std::uint8_t>{0, 0}));
  EXPECT_EQ(classify_faces(labels, g.neighbours, rough, {.seam_rings = 0}),
            (std::vector<std::uint8_t>{1, 0}));
}

TEST(FaceTypes, NarrowFaceIsJudgedOnItsInnermostRings) {
  // A = columns 0..2 (rings 2, 1, 0), B = columns 3..12. With seam_rings = 4
  // A has no interior; its innermost ring is column 0 (ring 2). Rough along
  // the seam, columns 1 and 2 (what smoothing across a crease does): column
  // 0 is smooth → original, although 2/3 of A is rough. Rough column 0
  // only → fracture.
  const auto g = test::grid(12, 4);
  const FaceLabels labels = g.labels([](int i, int) { return i <= 2 ? 0 : 1; });
  std::vector<std::uint8_t> seam_side(g.size()), inner(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    seam_side[v] = g.col(v) == 1 || g.col(v) == 2;
    inner[v] = g.col(v) == 0;
  }
  EXPECT_EQ(classify_faces(labels, g.neighbours, seam_side, {.seam_rings = 4})[0], 0);
  EXPECT_EQ(classify_faces(labels, g.neighbours, inner, {.seam_rings = 4})[0], 1);
  // A face with no ring beyond its seam is judged on all its vertices.
  const FaceLabels sliver = g.labels([](int i, int) { return i == 0 ? 0 : 1; });
  std::vector<std::uint8_t> all_rough(g.size(), 0);
  for (std::uint32_t v = 0; v < g.size(); ++v) all_rough[v] = g.col(v) == 0;
  EXPECT_EQ(classify_faces(sliver, g.neighbours, all_rough, {.seam_rings = 4})[0], 1);
}

TEST(FaceTypes, SeamDistanceCountsRingsFromTheSeam) {
  // A = columns 0..3, B = columns 4..9: A's column i is 3 − i rings from
  // the seam, B's i − 4; capped at 3, B's columns 7..9 read 3.
  const auto g = test::grid(9, 3);
  const FaceLabels labels = g.labels([](int i, int) { return i <= 3 ? 0 : 1; });
  const auto wide = seam_distance(labels, g.neighbours, 10);
  const auto capped = seam_distance(labels, g.neighbours, 3);
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    const int i = g.col(v), d = i <= 3 ? 3 - i : i - 4;
    EXPECT_EQ(wide[v], d) << "vertex " << v;
    EXPECT_EQ(capped[v], std::min(d, 3)) << "vertex " << v;
  }
}

}  // namespace
}  // namespace sherd
