// Stage 5b — thin faces (beyond the paper).
//
// Where two faces meet at a crease, smoothing bends the normals over a few
// rows of vertices, and region growing leaves those rows as a long strip
// face of its own: too large for the noise-face rule (K vertices), too thin
// to be a surface of the fragment. A face is thin when none of its vertices
// is `min_width` rings or more from another face. Thin faces dissolve: their
// vertices go, ring by ring from the faces around them, to the adjacent
// face whose normal is closest to the vertex's own, which puts the seam in
// the middle of the crease.
//
// Stage 6b — edge strips (beyond the paper). An abraded edge between an
// original and a fracture surface is rounded; region growing leaves the
// rounding as a strip face of its own, wider than a thin face, and its
// curvature reads rough. Once faces have types, a strip narrower than
// `edge_strip_width` rings that runs between a wide original face and a
// wide fracture face dissolves into them the same way, which splits the
// rounding where its normal turns half-way, as the ground truth does.
#pragma once

#include "sherd/faces.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

struct ThinFaceParams {
  /// Rings a face must reach from its seam to stay (0 = keep every face).
  /// Default chosen by the quality sweep (bench/README.md).
  int min_width = 2;
  /// Rings an edge strip must reach to stay (0 = keep every strip). Default
  /// chosen by the quality sweep (bench/README.md).
  int edge_strip_width = 3;
};

/// Dissolves the thin faces of `labels` in place (ids compacted after).
/// Returns how many faces were dissolved. When every face is thin, nothing
/// changes.
std::size_t dissolve_thin_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                const ThinFaceParams& params = {});

/// Dissolves the edge strips of `labels` in place, `fracture` (per face)
/// following the renumbering. A face is an edge strip when it does not reach
/// `params.edge_strip_width` rings from its seam and, of its vertices that
/// touch a wide face, at least 40% touch a wide original face and 40% a
/// wide fracture face.
/// A strip whose fracture side is itself narrow — the break across a thin
/// pot wall, cut lengthwise by region growing — stays. Returns how many
/// faces were dissolved.
std::size_t dissolve_edge_strips(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                                 std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                 const ThinFaceParams& params = {});

}  // namespace sherd
