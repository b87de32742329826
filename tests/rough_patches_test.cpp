// Stage 6c, rough patches: an original grid face with roughness set by
// hand (the stage reads only roughness, interior and neighbours), so which
// vertices split off follows from where the values were put.
#include "sherd/rough_patches.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <functional>

namespace sherd {
namespace {

constexpr double threshold = 1.0;

/// 31×31 grid, one original face, every vertex interior; roughness
/// `rough_at(i, j)` (in units of ϖ).
struct PatchCase {
  test::Grid g = test::grid(30, 30);
  FaceLabels labels = g.labels([](int, int) { return 0; });
  std::vector<std::uint8_t> fracture{0};
  std::vector<std::uint8_t> interior = std::vector<std::uint8_t>(g.size(), 1);
  std::vector<float> roughness;

  explicit PatchCase(const std::function<float(int, int)>& rough_at) {
    for (std::uint32_t v = 0; v < g.size(); ++v) roughness.push_back(rough_at(g.col(v), g.row(v)));
  }
  std::size_t split(const RoughPatchParams& params = {.factor = 2, .min_share = 0.01, .majority_passes = 2}) {
    return split_rough_patches(labels, fracture, interior, roughness, threshold, g.neighbours, 3, params);
  }
  bool fracture_at(int i, int j) const { return fracture[labels.face_of_vertex[g.at(i, j)]] != 0; }
};

bool in_square(int i, int j) { return i >= 10 && i <= 17 && j >= 10 && j <= 17; }

TEST(RoughPatches, ClearlyRoughSquareBecomesAFractureFace) {
  // An 8×8 square at 10 ϖ in a face at 0.3 ϖ: 64 vertices, over the 1 %
  // (9.6) minimum. The majority vote trims the square's corners from the
  // core; growing back through points above ϖ restores them, and stops at
  // the smooth rest.
  PatchCase c([](int i, int j) { return in_square(i, j) ? 10.0f : 0.3f; });
  EXPECT_EQ(c.split(), 1u);
  EXPECT_EQ(c.labels.count, 2);
  for (std::uint32_t v = 0; v < c.g.size(); ++v) {
    const int i = c.g.col(v), j = c.g.row(v);
    EXPECT_EQ(c.fracture_at(i, j), in_square(i, j)) << "(" << i << "," << j << ")";
  }
}

TEST(RoughPatches, ScatteredNoiseAndSmallPatchesStay) {
  // Every third vertex of a row at 10 ϖ: the majority vote clears it. A
  // 3×3 square (9 vertices) is under the 1 % minimum.
  PatchCase scattered([](int i, int j) { return (i + 2 * j) % 3 == 0 ? 10.0f : 0.3f; });
  EXPECT_EQ(scattered.split(), 0u);
  EXPECT_EQ(scattered.labels.count, 1);
  PatchCase small([](int i, int j) { return i >= 10 && i <= 12 && j >= 10 && j <= 12 ? 10.0f : 0.3f; });
  EXPECT_EQ(small.split(), 0u);
  // Between ϖ and factor·ϖ is rough but not clearly: no core.
  PatchCase mild([](int i, int j) { return in_square(i, j) ? 1.5f : 0.3f; });
  EXPECT_EQ(mild.split(), 0u);
}

TEST(RoughPatches, BandAcrossTheFaceLeavesTwoOriginalFaces) {
  // A rough band, columns 12..17, cuts the face in two: the band is a
  // fracture face, each side an original face of its own.
  PatchCase c([](int i, int) { return i >= 12 && i <= 17 ? 10.0f : 0.3f; });
  EXPECT_EQ(c.split(), 1u);
  EXPECT_EQ(c.labels.count, 3);
  const std::int32_t left = c.labels.face_of_vertex[c.g.at(0, 0)], right = c.labels.face_of_vertex[c.g.at(30, 30)];
  EXPECT_NE(left, right);
  for (std::uint32_t v = 0; v < c.g.size(); ++v) {
    const int i = c.g.col(v);
    const std::int32_t f = c.labels.face_of_vertex[v];
    if (i < 12) EXPECT_EQ(f, left);
    else if (i > 17) EXPECT_EQ(f, right);
    else EXPECT_TRUE(c.fracture[f]);
  }
  EXPECT_FALSE(c.fracture[left]);
  EXPECT_FALSE(c.fracture[right]);
  EXPECT_EQ(split_faces(c.labels, c.g.neighbours), (std::vector<std::uint8_t>(3, 0)));
}

TEST(RoughPatches, FractureFacesAndShareZeroAreLeftAlone) {
  PatchCase typed([](int i, int j) { return in_square(i, j) ? 10.0f : 0.3f; });
  typed.fracture = {1};
  EXPECT_EQ(typed.split(), 0u);
  PatchCase off([](int i, int j) { return in_square(i, j) ? 10.0f : 0.3f; });
  EXPECT_EQ(off.split({.factor = 2, .min_share = 0, .majority_passes = 2}), 0u);
  EXPECT_EQ(off.labels.count, 1);
}

}  // namespace
}  // namespace sherd
