#include "sherd/faces.h"

#include <algorithm>
#include <limits>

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
  Csr csr;
  csr.offsets.assign(static_cast<std::size_t>(labels.count) + 1, 0);
  for (std::int32_t f : labels.face_of_vertex)
    if (f >= 0) ++csr.offsets[f + 1];
  for (std::int32_t f = 0; f < labels.count; ++f) csr.offsets[f + 1] += csr.offsets[f];
  csr.items.resize(csr.offsets.back());
  std::vector<std::uint32_t> cursor(csr.offsets.begin(), csr.offsets.end() - 1);
  for (std::uint32_t v = 0; v < labels.face_of_vertex.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0) csr.items[cursor[f]++] = v;
  return csr;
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

}  // namespace sherd
