#include "sherd/faces.h"

#include "sherd/normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <utility>

namespace sherd {

namespace {

/// compact_labels's renumbering: new id per old id, −1 for an empty face.
std::vector<std::int32_t> renumber_faces(FaceLabels& labels) {
  std::int32_t largest = -1;
  for (std::int32_t f : labels.face_of_vertex) largest = std::max(largest, f);
  std::vector<std::int32_t> renumber(static_cast<std::size_t>(largest + 1), -1);
  std::int32_t next = 0;
  for (std::int32_t& f : labels.face_of_vertex) {
    if (f < 0) continue;
    if (renumber[f] < 0) renumber[f] = next++;
    f = renumber[f];
  }
  labels.count = next;
  return renumber;
}

}  // namespace

void compact_labels(FaceLabels& labels) { renumber_faces(labels); }

void compact_labels(FaceLabels& labels, std::vector<std::uint8_t>& per_face) {
  const std::vector<std::int32_t> renumber = renumber_faces(labels);
  std::vector<std::uint8_t> kept(static_cast<std::size_t>(labels.count), 0);
  for (std::size_t old = 0; old < renumber.size() && old < per_face.size(); ++old)
    if (renumber[old] >= 0) kept[renumber[old]] = per_face[old];
  per_face = std::move(kept);
}

Csr face_vertices(const FaceLabels& labels) {
  return group_into_rows(std::span<const std::int32_t>(labels.face_of_vertex), static_cast<std::size_t>(labels.count));
}

std::vector<Vec3> face_normals(const FaceLabels& labels, std::span<const Vec3> vertex_normals) {
  std::vector<Vec3> sums(static_cast<std::size_t>(labels.count), Vec3::Zero());
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0) sums[f] += vertex_normals[v];
  for (Vec3& s : sums) s.normalize();
  return sums;
}

std::vector<std::uint8_t> seam_distance(const FaceLabels& labels, const Csr& neighbours, int cap) {
  const std::size_t n = labels.face_of_vertex.size();
  const auto limit = static_cast<std::uint8_t>(std::clamp(cap, 0, 255));
  std::vector<std::uint8_t> distance(n, limit);
  std::vector<std::uint32_t> front, next;
  for (std::uint32_t v = 0; v < n; ++v)
    for (std::uint32_t u : neighbours[v])
      if (labels.face_of_vertex[u] != labels.face_of_vertex[v]) {
        distance[v] = 0;
        front.push_back(v);
        break;
      }
  // Breadth first from the seam, staying inside each vertex's own face.
  for (std::uint8_t ring = 1; ring < limit && !front.empty(); ++ring) {
    next.clear();
    for (std::uint32_t v : front)
      for (std::uint32_t u : neighbours[v])
        if (distance[u] > ring && labels.face_of_vertex[u] == labels.face_of_vertex[v]) {
          distance[u] = ring;
          next.push_back(u);
        }
    front.swap(next);
  }
  return distance;
}

std::vector<std::uint8_t> split_faces(const FaceLabels& labels, const Csr& neighbours,
                                      std::span<const std::uint8_t> only) {
  const std::vector<std::int32_t>& face = labels.face_of_vertex;
  std::vector<std::uint8_t> regions(static_cast<std::size_t>(labels.count), 0);  // 0, 1, 2 = two or more
  std::vector<std::uint8_t> seen(face.size(), 0);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t v = 0; v < face.size(); ++v) {
    const std::int32_t f = face[v];
    if (f < 0 || seen[v] || regions[f] == 2 || (!only.empty() && !only[f])) continue;
    if (++regions[f] == 2) continue;  // a second region: split, no need to walk on
    seen[v] = 1;
    stack.assign(1, v);
    while (!stack.empty()) {
      const std::uint32_t w = stack.back();
      stack.pop_back();
      for (std::uint32_t u : neighbours[w])
        if (!seen[u] && face[u] == f) seen[u] = 1, stack.push_back(u);
    }
  }
  for (std::uint8_t& r : regions) r = r == 2;
  return regions;
}

std::vector<std::uint8_t> wide_faces(const FaceLabels& labels, const Csr& neighbours, int width) {
  const auto distance = seam_distance(labels, neighbours, width);
  std::vector<std::uint8_t> wide(labels.count, 0);
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (labels.face_of_vertex[v] >= 0 && distance[v] >= width) wide[labels.face_of_vertex[v]] = 1;
  return wide;
}

