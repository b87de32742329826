// Stage 6, scale check — the roughness ball for this mesh (ours, beyond the
// paper; docs/method.md).
//
// The ball radius r is a length of the analysis mesh (2 h by default), and
// a break whose relief is gentler than the generator's reads smooth at
// that scale: the faces are found, but the break is typed original with
// the surface it cuts. A break's relief grows with the scale it is looked
// at (its bumps have bumps), a smooth surface's noise does not. So the
// faces' types are judged again with larger balls, r·1.25 and r·1.5: where
// a larger ball turns a large share of the surface — 30 % of the vertices
// by default — from original to fracture, the break had relief that the
// smaller ball missed, and the smallest such ball is used for the whole
// analysis. Otherwise r stands. On fragments with the generator's breaks,
// the larger balls turn at most 8 % of a fragment (100 fragments, seed
// 101), on the real scans at most 5 %; on smoother breaks 21–76 %
// (bench/README.md, "Smooth breaks").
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
  /// One ball centre per this many interior vertices of a face.
  int sample_every = 16;
};

/// What the check found.
struct RoughnessScale {
  double ball_radius = 0;   ///< radius used, in mean edge lengths of the analysis mesh
  double turned_share = 0;  ///< share of the vertices that radius turned to fracture (0 when r stands)
};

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

}  // namespace sherd
