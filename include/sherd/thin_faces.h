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
#pragma once

#include "sherd/faces.h"

#include <span>
#include <vector>

namespace sherd {

struct ThinFaceParams {
  /// Rings a face must reach from its seam to stay (0 = keep every face).
  /// Default chosen by the quality sweep (bench/README.md).
  int min_width = 2;
  bool operator==(const ThinFaceParams&) const = default;
};

/// Dissolves the thin faces of `labels` in place (ids compacted after).
/// Returns how many faces were dissolved. When every face is thin, nothing
/// changes.
std::size_t dissolve_thin_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                const ThinFaceParams& params = {});

}  // namespace sherd
