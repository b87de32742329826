#include "sherd/edge_lines.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <tuple>

namespace sherd {
namespace {

struct BoundaryEdge {
  std::uint64_t pair;  ///< (face_a << 32) | face_b
  std::uint32_t v, u;  ///< v < u
  bool operator<(const BoundaryEdge& o) const { return std::tie(pair, v, u) < std::tie(o.pair, o.v, o.u); }
};

/// Whether the triangles around v carry at most one face (−1 aside): then
/// no edge at v separates two faces and v is no junction. True of all but
/// the few vertices along the seams, which is what makes the scan-level
/// stage cheap.
bool inside_one_face(std::span<const std::uint32_t> around, std::span<const std::int32_t> triangle_face) {
  std::int32_t first = -1;
  for (std::uint32_t t : around) {
    const std::int32_t f = triangle_face[t];
    if (f < 0 || f == first) continue;
    if (first >= 0) return false;
    first = f;
  }
  return true;
}

/// Mesh edges whose incident triangles carry exactly two faces, sorted.
/// Vertices are independent: blocks of them run in parallel, each into a
/// list of its own, joined in order.
std::vector<BoundaryEdge> boundary_edges(const Mesh& mesh, const Csr& triangles_of_vertex,
                                         std::span<const std::int32_t> triangle_face) {
  constexpr std::size_t block = 16384;
  const std::size_t n = mesh.vertex_count(), blocks = (n + block - 1) / block;
  std::vector<std::vector<BoundaryEdge>> found(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& range) {
    std::vector<std::pair<std::uint32_t, std::int32_t>> around;  // (other corner, face)
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      std::vector<BoundaryEdge>& edges = found[b];
      for (auto v = static_cast<std::uint32_t>(b * block); v < std::min(n, (b + 1) * block); ++v) {
        if (inside_one_face(triangles_of_vertex[v], triangle_face)) continue;
        around.clear();
        for (std::uint32_t t : triangles_of_vertex[v])
          for (std::uint32_t u : mesh.triangles[t])
            if (u > v) around.emplace_back(u, triangle_face[t]);
        std::sort(around.begin(), around.end());
        for (std::size_t i = 0; i < around.size();) {
          std::size_t j = i;
          std::int32_t first = -1, second = -1;
          bool more = false;
          for (; j < around.size() && around[j].first == around[i].first; ++j) {
            const std::int32_t f = around[j].second;
            if (f < 0 || f == first || f == second) continue;
            if (first < 0) first = f;
            else if (second < 0) second = f;
            else more = true;
          }
          if (second >= 0 && !more) {
            const auto [a, c] = std::minmax(first, second);
            edges.push_back({(std::uint64_t(a) << 32) | std::uint32_t(c), v, around[i].first});
          }
          i = j;
        }
      }
    }
  });
  std::vector<BoundaryEdge> edges;
  for (const auto& part : found) edges.insert(edges.end(), part.begin(), part.end());
  std::sort(edges.begin(), edges.end());
  return edges;
}

/// 1 where triangles of three or more faces meet.
std::vector<std::uint8_t> junctions(const Mesh& mesh, const Csr& triangles_of_vertex,
                                    std::span<const std::int32_t> triangle_face) {
  std::vector<std::uint8_t> junction(mesh.vertex_count(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.vertex_count(), 16384), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      std::int32_t first = -1, second = -1;
      for (std::uint32_t t : triangles_of_vertex[v]) {
        const std::int32_t f = triangle_face[t];
        if (f < 0 || f == first || f == second) continue;
        if (first < 0) first = f;
        else if (second < 0) second = f;
        else {
          junction[v] = 1;
          break;
        }
      }
    }
  });
  return junction;
}

bool adjacent(const Csr& neighbours, std::uint32_t a, std::uint32_t b) {
  const auto row = neighbours[a];
  return std::binary_search(row.begin(), row.end(), b);
}

/// Cuts every tooth a→b→c of the line whose ends share a mesh edge, then
/// measures it.
void straighten(EdgeLine& line, const Mesh& mesh, const Csr& neighbours) {
  auto& v = line.vertices;
  std::vector<std::uint32_t> kept;
  kept.reserve(v.size());
  for (std::uint32_t w : v) {
    while (kept.size() >= 2 && adjacent(neighbours, kept[kept.size() - 2], w) && kept[kept.size() - 2] != w)
      kept.pop_back();
    kept.push_back(w);
  }
  v.swap(kept);
  line.length = 0;
  for (std::size_t i = 1; i < v.size(); ++i) line.length += (mesh.positions[v[i]] - mesh.positions[v[i - 1]]).norm();
}