std::size_t dissolve_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                           std::span<const std::uint8_t> keeps) {
  std::size_t dissolved = 0;
  for (auto k : keeps) dissolved += !k;
  if (dissolved == 0 || dissolved == static_cast<std::size_t>(labels.count)) return 0;

  const std::vector<Vec3> normal = face_normals(labels, vertex_normals);
  constexpr std::int32_t free = -2;  // a vertex of a dissolved face, not yet reassigned
  std::vector<std::uint32_t> pending;
  for (std::uint32_t v = 0; v < labels.face_of_vertex.size(); ++v) {
    std::int32_t& f = labels.face_of_vertex[v];
    if (f >= 0 && !keeps[f]) {
      f = free;
      pending.push_back(v);
    }
  }
  // Rounds: every free vertex touching assigned ones takes the best of their
  // faces, judged on the state at the start of the round (order-free).
  std::vector<std::pair<std::uint32_t, std::int32_t>> taken;
  while (!pending.empty()) {
    taken.clear();
    std::vector<std::uint32_t> still;
    for (std::uint32_t v : pending) {
      std::int32_t best = -1;
      float best_angle = std::numeric_limits<float>::max();
      for (std::uint32_t u : neighbours[v]) {
        const std::int32_t g = labels.face_of_vertex[u];
        if (g < 0) continue;
        const float angle = angle_degrees(vertex_normals[v], normal[g]);
        if (angle < best_angle || (angle == best_angle && g < best)) best_angle = angle, best = g;
      }
      if (best >= 0) taken.emplace_back(v, best);
      else still.push_back(v);
    }
    if (taken.empty()) break;  // free vertices cut off from every kept face
    for (auto [v, g] : taken) labels.face_of_vertex[v] = g;
    pending.swap(still);
  }
  // A component made only of thin faces keeps one face of its own.
  std::int32_t next = labels.count;
  for (std::uint32_t v : pending) {
    if (labels.face_of_vertex[v] != free) continue;
    std::vector<std::uint32_t> stack{v};
    labels.face_of_vertex[v] = next;
    while (!stack.empty()) {
      const std::uint32_t w = stack.back();
      stack.pop_back();
      for (std::uint32_t u : neighbours[w])
        if (labels.face_of_vertex[u] == free) labels.face_of_vertex[u] = next, stack.push_back(u);
    }
    ++next;
  }
  compact_labels(labels);
  return dissolved;
}

std::size_t vote_seams(FaceLabels& labels, const Csr& neighbours, int passes) {
  std::vector<std::int32_t>& face = labels.face_of_vertex;
  const auto n = static_cast<std::uint32_t>(face.size());
  std::vector<std::int32_t> wanted(n);       // per vertex: the face its vote gives
  std::vector<std::uint8_t> votes(n), moves(n);
  const auto each_vertex = [n](auto&& body) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(0, n, 4096), std::size_t{0},
        [&](const auto& range, std::size_t count) {
          for (std::uint32_t v = range.begin(); v != range.end(); ++v) count += body(v);
          return count;
        },
        std::plus<>());
  };
  std::size_t changed = 0;
  for (int pass = 0; pass < passes; ++pass) {
    // The vote: the face more than half of v's labelled neighbours are in.
    const std::size_t candidates = each_vertex([&](std::uint32_t v) {
      wanted[v] = face[v];
      votes[v] = 0;
      if (face[v] < 0) return false;
      std::uint32_t labelled = 0;
      bool seam = false;
      for (std::uint32_t u : neighbours[v]) labelled += face[u] >= 0, seam = seam || (face[u] >= 0 && face[u] != face[v]);
      if (!seam) return false;
      for (std::uint32_t u : neighbours[v]) {
        if (face[u] < 0 || face[u] == face[v]) continue;
        std::uint32_t count = 0;
        for (std::uint32_t w : neighbours[v]) count += face[w] == face[u];
        if (2 * count > labelled) {
          wanted[v] = face[u];
          votes[v] = static_cast<std::uint8_t>(std::min<std::uint32_t>(count * 255 / labelled, 255));
          return true;
        }
      }
      return false;
    });
    if (candidates == 0) break;
    // Two neighbours that would trade places (a zigzag seen from both
    // sides) would only swap the zigzag: the clearer vote moves, and on a
    // tie the move into the face of lower id, so that along a zigzag all the
    // moves that stay go one way. Every decision reads the votes alone: the
    // result does not depend on the order or the number of threads.
    const std::size_t moved = each_vertex([&](std::uint32_t v) {
      moves[v] = 0;
      if (wanted[v] == face[v]) return false;
      for (std::uint32_t u : neighbours[v])
        if (wanted[u] == face[v] && face[u] == wanted[v] &&
            std::pair{votes[u], -wanted[u]} > std::pair{votes[v], -wanted[v]})
          return false;
      moves[v] = 1;
      return true;
    });
    if (moved == 0) break;
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 4096), [&](const auto& range) {
      for (std::uint32_t v = range.begin(); v != range.end(); ++v)
        if (moves[v]) face[v] = wanted[v];
    });
    changed += moved;
  }
  return changed;
}

}  // namespace sherd
