#include "sherd/input_repair.h"

#include "sherd/vertex_order.h"

#include "concurrent_sets.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <numeric>
#include <tuple>

namespace sherd {
namespace {

constexpr std::uint32_t none = no_triangle;

/// Whether triangle t, as stored, runs from a to b along one of its edges.
bool runs_from_to(const Triangle& t, std::uint32_t a, std::uint32_t b) {
  return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

/// Welds `mesh` in place, searching only `cells`: cell [first, end) holds
/// the vertices ids[first] .. ids[end − 1], ascending (with `ids` empty,
/// first .. end − 1 themselves). Vertices at one position are in one cell.
RepairedMesh weld_in_cells(Mesh&& mesh, std::span<const std::array<std::uint32_t, 2>> cells,
                           std::span<const std::uint32_t> ids) {
  RepairedMesh out;
  out.mesh = std::move(mesh);
  std::vector<Vec3>& positions = out.mesh.positions;
  const std::size_t n = positions.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) positions[v] += Vec3::Zero();  // -0 becomes +0
  });
  if (cells.empty()) return out;
  std::vector<std::uint8_t> used(n, 0);
  for (const Triangle& t : out.mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  // first[v]: the first referenced vertex at v's position (v itself for
  // the first and for every vertex outside the cells), found cell by cell
  // in parallel: by comparing with the members before it in a small cell,
  // by sorting a large one (all of a mesh far smaller than its extent).
  std::vector<std::uint32_t> first(n);
  std::iota(first.begin(), first.end(), 0u);
  std::atomic<std::size_t> welded = 0;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 256), [&](const auto& range) {
    std::vector<std::uint32_t> members;
    std::size_t merged = 0;
    for (std::size_t c = range.begin(); c != range.end(); ++c) {
      members.clear();
      for (std::uint32_t i = cells[c][0]; i < cells[c][1]; ++i) {
        const std::uint32_t v = ids.empty() ? i : ids[i];
        if (used[v]) members.push_back(v);
      }
      constexpr std::size_t compared = 32;
      if (members.size() <= compared) {
        for (std::size_t j = 1; j < members.size(); ++j)
          for (std::size_t i = 0; i < j; ++i)
            if (positions[members[i]] == positions[members[j]]) {
              first[members[j]] = members[i], ++merged;
              break;
            }
        continue;
      }
      const auto key = [&](std::uint32_t v) {
        const Vec3& p = positions[v];
        return std::tuple(p.x(), p.y(), p.z(), v);
      };
      std::sort(members.begin(), members.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
      for (std::size_t j = 1, group = 0; j < members.size(); ++j)
        if (positions[members[j]] == positions[members[group]])
          first[members[j]] = members[group], ++merged;
        else
          group = j;
    }
    welded += merged;
  });
  out.welded_vertices = welded;
  if (out.welded_vertices == 0) return out;  // nothing moves: vertex v stays v
  used = {};
  // Kept vertices take the next analysis vertex in turn; a welded one takes
  // its first's, which comes before it. The positions move down into their
  // slots in the same forward pass.
  out.analysis_vertex = std::move(first);
  std::uint32_t kept = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    std::uint32_t& a = out.analysis_vertex[v];
    if (a == v)
      positions[kept] = positions[v], a = kept++;
    else
      a = out.analysis_vertex[a];
  }
  positions.resize(kept);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.mesh.triangle_count(), 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t)
      for (std::uint32_t& c : out.mesh.triangles[t]) c = out.analysis_vertex[c];
  });
  return out;
}

}  // namespace

RepairedMesh weld_coincident_vertices(Mesh&& ordered, const VertexOrder& order) {
  return weld_in_cells(std::move(ordered), order.shared_cells, {});
}

RepairedMesh weld_coincident_vertices(Mesh&& input) {
  const VertexOrder order = spatial_order(input);
  return weld_in_cells(std::move(input), order.shared_cells, order.input_vertex);
}

RepairedMesh weld_coincident_vertices(const Mesh& input) { return weld_coincident_vertices(Mesh(input)); }

std::size_t orient_consistently(Mesh& mesh) {
  std::vector<std::uint32_t> across;
  static_cast<void>(vertex_neighbours(mesh, vertex_triangles(mesh), nullptr, &across));
  return orient_consistently(mesh, across);
}