LineKind kind_of(bool fracture_a, bool fracture_b) {
  if (fracture_a != fracture_b) return LineKind::outline;
  return fracture_a ? LineKind::fracture_ridge : LineKind::crease;
}

}  // namespace

std::string_view to_string(LineKind kind) {
  switch (kind) {
    case LineKind::outline: return "outline";
    case LineKind::fracture_ridge: return "fracture_ridge";
    case LineKind::crease: return "crease";
  }
  return "crease";
}

std::vector<std::int32_t> triangle_faces(std::span<const Triangle> triangles, const FaceLabels& labels) {
  std::vector<std::int32_t> face(triangles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const std::int32_t a = labels.face_of_vertex[triangles[t][0]];
      const std::int32_t b = labels.face_of_vertex[triangles[t][1]];
      const std::int32_t c = labels.face_of_vertex[triangles[t][2]];
      if (a == b || a == c) face[t] = a;
      else if (b == c) face[t] = b;
      else face[t] = std::min({a, b, c});
    }
  });
  return face;
}

std::vector<EdgeLine> edge_lines(const Mesh& mesh, const Csr& neighbours, const Csr& triangles_of_vertex,
                                 std::span<const std::int32_t> triangle_face,
                                 std::span<const std::uint8_t> fracture, double min_length) {
  const auto edges = boundary_edges(mesh, triangles_of_vertex, triangle_face);
  const auto junction = junctions(mesh, triangles_of_vertex, triangle_face);
  std::vector<EdgeLine> lines;
  // Per face pair: incidence lists of its edges at each vertex, then walks
  // from every end or junction, then the closed loops that remain.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> incidence;  // (vertex, edge index)
  std::vector<std::uint8_t> used;
  for (std::size_t first = 0; first < edges.size();) {
    std::size_t last = first;
    while (last < edges.size() && edges[last].pair == edges[first].pair) ++last;
    const auto group = std::span(edges).subspan(first, last - first);
    incidence.clear();
    for (std::uint32_t e = 0; e < group.size(); ++e) {
      incidence.emplace_back(group[e].v, e);
      incidence.emplace_back(group[e].u, e);
    }
    std::sort(incidence.begin(), incidence.end());
    const auto incident = [&](std::uint32_t v) {
      auto lo = std::lower_bound(incidence.begin(), incidence.end(), std::pair{v, 0u});
      auto hi = std::lower_bound(lo, incidence.end(), std::pair{v + 1, 0u});
      return std::span(lo, hi);
    };
    const auto is_stop = [&](std::uint32_t v) { return junction[v] || incident(v).size() != 2; };
    used.assign(group.size(), 0);
    const auto a = static_cast<std::int32_t>(group[0].pair >> 32);
    const auto b = static_cast<std::int32_t>(group[0].pair & 0xffffffffu);
    const auto walk = [&](std::uint32_t start, std::uint32_t edge) {
      EdgeLine line{a, b, kind_of(fracture[a], fracture[b]), false, 0, {start}};
      std::uint32_t v = start;
      for (;;) {
        used[edge] = 1;
        const std::uint32_t next = group[edge].v == v ? group[edge].u : group[edge].v;
        line.vertices.push_back(next);
        v = next;
        if (v == start) {
          line.closed = true;
          break;
        }
        if (is_stop(v)) break;
        const auto around = incident(v);
        const auto it = std::find_if(around.begin(), around.end(), [&](const auto& p) { return !used[p.second]; });
        if (it == around.end()) break;
        edge = it->second;
      }
      // One edge between two junctions is a junction smeared over two
      // vertices (typical at a box corner), not a line.
      if (line.vertices.size() == 2 && junction[line.vertices[0]] && junction[line.vertices[1]]) return;
      straighten(line, mesh, neighbours);
      if (line.length >= min_length) lines.push_back(std::move(line));
    };
    for (std::size_t i = 0; i < incidence.size(); ++i) {
      const auto [v, e] = incidence[i];
      if (!used[e] && is_stop(v)) walk(v, e);
    }
    for (std::size_t i = 0; i < incidence.size(); ++i) {
      const auto [v, e] = incidence[i];
      if (!used[e]) walk(v, e);
    }
    first = last;
  }
  return lines;
}

}  // namespace sherd
