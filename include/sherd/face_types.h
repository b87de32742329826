// Stage 6, end — original or fracture face (Xun et al. 2015, §4).
//
// A face is a fracture face when the share of its rough points (e_{k,r} > ϖ)
// exceeds τ. Beyond the paper: the share is taken over the face's interior,
// the vertices at least `seam_rings` rings away from any other face. Along
// a seam the ball of e_{k,r} reaches over a crease into the neighbouring
// face, so a crease reads as rough there; counting seams made narrow
// original faces flip to fracture. A face narrower than that is judged on
// its innermost rings.
#pragma once

#include "sherd/faces.h"

#include <vector>

namespace sherd {

struct FaceTypeParams {
  /// τ, share of rough points above which a face is fracture. Default 0.5.
  double tau = 0.5;
  /// Rings along a seam left out of the rough share, the seam itself being
  /// ring 0 (0 = count every vertex, as the paper). Default chosen by the quality sweep (bench/README.md).
  int seam_rings = 3;
};

/// 1 where e_{k,r} > ϖ.
[[nodiscard]] std::vector<std::uint8_t> rough_points(std::span<const float> roughness, double threshold);

/// Per vertex: 1 when it counts for its face's type. A face's interior is
/// its vertices at least `seam_rings` from another face; a face narrower
/// than that counts its innermost rings (the largest seam distance it
/// reaches), which smoothing across its creases bends least.
[[nodiscard]] std::vector<std::uint8_t> face_interior(const FaceLabels& labels, const Csr& neighbours,
                                                      int seam_rings);

/// Median roughness of every face over its interior (as classify_faces
/// counts it), and its vertex count: the sample choose_rough_threshold
/// splits. With τ = 0.5 a face is fracture exactly when this median
/// exceeds ϖ.
struct FaceRoughness {
  std::vector<float> median;
  std::vector<float> vertices;
};
[[nodiscard]] FaceRoughness face_roughness(const FaceLabels& labels, std::span<const std::uint8_t> interior,
                                           std::span<const float> roughness);

/// 1 for every fracture face: more than τ of its interior is rough.
[[nodiscard]] std::vector<std::uint8_t> classify_faces(const FaceLabels& labels,
                                                       std::span<const std::uint8_t> interior,
                                                       std::span<const std::uint8_t> rough, double tau);

/// classify_faces with the interior computed from `params.seam_rings`.
[[nodiscard]] std::vector<std::uint8_t> classify_faces(const FaceLabels& labels, const Csr& neighbours,
                                                       std::span<const std::uint8_t> rough,
                                                       const FaceTypeParams& params = {});

}  // namespace sherd
