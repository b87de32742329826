// Stage 3 — flatness and seed order (Xun et al. 2015, §3, step 2 and the
// "improvement" that removes the flat-area threshold α).
//
// flatness(v) is the largest angle between n_v and a neighbour's normal: the
// quantity the paper compares with α. Region growing takes its seeds in
// ascending flatness (ties by vertex index), so every face starts from the
// flattest free vertex, as near the middle of a face as the data allows.
#pragma once

#include "sherd/mesh.h"

#include <vector>

namespace sherd {

/// max over u ∈ N(v) of ∠(n_v, n_u), in degrees; 0 for isolated vertices.
[[nodiscard]] std::vector<float> flatness(std::span<const Vec3> normals, const Csr& neighbours);

/// Vertices sorted by ascending flatness, ties by index; isolated vertices
/// (no neighbours) are left out.
[[nodiscard]] std::vector<std::uint32_t> seed_order(std::span<const float> flatness, const Csr& neighbours);

}  // namespace sherd
