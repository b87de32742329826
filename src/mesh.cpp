#include "sherd/mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace sherd {

Csr vertex_neighbours(const Mesh& mesh, std::vector<std::uint8_t>* boundary_edge) {
  return vertex_neighbours(mesh, vertex_triangles(mesh), boundary_edge);
}

Csr vertex_neighbours(const Mesh& mesh, const Csr& triangles_of_vertex, std::vector<std::uint8_t>* boundary_edge) {
  const std::size_t n = mesh.vertex_count();
  // Row v: the other corners of v's triangles, sorted and deduplicated; a
  // neighbour listed once shares a single triangle with v, so the edge is
  // on an open boundary. Rows are built in parallel, a block of vertices
  // into a buffer of its own (sized from the triangle counts, enough for a
  // manifold mesh), then copied into place once their offsets are known.
  constexpr std::size_t block = 8192;
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<std::vector<std::uint32_t>> block_items(blocks);
  std::vector<std::vector<std::uint8_t>> block_boundary(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t first = b * block, last = std::min(n, first + block);
    const std::size_t bound = triangles_of_vertex.offsets[last] - triangles_of_vertex.offsets[first] + 2 * (last - first);
    block_items[b].reserve(bound);
    if (boundary_edge) block_boundary[b].reserve(bound);
  }
  Csr csr;
  csr.offsets.assign(n + 1, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& range) {
    std::vector<std::uint32_t> row;
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      std::vector<std::uint32_t>& items = block_items[b];
      std::vector<std::uint8_t>& boundary = block_boundary[b];
      for (std::size_t v = b * block; v < std::min(n, (b + 1) * block); ++v) {
        row.clear();
        const auto around = triangles_of_vertex[v];
        for (std::size_t i = 0; i < around.size(); ++i) {
          if (i > 0 && around[i] == around[i - 1]) continue;  // a corner repeated: all its corners below
          const Triangle& t = mesh.triangles[around[i]];
          for (int k = 0; k < 3; ++k)
            if (t[k] == v) row.push_back(t[(k + 1) % 3]), row.push_back(t[(k + 2) % 3]);
        }
        std::sort(row.begin(), row.end());
        std::uint32_t kept = 0;
        for (auto it = row.begin(); it != row.end();) {
          auto run = it;
          while (run != row.end() && *run == *it) ++run;
          if (boundary_edge) boundary.push_back(run - it == 1);
          items.push_back(*it);
          ++kept;
          it = run;
        }
        csr.offsets[v + 1] = kept;
      }
    }
  });
  for (std::size_t v = 0; v < n; ++v) csr.offsets[v + 1] += csr.offsets[v];
  csr.items.resize(csr.offsets[n]);
  if (boundary_edge) boundary_edge->resize(csr.items.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& range) {
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      const std::uint32_t at = csr.offsets[b * block];
      std::copy(block_items[b].begin(), block_items[b].end(), csr.items.begin() + at);
      if (boundary_edge) std::copy(block_boundary[b].begin(), block_boundary[b].end(), boundary_edge->begin() + at);
      block_items[b] = {};
      block_boundary[b] = {};
    }
  });
  return csr;
}

Csr vertex_triangles(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  Csr csr;
  csr.offsets.assign(n + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t c : t) ++csr.offsets[c + 1];
  for (std::size_t i = 0; i < n; ++i) csr.offsets[i + 1] += csr.offsets[i];
  csr.items.resize(csr.offsets[n]);
  std::vector<std::uint32_t> cursor(csr.offsets.begin(), csr.offsets.end() - 1);
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t)
    for (std::uint32_t c : mesh.triangles[t]) csr.items[cursor[c]++] = t;
  return csr;
}

double mean_edge_length(const Mesh& mesh, const Csr& neighbours) {
  struct Sum {
    double length = 0;
    std::size_t edges = 0;
  };
  const Sum total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, neighbours.rows(), 4096), Sum{},
      [&](const auto& range, Sum sum) {
        for (std::size_t v = range.begin(); v != range.end(); ++v)
          for (std::uint32_t u : neighbours[v])
            if (u > v) {
              sum.length += (mesh.positions[u] - mesh.positions[v]).norm();
              ++sum.edges;
            }
        return sum;
      },
      [](Sum a, Sum b) { return Sum{a.length + b.length, a.edges + b.edges}; });
  return total.edges ? total.length / static_cast<double>(total.edges) : 0.0;
}

}  // namespace sherd
