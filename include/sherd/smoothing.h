// Stage 1 — Laplace smoothing (Xun et al. 2015, §2).
//
// Uniform umbrella operator with a Jacobi update: every vertex moves to the
// mean of its 1-ring as it was in the previous iteration. Open boundary
// vertices average only their boundary neighbours, so an open scan border
// does not shrink inwards. The smoothed positions feed the normals and the
// roughness; the output keeps the input positions.
#pragma once

#include "sherd/mesh.h"

#include <vector>

namespace sherd {

struct SmoothingParams {
  /// Jacobi iterations of the umbrella operator. Default 3: the paper's
  /// value (§2, "3 times iterations proved to be sufficient").
  int iterations = 3;
};

/// Positions after `params.iterations` umbrella steps; `boundary_edge` is
/// vertex_neighbours' flag per CSR item (empty: a closed mesh). Vertices
/// without neighbours stay where they are.
[[nodiscard]] std::vector<Vec3> laplace_smooth(std::span<const Vec3> positions, const Csr& neighbours,
                                               std::span<const std::uint8_t> boundary_edge,
                                               const SmoothingParams& params = {});

}  // namespace sherd
