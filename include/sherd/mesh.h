// The indexed triangle mesh every stage works on, and its CSR adjacency.
//
// Positions are a contiguous array of float triples, measured from a double
// origin so that a scan in georeferenced coordinates (10^5–10^6 m from 0)
// keeps float's resolution of about 10^-7 of its own size; triangles are
// uint32 triples (libigl's V/F). Topology never changes after loading, so
// adjacency is built once in compressed-sparse-row form and tolerates
// non-manifold scan edges, open boundaries and several components.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

using Vec3 = Eigen::Vector3f;
using Triangle = std::array<std::uint32_t, 3>;

/// Vertex positions and triangles; vertex i is input vertex i.
struct Mesh {
  std::vector<Vec3> positions;  ///< relative to `origin`
  std::vector<Triangle> triangles;
  /// Where positions are measured from: vertex i is at origin + positions[i].
  /// Every stage works on the relative positions (lengths, normals and
  /// curvature do not depend on it); only the writers add it back.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();

  [[nodiscard]] std::size_t vertex_count() const { return positions.size(); }
  [[nodiscard]] std::size_t triangle_count() const { return triangles.size(); }
};

/// Compressed sparse rows: row i is items[offsets[i] .. offsets[i+1]).
struct Csr {
  std::vector<std::uint32_t> offsets;  ///< size rows+1, offsets[0] == 0
  std::vector<std::uint32_t> items;

  [[nodiscard]] std::size_t rows() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  [[nodiscard]] std::span<const std::uint32_t> operator[](std::size_t row) const {
    return {items.data() + offsets[row], items.data() + offsets[row + 1]};
  }
  [[nodiscard]] std::uint32_t degree(std::size_t row) const {
    return offsets[row + 1] - offsets[row];
  }
};

/// Items 0..n−1 grouped into `rows` rows by `row_of` (a counting sort, in
/// parallel): row r lists, ascending, the items i with row_of[i] == r; an
/// item whose row_of is outside 0..rows−1 (−1, or a "none" value) is left
/// out. Defined for std::int32_t and std::uint32_t.
template <class Id>
[[nodiscard]] Csr group_into_rows(std::span<const Id> row_of, std::size_t rows);

/// The 1-ring N(v) of every vertex: its distinct edge neighbours, sorted.
/// With `boundary_edge`, also flags every open-boundary edge (used by one
/// triangle only), one flag per CSR item, found for free while the rows are
/// built.
[[nodiscard]] Csr vertex_neighbours(const Mesh& mesh, std::vector<std::uint8_t>* boundary_edge = nullptr);

/// `across` entries: edge k of a triangle lies on an open boundary, or is
/// shared by three or more triangles.
inline constexpr std::uint32_t no_triangle = 0xffffffff;
inline constexpr std::uint32_t several_triangles = no_triangle - 1;

/// The same from the mesh's vertex_triangles, when the caller has them.
/// With `across`, also, at 3t + k, the triangle on the other side of edge k
/// of triangle t (from corner k to corner k + 1): no_triangle on an open
/// boundary, several_triangles on a non-manifold edge. Orienting needs it;
/// the edges are matched in the same sorted rows, at little extra cost.
[[nodiscard]] Csr vertex_neighbours(const Mesh& mesh, const Csr& triangles_of_vertex,
                                    std::vector<std::uint8_t>* boundary_edge = nullptr,
                                    std::vector<std::uint32_t>* across = nullptr);

/// The triangles incident to every vertex, in triangle order.
[[nodiscard]] Csr vertex_triangles(const Mesh& mesh);

/// Mean length ℓ of the distinct mesh edges; every length parameter of sherd
/// is a multiple of it. Zero for a mesh without edges.
[[nodiscard]] double mean_edge_length(const Mesh& mesh, const Csr& neighbours);


}  // namespace sherd
