// Connected sets of vertices in parallel, for the library's own use: a
// lock-free union-find over the mesh edges that a predicate accepts, each
// larger root linked under the smaller so that every root is its set's
// smallest vertex, then the sets numbered in that order — the numbering a
// breadth-first search from each vertex in turn gives, on any number of
// threads. Used for the connected pieces of a scan and the resampling's
// cell clusters.
#pragma once

#include "sherd/mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace sherd::detail {

/// No set: a vertex without edges.
inline constexpr std::uint32_t no_set = std::numeric_limits<std::uint32_t>::max();

/// The root of v's tree in `parent`, whose entries other threads may be
/// linking: once every union is done, the smallest vertex of v's set.
inline std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  for (;;) {
    const std::uint32_t up = std::atomic_ref(parent[v]).load(std::memory_order_relaxed);
    if (up == v) return v;
    v = up;
  }
}

/// Joins the sets of a and b; safe in parallel.
inline void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  for (;;) {
    a = find_root(parent, a), b = find_root(parent, b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    std::uint32_t root = a;
    if (std::atomic_ref(parent[a]).compare_exchange_weak(root, b, std::memory_order_relaxed)) return;
  }
}

/// Per vertex its set (no_set for a vertex without edges) over the edges
/// v–u (v < u) for which joined(v, u); sets numbered by their smallest
/// vertex. Returns the number of sets.
template <class Joined>
std::uint32_t connected_sets(const Csr& neighbours, Joined&& joined, std::vector<std::uint32_t>& set) {
  const auto n = static_cast<std::uint32_t>(neighbours.rows());
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 16384), [&](const auto& range) {
    for (std::uint32_t v = range.begin(); v != range.end(); ++v)
      for (std::uint32_t u : neighbours[v])
        if (u > v && joined(v, u)) unite(parent, v, u);
  });
  set.assign(n, no_set);
  std::uint32_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    if (parent[v] == v && neighbours.degree(v) > 0) set[v] = count++;
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 16384), [&](const auto& range) {
    for (std::uint32_t v = range.begin(); v != range.end(); ++v)
      if (neighbours.degree(v) > 0) set[v] = set[find_root(parent, v)];
  });
  return count;
}

}  // namespace sherd::detail