std::size_t orient_consistently(Mesh& mesh, std::span<const std::uint32_t> across) {
  const std::size_t count = mesh.triangle_count();
  constexpr std::uint32_t several = several_triangles;
  // Triangle t agrees with the triangle u across its edge k (a→b as
  // stored) unless u, as stored, runs a→b too.
  const auto agrees = [&](std::size_t t, int k, std::uint32_t u) {
    const Triangle& corners = mesh.triangles[t];
    return !runs_from_to(mesh.triangles[u], corners[k], corners[(k + 1) % 3]);
  };
  const bool consistent = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, count, 16384), true,
      [&](const auto& range, bool all) {
        for (std::size_t t = range.begin(); all && t != range.end(); ++t)
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = across[3 * t + k];
            all = all && (u >= several || agrees(t, k, u));
          }
        return all;
      },
      std::logical_and<>());
  // Per triangle: whether it turns relative to its piece's seed, and its
  // piece, numbered in the order of the pieces' smallest triangle (the
  // seed).
  std::vector<std::uint8_t> flip(count, 0);
  std::vector<std::uint32_t> piece, seed;
  if (consistent) {
    // Every manifold edge agrees already (nearly every scan): nothing turns
    // within a piece, and the pieces are the triangles joined across
    // manifold edges, in parallel.
    ConcurrentSets sets(count);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16384), [&](const auto& range) {
      for (std::size_t t = range.begin(); t != range.end(); ++t)
        for (int k = 0; k < 3; ++k)
          if (const std::uint32_t u = across[3 * t + k]; u < several && u > t) sets.unite(static_cast<std::uint32_t>(t), u);
    });
    sets.number(piece, none, [](std::uint32_t) { return true; }, &seed);
  } else {
    // Breadth first from each piece's first triangle, on one thread: each
    // triangle reached turns to agree with the one it was reached from.
    piece.assign(count, none);
    std::vector<std::uint32_t> queue;
    queue.reserve(count);
    for (std::size_t s = 0; s < count; ++s) {
      if (piece[s] != none) continue;
      const auto id = static_cast<std::uint32_t>(seed.size());
      seed.push_back(static_cast<std::uint32_t>(s));
      queue.assign(1, static_cast<std::uint32_t>(s));
      piece[s] = id;
      for (std::size_t i = 0; i < queue.size(); ++i) {
        const std::uint32_t t = queue[i];
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t u = across[3 * t + k];
          if (u >= several || piece[u] != none) continue;
          piece[u] = id;
          flip[u] = agrees(t, k, u) == flip[t];
          queue.push_back(u);
        }
      }
    }
  }
  // Each piece then faces outward: a closed one (no open-boundary edge) so
  // that its signed volume is positive, an open one as most of its
  // triangles did. Six times each triangle's signed volume about its
  // seed's first corner, in parallel; summed per piece in triangle order.
  std::vector<std::uint8_t> open(seed.size(), 0);
  const auto signed_volume = std::make_unique_for_overwrite<double[]>(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const std::uint32_t p = piece[t];
      for (int k = 0; k < 3; ++k)
        if (across[3 * t + k] == none) std::atomic_ref(open[p]).store(1, std::memory_order_relaxed);
      const Eigen::Vector3d base = mesh.positions[mesh.triangles[seed[p]][0]].cast<double>();
      const Triangle& corners = mesh.triangles[t];
      const auto at = [&](int k) { return Eigen::Vector3d(mesh.positions[corners[k]].cast<double>() - base); };
      signed_volume[t] = at(0).dot(at(1).cross(at(2)));
    }
  });
  std::vector<double> volume(seed.size(), 0.0);
  std::vector<std::size_t> turned(seed.size(), 0), size(seed.size(), 0);
  for (std::size_t t = 0; t < count; ++t) {
    volume[piece[t]] += flip[t] ? -signed_volume[t] : signed_volume[t];
    turned[piece[t]] += flip[t];
    ++size[piece[t]];
  }
  std::vector<std::uint8_t> turn_over(seed.size(), 0);
  std::size_t flipped = 0;
  for (std::size_t p = 0; p < seed.size(); ++p) {
    turn_over[p] = open[p] ? 2 * turned[p] > size[p] : volume[p] < 0;
    flipped += turn_over[p] ? size[p] - turned[p] : turned[p];
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t)
      if (flip[t] != turn_over[piece[t]]) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  });
  return flipped;
}

}  // namespace sherd
