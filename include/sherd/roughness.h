// Stage 6 — roughness (Xun et al. 2015, §4).
//
// Local bending energy e_k(p) = (1/k) Σ_{q∈N(p)} ‖n_p − n_q‖² / ‖p − q‖²,
// multiplied by ℓ² so it has no unit (our addition: thresholds then hold for
// millimetres and metres alike). The integral invariant e_{k,r}(p) is the
// mean of e_k over N_r(p): the part of the ball B_r(p) ∩ surface connected
// to p through mesh edges inside the ball, so the far side of a thin sherd
// does not leak in. p is a rough (fracture) point when e_{k,r}(p) > ϖ.
#pragma once

#include "sherd/mesh.h"

#include <optional>
#include <vector>

namespace sherd {

struct RoughnessParams {
  /// r, radius of the integration ball in mean edge lengths ℓ (the paper
  /// picks it "based on the noise level"). Default chosen by the quality
  /// sweep (bench/README.md).
  double ball_radius = 2.0;
  /// N_r(p) connected through mesh edges inside the ball (SPEC). false: the
  /// whole Euclidean ball B_r(p), for the ablation that shows why.
  bool connected_ball = true;
};

/// e_k(p)·ℓ² for every vertex (0 for isolated vertices). With `face` given,
/// only neighbours of p's own face count (see integrate_over_ball).
[[nodiscard]] std::vector<float> bending_energy(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                                const Csr& neighbours, double mean_edge,
                                                std::span<const std::int32_t> face = {});

/// e_{k,r}: the mean of `energy` over the connected ball of radius
/// `params.ball_radius`·ℓ around every vertex.
///
/// With `face` given (a face id per vertex), the ball is also cut at face
/// boundaries: beyond the paper, a roughness that does not see across a
/// crease, so a crease between two smooth faces no longer reads as rough
/// on either side while a rough break stays rough inside its own face.
[[nodiscard]] std::vector<float> integrate_over_ball(std::span<const Vec3> positions,
                                                     std::span<const float> energy, const Csr& neighbours,
                                                     double mean_edge, const RoughnessParams& params = {},
                                                     std::span<const std::int32_t> face = {});

}  // namespace sherd
