// Seams on the scan (beyond the paper: scale; docs/method.md, "Scale").
//
// When a fragment was analysed on a resampled copy (resampling.h), each
// scan vertex first takes the face of its region's analysis vertex, so a
// seam on the scan follows region borders: a staircase of the analysis edge
// length h. This stage places the seam on the scan itself. Near a seam —
// in a region whose analysis vertex has a neighbour of another face — each
// scan vertex goes to the face, among the faces around that analysis
// vertex, whose local surface it lies nearest: the plane through that
// face's analysis vertices within two rings, with their mean smoothed
// normal. On a crease the seam then lands on the line where the two planes
// meet, on a rounded edge half-way round it, and between an original face
// and a break where the original surface ends. A vertex moves at most to a
// face that its region already touches, so the faces found at the analysis
// scale keep their shape.
#pragma once

#include "sherd/pipeline.h"

#include <span>

namespace sherd {

/// Moves the vertices of one resampled piece near seams to their nearest
/// face (see the header). `positions` are the piece's scan positions, in
/// piece order; `cluster` maps each to its analysis vertex (input order of
/// the analysis mesh), as PreparedScan::Piece::cluster; `analysis_face` is
/// the face of every analysis vertex (input order); `face` is the face of
/// every piece vertex, updated in place. Returns the vertices moved.
std::size_t place_seams_on_scan(std::span<const Vec3> positions, std::span<const std::uint32_t> cluster,
                                const PreparedMesh& analysis, std::span<const std::int32_t> analysis_face,
                                std::span<std::int32_t> face);

}  // namespace sherd
