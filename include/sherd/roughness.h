// Stage 6 — roughness (Xun et al. 2015, §4).
//
// Local bending energy e_k(p) = (1/k) Σ_{q∈N(p)} ‖n_p − n_q‖² / ‖p − q‖²,
// multiplied by ℓ² so it has no unit (our addition: thresholds then hold for
// millimetres and metres alike). The integral invariant e_{k,r}(p) is the
// mean of e_k over N_r(p): the part of the ball B_r(p) ∩ surface connected
// to p through mesh edges inside the ball, so the far side of a thin sherd
// does not leak in. p is a rough (fracture) point when e_{k,r}(p) > ϖ.
//
// Beyond the paper: e_{k,r} is curvature squared, so a rounded rim or a
// small smooth bump reads as rough as a break. The normal-fit residual
// (integrate_over_ball's second output) measures only what is left of the
// normal field after a fit over the same ball that any smooth surface, and
// any rounded edge, passes.
#pragma once

#include "sherd/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct RoughnessParams {
  /// r, radius of the integration ball in mean edge lengths ℓ (the paper
  /// picks it "based on the noise level"). Default chosen by the quality
  /// sweep (bench/README.md).
  double ball_radius = 2.0;
  /// N_r(p) connected through mesh edges inside the ball (docs/method.md). false: the
  /// whole Euclidean ball B_r(p), for the ablation that shows why.
  bool connected_ball = true;
  /// Also compute the normal-fit residual and judge faces by it (beyond the
  /// paper). false: faces are judged by e_{k,r}, as in the paper. Default
  /// chosen by the quality benchmark (bench/README.md).
  bool fit_residual = true;
};

/// e_k(p)·ℓ² for every vertex (0 for isolated vertices).
[[nodiscard]] std::vector<float> bending_energy(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                                const Csr& neighbours, double mean_edge);

/// e_{k,r}: the mean of `energy` over the ball N_r(p) of radius
/// `params.ball_radius`·ℓ around every vertex.
///
/// With `fit_residual` given, also the normal-fit residual of `normals` over
/// the same balls, from the one walk of the balls: a roughness that tells a
/// smooth bend from a rough break. Over N_r(p) the tangential components
/// (n·t₁, n·t₂) of the normals, in p's tangent frame, are fitted by least
/// squares as c₀ + c₁x + c₂x² + c₃x³ + c₄y, x across the direction in which
/// the normal bends most (from a first, affine fit) and y along it; the
/// residual is their mean squared misfit (dimensionless).
///
/// On any smooth surface — plane, cylinder, sphere — the tangential normal
/// is, to first order, linear in the offset (the shape operator applied to
/// it); across a rounded edge or rim it follows the rounding's profile,
/// which the cubic takes up — where an arc meets a flat, the kink leaves
/// about a tenth of what an affine fit leaves, which read rounded edges
/// 2.5 ℓ in radius rougher than breaks. So the fit leaves little but noise
/// there, while on a rough break the normal wobbles within the ball in
/// every direction and the residual stays. A sharp crease
/// inside the ball is a step and does leave a residual, but region growing
/// cuts faces there and seams are left out of a face's share
/// (face_types.h).
///
/// With `centres` given, only those vertices are computed (the others are
/// 0): the scale check (roughness_scale.h) samples larger balls so.
[[nodiscard]] std::vector<float> integrate_over_ball(std::span<const Vec3> positions,
                                                     std::span<const float> energy, const Csr& neighbours,
                                                     double mean_edge, const RoughnessParams& params = {},
                                                     std::span<const Vec3> normals = {},
                                                     std::vector<float>* fit_residual = nullptr,
                                                     std::span<const std::uint32_t> centres = {});

}  // namespace sherd
