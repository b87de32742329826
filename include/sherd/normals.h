// Stage 2 — vertex normals (Xun et al. 2015, §3, the area-weighted form).
//
// The normal of a vertex is the normalised sum of the cross products of its
// incident triangles: each triangle weighs by its area. The angle between two
// unit normals is acos of their clamped dot product, in degrees.
#pragma once

#include "sherd/mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace sherd {

/// Area-weighted unit vertex normals; zero for a vertex without
/// non-degenerate incident triangles.
[[nodiscard]] std::vector<Vec3> vertex_normals(std::span<const Vec3> positions,
                                               std::span<const Triangle> triangles,
                                               const Csr& triangles_of_vertex);

/// ∠(a, b) in degrees for unit vectors.
[[nodiscard]] inline float angle_degrees(const Vec3& a, const Vec3& b) {
  constexpr float to_degrees = static_cast<float>(180.0 / std::numbers::pi);
  return std::acos(std::clamp(a.dot(b), -1.0f, 1.0f)) * to_degrees;
}

}  // namespace sherd
