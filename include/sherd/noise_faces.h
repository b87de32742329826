// Stage 5 — noise faces (Xun et al. 2015, §3, last part).
//
// Region growing leaves tiny faces where the surface is locally concave or
// convex, mostly along edges. A face with fewer than K vertices merges into
// the adjacent real face (at least K vertices) whose normal is closest to its
// own. Two noise faces never merge with each other while a real neighbour
// exists, because they may belong to different real faces. Noise faces with
// no real neighbour are retried after the others have merged, and a group
// that never touches a real face becomes one face.
#pragma once

#include "sherd/faces.h"

namespace sherd {

struct NoiseFaceParams {
  /// K: faces with fewer vertices are noise. Default 10, the paper's value.
  int min_vertices = 10;
  bool operator==(const NoiseFaceParams&) const = default;
};

/// Merges the noise faces of `labels` in place; ids are compacted after.
/// Returns how many noise faces were merged away.
std::size_t merge_noise_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                              const NoiseFaceParams& params = {});

}  // namespace sherd
