// Stage 0, second half — repairing a scan for the analysis (docs/method.md, stage 0: everyday
// messy files are valid input). The input mesh is left as it
// is, because the outputs keep its vertices and triangles; the analysis runs
// on a repaired copy, and `analysis_vertex` maps its results back.
//
// Welding. Exporters of textured scans split vertices along texture seams,
// and some write every triangle with its own three corners: region growing
// then sees one face per seam patch or per triangle. Referenced vertices at
// exactly the same position (-0 is +0) become one analysis vertex, numbered
// by first appearance, so analysis order follows input order. Unreferenced
// vertices stay vertices of their own, so they stay unlabelled.
//
// Orientation. Meshes repaired or merged from several sources mix triangle
// orientations, and normals of flipped triangles cancel their neighbours'.
// Breadth first over manifold edges (edges of exactly two triangles) from
// the lowest-numbered triangle of each piece, every triangle is turned to
// agree with the one it was reached from. Each piece then faces outward: a
// closed piece (no open-boundary edge) so that its signed volume is
// positive, an open one as most of its triangles did in the input.
//
// Both are linear in the mesh. Vertices at one position share a cell of the
// Morton order (vertex_order.h), so welding compares positions only within
// the cells that hold two or more vertices, in parallel: in a scan whose
// vertices all lie apart there is nothing to compare (a hash table over
// every position took 5 % of a 1M-vertex run, on one thread, nearly every
// probe a cache miss). Orienting uses the triangles across each edge, which
// the rows of neighbours give at little extra cost (as a search of their
// own they took 13 % of a 1M-vertex run's instructions). When every
// manifold edge agrees already, as in nearly every scan, no triangle turns
// within its piece and the pieces are joined in parallel; only otherwise
// does the breadth-first search run, on one thread. Welding works in place
// on a mesh handed over by value: a scan without coincident vertices (the
// common case) is not copied at all.
#pragma once

#include "sherd/mesh.h"
#include "sherd/vertex_order.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

/// The mesh the analysis runs on and how it relates to the input.
struct RepairedMesh {
  Mesh mesh;  ///< welded and oriented; triangle t is input triangle t, same origin
  /// Per input vertex, its vertex in `mesh`; empty when no vertex was
  /// welded (then input vertex v is vertex v of `mesh`).
  std::vector<std::uint32_t> analysis_vertex;
  std::size_t welded_vertices = 0;    ///< input vertices merged into an earlier one
  std::size_t flipped_triangles = 0;  ///< triangles turned to agree with their piece
};

/// Welds the referenced vertices of `input` that share a position; the
/// triangles keep their order and orientation. The result's mesh is
/// `input` itself, welded in place.
/// \throw InvalidInput for a mesh of 2^25 vertices or more (spatial_order).
[[nodiscard]] RepairedMesh weld_coincident_vertices(Mesh&& input);

/// The same for a mesh already in Morton order, `reorder(input, order)`:
/// the order's shared cells say where to look.
[[nodiscard]] RepairedMesh weld_coincident_vertices(Mesh&& ordered, const VertexOrder& order);

/// The same on a copy of `input`.
[[nodiscard]] RepairedMesh weld_coincident_vertices(const Mesh& input);

/// Orients the triangles of `mesh` consistently per piece, outward (see
/// the top of the file), in place. Returns how many were flipped.
std::size_t orient_consistently(Mesh& mesh);

/// The same with the triangles across every edge given, as
/// vertex_neighbours finds them (orienting changes neither the rows of
/// neighbours nor the open-boundary edges, so the caller keeps them).
std::size_t orient_consistently(Mesh& mesh, std::span<const std::uint32_t> across);

}  // namespace sherd
