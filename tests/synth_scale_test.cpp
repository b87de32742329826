// Smooth breaks against generated ground truth: a break with under a third
// of the generator's relief reads smooth at the default ball, and the scale
// check (roughness_scale.h) types it at a larger one and says so; where no
// ball of the check sees it, the little fracture left is said to be
// suspect; where a gentle break reads smoother than a bumpy original
// surface and the types come out the wrong way round, the larger ball
// turns the "fracture" original and that is said; breaks with the
// generator's own relief keep the default ball and get no warning.
#include "sherd/pipeline.h"
#include "sherd/synth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace sherd {
namespace {

SynthParams fragment(SynthObject object, std::uint64_t seed, double relief, double abrasion, int sites = 5,
                     std::size_t vertices = 12000) {
  SynthParams p;
  p.object = object;
  p.seed = seed;
  p.target_vertices = vertices;
  p.noise_amplitude = 0.15;
  p.irregular = true;
  p.abrasion_radius = abrasion;
  p.sites = sites;
  p.fracture_roughness = relief;
  return p;
}

/// Fracture balanced accuracy per vertex against the generator's labels.
double balanced_accuracy(const SegmentResult& r, const SynthFragment& f) {
  double hit[2] = {0, 0}, total[2] = {0, 0};
  for (std::size_t v = 0; v < f.gt_fracture.size(); ++v) {
    const int truth = f.gt_fracture[v];
    const std::int32_t face = r.labels.face_of_vertex[v];
    const int found = face >= 0 && r.fracture[face];
    total[truth] += 1;
    hit[truth] += found == truth;
  }
  return 0.5 * (hit[0] / total[0] + hit[1] / total[1]);
}

bool warns(const SegmentResult& r, const std::string& start) {
  return std::any_of(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return w.rfind(start, 0) == 0; });
}

bool warns_of_a_smooth_break(const SegmentResult& r) { return warns(r, "smooth break"); }

TEST(ScaleCheck, SmoothBreakIsTypedAtTheLargerBallAndSaidSo) {
  // A noisy brick (seed of `sherd synth --seed 5`) broken with relief 0.006
  // instead of 0.02: at the default ball every face reads original.
  const SynthFragment f = make_fragment(fragment(SynthObject::brick, 40000120, 0.006, 0.0));
  SegmentParams fixed;
  fixed.roughness_scale.max_factor = 1;
  const SegmentResult at_default = segment(f.mesh, fixed);
  EXPECT_EQ(at_default.pieces.front().ball_radius, 2.0);
  EXPECT_LT(balanced_accuracy(at_default, f), 0.6);
  EXPECT_FALSE(warns_of_a_smooth_break(at_default));

  const SegmentResult checked = segment(f.mesh);
  EXPECT_GT(checked.pieces.front().ball_radius, 2.0);
  EXPECT_GE(balanced_accuracy(checked, f), 0.85);
  EXPECT_TRUE(warns_of_a_smooth_break(checked));
}

TEST(ScaleCheck, BreakNoBallSeesLeavesLittleFractureAndSaysSo) {
  // An abraded, noisy brick (`sherd synth --sites 8 --roughness 0.006`,
  // seed 1) whose break reads smooth at every ball tried: only the rounding
  // of an edge stays rough, one small face.
  const SynthFragment f = make_fragment(fragment(SynthObject::brick, 8000024, 0.006, 2.5, 8, 20000));
  const SegmentResult r = segment(f.mesh);
  EXPECT_LT(balanced_accuracy(r, f), 0.6);
  EXPECT_TRUE(warns(r, "little fracture found"));
}

TEST(ScaleCheck, BreakMissedButForOnePieceLeavesLittleFractureAndSaysSo) {
  // A noisy organic shape at 10k vertices (`sherd synth --sites 5
  // --roughness 0.006 --vertices 10000 --seed 77`, the second noisy organic
  // fragment) whose gentle breaks, half of its surface, read as smooth as
  // its skin: one piece of a break, 2.3 % of the vertices, is all that is
  // typed fracture.
  const SynthFragment f = make_fragment(fragment(SynthObject::organic, 620001861, 0.006, 0.0, 5, 10000));
  const SegmentResult r = segment(f.mesh);
  EXPECT_LT(balanced_accuracy(r, f), 0.6);
  EXPECT_TRUE(warns(r, "little fracture found"));
}

TEST(ScaleCheck, InvertedTypesOfABumpySurfaceAreSaidToDependOnTheScale) {
  // An abraded, noisy organic shape at 10k vertices (`sherd synth --sites 5
  // --roughness 0.006 --vertices 10000`, seed 1, the second organic
  // fragment) whose gentle break reads smoother than its bumpy skin: every
  // face comes out the wrong type. A ball 1.5 times as large turns most of
  // the "fracture" original, which a break never does.
  const SynthFragment f = make_fragment(fragment(SynthObject::organic, 12000037, 0.006, 2.5, 5, 10000));
  const SegmentResult r = segment(f.mesh);
  EXPECT_LT(balanced_accuracy(r, f), 0.3);
  EXPECT_GE(r.pieces.front().larger_ball_turns_original, unstable_types_share);
  EXPECT_TRUE(warns(r, "face types depend on the scale"));
}

TEST(ScaleCheck, BreaksWithTheGeneratorsReliefKeepTheDefaultBall) {
  for (const SynthObject object : all_synth_objects()) {
    const SynthFragment f = make_fragment(fragment(object, 11, 0.02, 2.5));
    const SegmentResult r = segment(f.mesh);
    EXPECT_EQ(r.pieces.front().ball_radius, 2.0) << to_string(object);
    EXPECT_FALSE(warns_of_a_smooth_break(r)) << to_string(object);
    EXPECT_FALSE(warns(r, "little fracture found")) << to_string(object);
    EXPECT_LT(r.pieces.front().larger_ball_turns_original, 0.1) << to_string(object);
    EXPECT_FALSE(warns(r, "face types depend on the scale")) << to_string(object);
  }
}

}  // namespace
}  // namespace sherd
