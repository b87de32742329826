// Stage 4 — region growing on vertex normals (Xun et al. 2015, §3, steps 1–6).
//
// From the flattest free vertex, a face grows breadth first. Popping v_i, an
// unassigned neighbour v_j joins when
//   proximity = ω·θ(v_j, v_i) + (1−ω)·∠(n_{v_j}, n_S) < β,
// where θ(v_j, v_i) is the mean angle between n_{v_i} and the normals of
// N(v_j) (local flatness around v_j as seen from v_i) and n_S the normalised
// sum of the normals already in the face, kept up to date as it grows. A
// vertex refused from one parent may still be accepted from another.
#pragma once

#include "sherd/faces.h"

namespace sherd {

struct RegionGrowingParams {
  /// ω, weight of the local term θ against the face term (the paper gives
  /// no value). Default chosen by the quality sweep (bench/README.md).
  double omega = 0.7;
  /// β, proximity threshold in degrees (no value in the paper). Default
  /// chosen by the quality sweep (bench/README.md).
  double beta = 12.0;
  bool operator==(const RegionGrowingParams&) const = default;
};

/// Faces grown from `seeds` (see seed_order) over the vertex normals.
[[nodiscard]] FaceLabels grow_regions(std::span<const Vec3> normals, const Csr& neighbours,
                                      std::span<const std::uint32_t> seeds,
                                      const RegionGrowingParams& params = {});

}  // namespace sherd
