// Stage 6, scale check — the roughness ball for this mesh (ours, beyond the
// paper; docs/method.md).
//
// The ball radius r is a length of the analysis mesh (2 h by default), and
// a break whose relief is gentler than the generator's reads smooth at
// that scale: the faces are found, but the break is typed original with
// the surface it cuts, and little of the fragment is left fracture. A larger
// ball sees more of a break's relief. So where the faces typed at r leave
// under 10 % of the vertices fracture, their types are judged again with
// larger balls, r·1.25 and r·1.5: where a larger ball turns a large share
// of the surface — 30 % of the vertices by default — from original to
// fracture, the break had relief that the smaller ball missed, and the
// smallest such ball is used for the whole analysis. Otherwise r stands.
// (Every face's residual grows with the ball, by 1.5–1.9 times at 1.25 r
// on one brick, the surface's as the break's, while ϖ_fit's lower clamp
// stays: so a larger ball also reads a noisy original face rougher, which
// is why the check is kept to fragments where the break went missing.)
// On fragments with the generator's breaks, whole runs at 1.25 r change
// the type of at most 7 % of a fragment's vertices (100 fragments, seed
// 101), on the real scans at most 5 %; on smoother breaks up to 76 %
// (bench/README.md, "Smooth breaks").
//
// The converse, where the break was found: a larger ball reads every
// face rougher, so it may turn faces from original to fracture but should
// not turn fracture faces original. Where the largest ball turns
// `unstable_types_share` of the vertices or more from fracture to original,
// the faces read rough at r only — original surface with relief at the
// ball's own scale (bumps, noise), rougher there than a gentle break — and
// the types are not to be trusted: the pipeline says so. On 384 labelled
// fragments (10k–200k, gentle to default relief, the real brick) the share
// was 0.53 on the one whose types came out inverted, at most 0.06 on every
// other (bench/README.md, "Session 10").
//
// The check samples: every `sample_every`-th interior vertex of every face
// (at least one per face) is a ball centre, which keeps it to a fraction of
// the roughness stage; a face's type is then the share of its sampled
// vertices above the threshold chosen, as for the full sample, from the
// faces' median residuals (rough_threshold.h).
#pragma once

#include "sherd/face_types.h"
#include "sherd/faces.h"
#include "sherd/mesh.h"
#include "sherd/rough_threshold.h"
#include "sherd/roughness.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct RoughnessScaleParams {
  /// Largest ball tried, as a multiple of the ball radius r, in steps of
  /// r/4 (1: no check, r is used as given).
  double max_factor = 1.5;
  /// Share of the vertices that a larger ball must turn from original to
  /// fracture for it to be used.
  double switch_share = 0.3;
  /// Larger balls are tried only where the faces typed at r leave less
  /// than this share of the vertices fracture (elsewhere only the converse
  /// is measured, at the largest ball): a fragment is broken off, so its break
  /// is a good part of its surface, and a break found is not looked for
  /// again (a noisy original face, just under ϖ_fit at r, was turned on one
  /// 200k brick whose break r had found).
  double found_fracture_share = 0.1;
  /// One ball centre per this many interior vertices of a face.
  int sample_every = 16;
  /// The same for the converse check: denser, as its reading (one share
  /// over all faces) was the same at every 4th, 8th and 16th vertex and
  /// lost at every 32nd (bench/README.md, "Session 10"); it runs beside the
  /// stages after it, so the extra balls cost little.
  int converse_sample_every = 8;
};

/// What the check found.
struct RoughnessScale {
  double ball_radius = 0;   ///< radius used, in mean edge lengths of the analysis mesh
  double turned_share = 0;  ///< share of the vertices that radius turned to fracture (0 when r stands)
  /// The faces typed at r left found_fracture_share or more fracture, so
  /// no larger ball was tried (types_at_larger_ball measures the converse).
  bool break_found = false;
};

/// The converse check (see above): the faces judged at the largest ball of
/// the check.
struct TypesAtLargerBall {
  double ball_radius = 0;      ///< in mean edge lengths of the analysis mesh (0: not measured)
  double turned_original = 0;  ///< share of the vertices that ball turns from fracture to original
};

/// Share of the vertices at or above which a larger ball turning fracture
/// faces original makes the types unreliable (see above).
inline constexpr double unstable_types_share = 0.2;

/// What the check reads: the prepared surface and how the faces were judged
/// at the given radius.
struct ScaleCheckInput {
  std::span<const Vec3> positions;  ///< smoothed
  std::span<const Vec3> normals;
  std::span<const float> bending;   ///< e_k·ℓ²
  const Csr& neighbours;
  double mean_edge = 0;
  const FaceLabels& faces;
  std::span<const std::uint8_t> interior;  ///< face_interior
  std::span<const std::uint8_t> fracture;  ///< per face, at `roughness.ball_radius`
  RoughnessParams roughness;
  /// The threshold the types are judged by (ϖ_fit with the fit residual).
  RoughThresholdParams threshold;
  double tau = 0.5;
};

/// The ball radius to judge the faces at (see above).
[[nodiscard]] RoughnessScale choose_roughness_scale(const ScaleCheckInput& input, const RoughnessScaleParams& params = {});

/// The faces' types at the check's largest ball against those at r (the
/// converse check, for where the break was found). Nothing is measured
/// where the check is off or the threshold given by hand.
[[nodiscard]] TypesAtLargerBall types_at_larger_ball(const ScaleCheckInput& input,
                                                     const RoughnessScaleParams& params = {});

}  // namespace sherd
