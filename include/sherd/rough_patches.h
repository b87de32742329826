// Stage 6c — rough patches (beyond the paper).
//
// Region growing follows normals only. Where a break meets an original
// surface at a shallow angle through a rounded (abraded) edge it grows on
// across, and the joint face takes the type of its larger part: a whole
// break surface reads original. After typing, an original face holding a
// large connected patch of clearly rough interior — residual above
// `factor`·ϖ, cleaned by a majority vote among neighbours so that scattered
// noise does not connect — is split: the patch, grown back through rough
// points to the seams its core keeps away from, becomes a fracture face of
// its own. What is left of the original face, if the patch cut it in
// pieces, becomes one face per piece.
#pragma once

#include "sherd/faces.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct RoughPatchParams {
  /// Patch core: interior points whose roughness exceeds factor·ϖ.
  /// Default chosen by the quality sweep (bench/README.md).
  double factor = 2;
  /// Smallest core, as a share of the mesh's vertices (0: off). Default
  /// chosen by the quality sweep (bench/README.md).
  double min_share = 0.005;
  /// Majority votes over each point and its same-face neighbours.
  int majority_passes = 2;
};

/// Splits rough patches off the original faces of `labels` in place
/// (`fracture` per face, new faces appended). `interior` is face_interior's,
/// `roughness` the per-vertex measure faces are judged by and `threshold`
/// its ϖ; a patch grows back `grow_rings` rings through points above ϖ.
/// Returns how many patches were split off.
std::size_t split_rough_patches(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                                std::span<const std::uint8_t> interior, std::span<const float> roughness,
                                double threshold, const Csr& neighbours, int grow_rings,
                                const RoughPatchParams& params = {});

}  // namespace sherd
