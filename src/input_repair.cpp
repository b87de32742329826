#include "sherd/input_repair.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <memory>

namespace sherd {
namespace {

constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

/// A 64-bit hash of the three coordinates' bit patterns.
std::uint64_t position_hash(const Vec3& p) {
  std::uint32_t bits[3];
  std::memcpy(bits, p.data(), sizeof bits);
  std::uint64_t h = (bits[0] * 0x9E3779B97F4A7C15ull) ^ (bits[1] * 0xC2B2AE3D27D4EB4Full);
  h = (h ^ (h >> 31)) + bits[2] * 0x165667B19E3779F9ull;
  return h ^ (h >> 29);
}

/// Whether triangle t, as stored, runs from a to b along one of its edges.
bool runs_from_to(const Triangle& t, std::uint32_t a, std::uint32_t b) {
  return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

}  // namespace

RepairedMesh weld_coincident_vertices(Mesh&& input) {
  RepairedMesh out;
  out.mesh = std::move(input);
  std::vector<Vec3>& positions = out.mesh.positions;
  const std::size_t n = positions.size();
  std::vector<std::uint8_t> used(n, 0);
  for (const Triangle& t : out.mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;

  // Welded in place: a vertex's analysis vertex is never above it, so the
  // positions move down into their slots in one forward pass (below).
  out.analysis_vertex.resize(n);
  // Open addressing with linear probing. A slot holds the first vertex of a
  // position in its low half and its hash's high bits in the high half, so
  // a probe reads a position only when those agree.
  const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(2 * n, 16));
  constexpr std::uint64_t empty = ~std::uint64_t{0};
  std::vector<std::uint64_t> slots(capacity, empty);
  std::uint32_t kept = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = positions[v] + Vec3::Zero();  // -0 becomes +0
    positions[v] = p;
    if (used[v]) {
      const std::uint64_t hash = position_hash(p), tag = hash & ~std::uint64_t{none};
      std::size_t slot = hash & (capacity - 1);
      for (; slots[slot] != empty; slot = (slot + 1) & (capacity - 1))
        if ((slots[slot] & ~std::uint64_t{none}) == tag && positions[slots[slot] & none] == p) break;
      if (slots[slot] != empty) {
        out.analysis_vertex[v] = out.analysis_vertex[slots[slot] & none];
        ++out.welded_vertices;
        continue;
      }
      slots[slot] = tag | v;
    }
    out.analysis_vertex[v] = kept++;
  }
  if (out.welded_vertices == 0) {
    out.analysis_vertex = {};  // nothing moves: vertex v stays v
    return out;
  }
  slots = {};
  // Kept vertices take the next analysis vertex in turn; a welded one maps
  // to an earlier kept one's, below that count.
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (out.analysis_vertex[v] == next) positions[next++] = positions[v];
  positions.resize(kept);
  for (Triangle& t : out.mesh.triangles)
    for (std::uint32_t& c : t) c = out.analysis_vertex[c];
  return out;
}

RepairedMesh weld_coincident_vertices(const Mesh& input) { return weld_coincident_vertices(Mesh(input)); }

std::size_t orient_consistently(Mesh& mesh) { return orient_consistently(mesh, vertex_triangles(mesh)); }

std::size_t orient_consistently(Mesh& mesh, const Csr& around) {
  const std::size_t count = mesh.triangle_count();
  // across[3t + k]: the triangle on the other side of edge k (corners k, k+1)
  // of t; `none` on an open boundary, `several` on a non-manifold edge.
  // Found at corner k: of the triangles around it, those that also have
  // corner k+1 share the edge. With each triangle's corners after and
  // before that vertex listed for the row, all of a row's edges are
  // settled by comparisons in a small buffer. Rows are independent and
  // each (t, k) is written by one: they run in parallel.
  constexpr std::uint32_t several = none - 1;
  const auto across = std::make_unique_for_overwrite<std::uint32_t[]>(3 * count);  // every entry written below
  // Edge k of t, over the whole triangles around its first corner: for
  // rows with a triangle that has a corner twice, or with very many.
  const auto across_edge = [&](std::uint32_t t, int k, std::span<const std::uint32_t> row) {
    const std::uint32_t b = mesh.triangles[t][(k + 1) % 3];
    std::uint32_t other = none;
    int sharing = 0;
    for (const std::uint32_t x : row) {
      const Triangle& c = mesh.triangles[x];
      int hits = (c[0] == b) + (c[1] == b) + (c[2] == b);
      hits = x == t ? 0 : hits;
      sharing += hits;
      other = hits ? x : other;
    }
    across[3 * t + k] = sharing <= 1 ? other : several;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.vertex_count(), 4096), [&](const auto& range) {
    constexpr std::size_t most = 32;
    std::uint32_t next[most], previous[most], corner[most];
    for (std::size_t a = range.begin(); a != range.end(); ++a) {
      const auto row = around[a];
      const std::size_t m = row.size();
      bool simple = m <= most;  // and a occurs once in each of its triangles
      for (std::size_t i = 0; simple && i < m; ++i) {
        const Triangle& c = mesh.triangles[row[i]];
        const std::uint32_t k = c[0] == a ? 0 : c[1] == a ? 1 : 2;
        next[i] = c[(k + 1) % 3], previous[i] = c[(k + 2) % 3], corner[i] = k;
        simple = i == 0 || row[i] != row[i - 1];
      }
      if (!simple) {
        for (const std::uint32_t t : row)
          for (int k = 0; k < 3; ++k)
            if (mesh.triangles[t][k] == a) across_edge(t, k, row);
        continue;
      }
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint32_t b = next[i];
        std::uint32_t other = none;
        int sharing = 0;
        for (std::size_t j = 0; j < m; ++j) {
          int hits = (next[j] == b) + (previous[j] == b);
          hits = j == i ? 0 : hits;
          sharing += hits;
          other = hits ? row[j] : other;
        }
        across[3 * row[i] + corner[i]] = sharing <= 1 ? other : several;
      }
    }
  });
  // Breadth first from each piece's first triangle, on one thread: which
  // triangles turn relative to the seed, and the pieces as runs of the
  // queue (whether closed: no open-boundary edge).
  std::vector<std::uint8_t> flip(count, 0), reached(count, 0);
  std::vector<std::uint32_t> queue;
  queue.reserve(count);
  std::vector<std::size_t> first;  // per piece, where it starts in the queue
  std::vector<std::uint8_t> closed;
  for (std::size_t seed = 0; seed < count; ++seed) {
    if (reached[seed]) continue;
    first.push_back(queue.size());
    closed.push_back(1);
    queue.push_back(static_cast<std::uint32_t>(seed));
    reached[seed] = 1;
    for (std::size_t i = first.back(); i < queue.size(); ++i) {
      const std::uint32_t t = queue[i];
      const Triangle& corners = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        // t as stored runs a→b; the neighbour u agrees with t as oriented
        // when, as oriented, it runs the other way.
        const std::uint32_t u = across[3 * t + k];
        if (u == none) closed.back() = 0;
        if (u >= several || reached[u]) continue;
        reached[u] = 1;
        flip[u] = runs_from_to(mesh.triangles[u], corners[k], corners[(k + 1) % 3]) != flip[t];
        queue.push_back(u);
      }
    }
  }
  first.push_back(queue.size());
  reached = {};
  // Six times the signed volume of each triangle about its piece's seed's
  // first corner, in parallel; added below in queue order, as the search
  // met them.
  const auto signed_volume = std::make_unique_for_overwrite<double[]>(queue.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queue.size(), 4096), [&](const auto& range) {
    std::size_t piece = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), range.begin()) - first.begin()) - 1;
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      while (i >= first[piece + 1]) ++piece;
      const Eigen::Vector3d base = mesh.positions[mesh.triangles[queue[first[piece]]][0]].cast<double>();
      const Triangle& corners = mesh.triangles[queue[i]];
      const auto at = [&](int k) { return Eigen::Vector3d(mesh.positions[corners[k]].cast<double>() - base); };
      signed_volume[i] = at(0).dot(at(1).cross(at(2)));
    }
  });
  std::size_t flipped = 0;
  for (std::size_t piece = 0; piece + 1 < first.size(); ++piece) {
    double volume = 0;
    std::size_t turned = 0;
    for (std::size_t i = first[piece]; i < first[piece + 1]; ++i) {
      volume += flip[queue[i]] ? -signed_volume[i] : signed_volume[i];
      turned += flip[queue[i]];
    }
    // Turn the piece all over when it faces inward.
    const std::size_t size = first[piece + 1] - first[piece];
    if (closed[piece] ? volume < 0 : 2 * turned > size) {
      for (std::size_t i = first[piece]; i < first[piece + 1]; ++i) flip[queue[i]] ^= 1;
      turned = size - turned;
    }
    flipped += turned;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t)
      if (flip[t]) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  });
  return flipped;
}

}  // namespace sherd
