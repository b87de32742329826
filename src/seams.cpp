#include "sherd/seams.h"

#include "sherd/normals.h"

#include <algorithm>
#include <unordered_map>

namespace sherd {

namespace {

/// Step 1: dissolves the edge strips; returns how many.
std::size_t dissolve_edge_strips(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                                 std::span<const Vec3> vertex_normals, const Csr& neighbours, int strip_width) {
  if (strip_width <= 0 || labels.count == 0) return 0;
  // The share each side must have of a strip's seam; 0.2–0.4 score alike
  // on the benchmark, 0 also dissolves strips that only touch a corner.
  constexpr double side_share = 0.4;
  const std::vector<std::uint8_t> wide = wide_faces(labels, neighbours, strip_width);
  // Per narrow face: its vertices that touch a wide original face, and a
  // wide fracture face.
  std::vector<std::uint32_t> to_original(labels.count, 0), to_fracture(labels.count, 0);
  for (std::uint32_t v = 0; v < labels.face_of_vertex.size(); ++v) {
    const std::int32_t f = labels.face_of_vertex[v];
    if (f < 0 || wide[f]) continue;
    bool original = false, broken = false;
    for (std::uint32_t u : neighbours[v])
      if (const std::int32_t g = labels.face_of_vertex[u]; g >= 0 && g != f && wide[g])
        (fracture[g] ? broken : original) = true;
    to_original[f] += original, to_fracture[f] += broken;
  }
  std::vector<std::uint8_t> keeps = wide;
  for (std::int32_t f = 0; f < labels.count; ++f) {
    const double touching = to_original[f] + to_fracture[f];
    keeps[f] = keeps[f] || touching == 0 || to_original[f] < side_share * touching ||
               to_fracture[f] < side_share * touching;
  }
  const FaceLabels before = labels;
  const std::size_t dissolved = dissolve_faces(labels, vertex_normals, neighbours, keeps);
  if (dissolved == 0) return 0;
  // Every face left is a kept one, renumbered: carry its type over.
  std::vector<std::uint8_t> kept_type(labels.count, 0);
  for (std::size_t v = 0; v < before.face_of_vertex.size(); ++v)
    if (const std::int32_t old = before.face_of_vertex[v]; old >= 0 && keeps[old])
      kept_type[labels.face_of_vertex[v]] = fracture[old];
  fracture = std::move(kept_type);
  return dissolved;
}

/// Step 2: moves the seam rings; returns how many vertices changed face.
std::size_t move_seam_rings(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                            std::span<const Vec3> vertex_normals, const Csr& neighbours, int rings) {
  if (rings < 0 || labels.count < 2) return 0;
  constexpr std::uint8_t nearest_band = 2, farthest_band = 4, unreached = 255;
  const std::size_t n = labels.face_of_vertex.size();
  std::vector<std::int32_t>& face = labels.face_of_vertex;
  const auto other_type = [&](std::int32_t f, std::int32_t g) { return g >= 0 && g != f && fracture[g] != fracture[f]; };

  // Rings from the original–fracture seams inside each face, each vertex
  // carrying the face across the seam it was reached from.
  std::vector<std::uint8_t> depth(n, unreached);
  std::vector<std::int32_t> across(n, -1);
  std::vector<std::uint32_t> frontier, next;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (face[v] < 0) continue;
    for (std::uint32_t u : neighbours[v])
      if (other_type(face[v], face[u])) {
        depth[v] = 0, across[v] = face[u];
        frontier.push_back(v);
        break;
      }
  }
  if (frontier.empty()) return 0;
  std::vector<std::vector<std::uint32_t>> ring_members{frontier};
  for (std::uint8_t d = 1; d <= farthest_band && !frontier.empty(); ++d) {
    next.clear();
    for (std::uint32_t v : frontier)
      for (std::uint32_t u : neighbours[v])
        if (depth[u] == unreached && face[u] == face[v]) depth[u] = d, across[u] = across[v], next.push_back(u);
    frontier.swap(next);
    ring_members.push_back(frontier);
  }

  // Band normal per (face, face across).
  const auto key = [](std::int32_t f, std::int32_t g) {
    return (std::uint64_t(std::uint32_t(f)) << 32) | std::uint32_t(g);
  };
  std::unordered_map<std::uint64_t, Vec3> band;
  for (std::uint8_t d = nearest_band; d <= farthest_band && d < ring_members.size(); ++d)
    for (std::uint32_t v : ring_members[d]) {
      auto [it, inserted] = band.try_emplace(key(face[v], across[v]), Vec3::Zero());
      it->second += vertex_normals[v];
    }

  // Ring by ring: a vertex goes across when the far band fits its normal
  // better, and only next to a vertex already on that side.
  std::vector<std::pair<std::uint32_t, std::int32_t>> moves, ring_moves;
  for (int d = 0; d <= rings && d < static_cast<int>(ring_members.size()); ++d) {
    ring_moves.clear();
    for (std::uint32_t v : ring_members[d]) {
      const std::int32_t f = face[v], g = across[v];
      const auto own = band.find(key(f, g)), other = band.find(key(g, f));
      if (own == band.end() || other == band.end()) continue;
      bool touches = false;
      for (std::uint32_t u : neighbours[v]) touches = touches || face[u] == g;
      if (touches && angle_degrees(vertex_normals[v], other->second.normalized()) <
                         angle_degrees(vertex_normals[v], own->second.normalized()))
        ring_moves.emplace_back(v, f);
    }
    for (auto& [v, from] : ring_moves) {
      face[v] = across[v];
      moves.emplace_back(v, from);
    }
  }
  // Undo a move that left a vertex with no neighbour on its new side; then,
  // while a face the moves touched is no longer one region, undo every
  // move into or out of it (with all undone the faces are as merging left
  // them).
  std::erase_if(moves, [&](const auto& move) {
    auto [v, from] = move;
    for (std::uint32_t u : neighbours[v])
      if (face[u] == face[v]) return false;
    face[v] = from;
    return true;
  });
  std::vector<std::uint8_t> touched(labels.count, 0);
  while (!moves.empty()) {
    std::fill(touched.begin(), touched.end(), 0);
    for (auto [v, from] : moves) touched[from] = touched[face[v]] = 1;
    const std::vector<std::uint8_t> split = split_faces(labels, neighbours, touched);
    const std::size_t before = moves.size();
    std::erase_if(moves, [&](const auto& move) {
      auto [v, from] = move;
      if (!split[from] && !split[face[v]]) return false;
      face[v] = from;
      return true;
    });
    if (moves.size() == before) break;
  }
  if (moves.empty()) return 0;

  // Faces emptied by the moves go; types follow the renumbering.
  compact_labels(labels, fracture);
  return moves.size();
}

}  // namespace

SeamCounts place_seams(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                       std::span<const Vec3> vertex_normals, const Csr& neighbours, const SeamParams& params) {
  SeamCounts counts;
  counts.strips_dissolved = dissolve_edge_strips(labels, fracture, vertex_normals, neighbours, params.strip_width);
  counts.vertices_moved = move_seam_rings(labels, fracture, vertex_normals, neighbours, params.rings);
  return counts;
}

}  // namespace sherd
