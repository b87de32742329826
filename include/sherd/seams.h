// Stage 6b — seam placement (beyond the paper).
//
// Where an original face meets a fracture face, region growing puts the
// seam where the normals stop agreeing, which on an abraded (rounded) edge
// is not where the ground truth, or a person, draws it: half-way round the
// rounding. This stage places those seams, by one rule: a vertex near an
// original–fracture seam belongs to the side whose surface it continues,
// the one whose normal is closer to its own. In two steps:
//  1. Edge strips. Region growing often leaves the rounding as a narrow
//     face of its own (its curvature reads rough, so it may be typed
//     either way). A face narrower than `strip_width` rings that runs
//     between a wide original and a wide fracture face dissolves into
//     them, ring by ring from both sides, each vertex to the adjacent face
//     whose mean normal is closer (faces.h, dissolve_faces).
//  2. Seam rings. Every vertex within `rings` of an original–fracture
//     seam takes the other side when that side's band normal (the mean
//     normal of its vertices 2 to 4 rings from the seam, past the
//     smoothing blur) is closer to its own than its own side's. On a
//     rounded edge that moves the seam to where the normal has turned
//     half-way; on a sharp crease the seam vertices' normals are the
//     average of both sides and stay.
// It runs after the faces have types and before merging, so merging sees
// each surface whole.
#pragma once

#include "sherd/faces.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct SeamParams {
  /// Rings an edge strip must reach to stay (0: keep every strip). Default
  /// chosen by the quality sweep (bench/README.md).
  int strip_width = 3;
  /// Rings on each side of an original–fracture seam that may change side
  /// (0: the seam vertices only; −1: off). Default chosen by the quality
  /// sweep (bench/README.md).
  int rings = 1;
};

struct SeamCounts {
  std::size_t strips_dissolved = 0;
  std::size_t vertices_moved = 0;  ///< by step 2
};

/// Places the original–fracture seams of `labels` in place (`fracture` per
/// face, following the renumbering).
///
/// Step 1 dissolves a face when it does not reach `strip_width` rings from
/// its seam and, of its vertices that touch a wide face, at least 40% touch
/// a wide original face and 40% a wide fracture face; a strip whose
/// fracture side is itself narrow — the break across a thin pot wall, cut
/// lengthwise by region growing — stays.
///
/// Step 2 goes ring by ring from the seam, so that a vertex moves only next
/// to one already on its new side; a move that would leave the vertex with
/// no neighbour in its new face is undone, and so are all moves into and
/// out of a face that would no longer be one region. Faces emptied by the
/// moves are dropped.
SeamCounts place_seams(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                       std::span<const Vec3> vertex_normals, const Csr& neighbours,
                       const SeamParams& params = {});

}  // namespace sherd
