// Internal vertex order (beyond the paper: performance).
//
// Scans arrive in arbitrary vertex order, and every stage walks 1-rings and
// balls: in file order each neighbour is a cache miss (the connected-ball
// roughness of a shuffled 1M-vertex mesh took 8.8 s, almost all of it
// waiting for memory). The pipeline therefore runs on a copy renumbered
// along a Morton (Z-order) curve of the positions, with triangles sorted by
// their first corner, and maps every result back to input order at the end.
// The order depends on positions only, so the result does not depend on
// the order of the input file either.
#pragma once

#include "sherd/mesh.h"

#include <array>
#include <vector>

namespace sherd {

struct VertexOrder {
  std::vector<std::uint32_t> input_vertex;    ///< internal vertex → input vertex
  std::vector<std::uint32_t> input_triangle;  ///< internal triangle → input triangle
  /// [first, end) of every run of two or more internal vertices that share
  /// one Morton cell, in order. Vertices at one position share a cell, so
  /// these runs are all the welding has to search (input_repair.h).
  std::vector<std::array<std::uint32_t, 2>> shared_cells;
};

/// The Morton order of `mesh`'s vertices and the matching triangle order.
/// \throw InvalidInput for a mesh of 2^25 vertices or more (the key packs
///        the vertex index in 25 bits).
[[nodiscard]] VertexOrder spatial_order(const Mesh& mesh);

/// `mesh` renumbered into `order`.
[[nodiscard]] Mesh reorder(const Mesh& mesh, const VertexOrder& order);

/// out[input[i]] = in[i]: an internal per-element array back in input order
/// (in parallel; `input` is a permutation, so no two writes meet). Defined
/// for std::int32_t, std::uint8_t and float.
template <class T>
[[nodiscard]] std::vector<T> to_input_order(const std::vector<T>& internal,
                                            const std::vector<std::uint32_t>& input);

}  // namespace sherd
