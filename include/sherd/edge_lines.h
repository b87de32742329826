// Edge feature lines as polylines (beyond the paper; docs/method.md, stage 8).
//
// Each triangle takes the face most of its corners belong to (three
// different faces: the smallest id). A mesh edge whose incident triangles
// carry exactly two faces is a boundary edge between them; boundary edges of
// one face pair chain into polylines, which break where the chain ends or
// branches — at junctions, where three or more faces meet. The chain of
// triangle sides zigzags along a seam that runs through vertex rows; each
// tooth a→b→c whose ends are joined by a mesh edge a–c is cut short, so a
// line stays on mesh edges and vertices but measures the seam, not the
// staircase (on a box edge, 2.3 times the true length before). Each line knows
// its two faces and its kind: `outline` between an original and a fracture
// face (what reassembly needs most), `fracture_ridge` between two fracture
// faces, `crease` between two original faces.
#pragma once

#include "sherd/faces.h"

#include <string_view>
#include <vector>

namespace sherd {

enum class LineKind : std::uint8_t { outline, fracture_ridge, crease };

[[nodiscard]] std::string_view to_string(LineKind kind);

struct EdgeLine {
  std::int32_t face_a = 0, face_b = 0;  ///< face_a < face_b
  LineKind kind = LineKind::crease;
  bool closed = false;                  ///< first vertex == last vertex
  double length = 0;                    ///< in the mesh's units
  std::vector<std::uint32_t> vertices;  ///< mesh vertex ids along the line
};

/// Majority face of each triangle's corners (-1 when no corner has a face).
[[nodiscard]] std::vector<std::int32_t> triangle_faces(std::span<const Triangle> triangles,
                                                       const FaceLabels& labels);

/// The polylines between faces, ordered by (face_a, face_b, first vertex).
/// Lines shorter than `min_length` (mesh units) are left out: where faces
/// carried back from the analysis mesh meet at a junction or a notch, the
/// seams break into stubs of a vertex or two that measure nothing (the
/// pipeline passes 2 h, two analysis edge lengths).
[[nodiscard]] std::vector<EdgeLine> edge_lines(const Mesh& mesh, const Csr& neighbours,
                                               const Csr& triangles_of_vertex,
                                               std::span<const std::int32_t> triangle_face,
                                               std::span<const std::uint8_t> fracture, double min_length = 0);

}  // namespace sherd
