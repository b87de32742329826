// Stage 7b — seam refinement (beyond the paper).
//
// Region growing stops where a face's normals stop agreeing, which along
// an abraded edge is a ring or so before the rounding's middle; the
// fracture face then holds the original side's last ring, or the other way
// round. After merging, every vertex within `rings` of an original–fracture
// seam takes the side whose surface it continues: the face whose band
// normal (the mean normal of its vertices 2 to 4 rings from that seam,
// past the smoothing blur) is closer to its own. On a rounded edge that
// moves the seam to where the normal has turned half-way, as the ground
// truth draws it; on a sharp crease the seam vertices' normals are the
// average of both sides and stay.
#pragma once

#include "sherd/faces.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct SeamRefinementParams {
  /// Rings on each side of an original–fracture seam that may change face
  /// (0: the seam vertices only; −1: off). Default chosen by the quality
  /// sweep (bench/README.md).
  int rings = 1;
};

/// Refines the original–fracture seams of `labels` in place (`fracture` per
/// face). Ring by ring from the seam, so that a vertex moves only next to
/// one already on its new side; a move that would leave the vertex with no
/// neighbour in its new face is undone, and so are all moves into and out
/// of a face that would no longer be one region. Faces emptied by the moves are
/// dropped and the rest renumbered, `fracture` following. Returns how many
/// vertices changed face.
std::size_t refine_seams(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                         std::span<const Vec3> vertex_normals, const Csr& neighbours,
                         const SeamRefinementParams& params = {});

}  // namespace sherd
