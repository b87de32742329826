#include "sherd/thin_faces.h"

#include "sherd/normals.h"

#include <limits>

namespace sherd {

std::size_t dissolve_thin_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                const ThinFaceParams& params) {
  if (params.min_width <= 0 || labels.count == 0) return 0;
  const auto distance = seam_distance(labels, neighbours, params.min_width);
  std::vector<std::uint8_t> keeps(labels.count, 0);
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (labels.face_of_vertex[v] >= 0 && distance[v] >= params.min_width) keeps[labels.face_of_vertex[v]] = 1;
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

}  // namespace sherd
