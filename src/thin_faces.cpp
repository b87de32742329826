#include "sherd/thin_faces.h"

#include "sherd/normals.h"

#include <limits>

namespace sherd {

namespace {

/// Per face: whether it reaches `width` rings from its seam.
std::vector<std::uint8_t> wide_faces(const FaceLabels& labels, const Csr& neighbours, int width) {
  const auto distance = seam_distance(labels, neighbours, width);
  std::vector<std::uint8_t> wide(labels.count, 0);
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (labels.face_of_vertex[v] >= 0 && distance[v] >= width) wide[labels.face_of_vertex[v]] = 1;
  return wide;
}

/// Dissolves the faces not in `keeps` (see dissolve_thin_faces); returns
/// how many, or 0 without change when none or all would go.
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

}  // namespace

std::size_t dissolve_thin_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                const ThinFaceParams& params) {
  if (params.min_width <= 0 || labels.count == 0) return 0;
  return dissolve_faces(labels, vertex_normals, neighbours, wide_faces(labels, neighbours, params.min_width));
}

std::size_t dissolve_edge_strips(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                                 std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                 const ThinFaceParams& params) {
  if (params.edge_strip_width <= 0 || labels.count == 0) return 0;
  // The share each side must have of a strip's seam; 0.2–0.4 score alike
  // on the benchmark, 0 also dissolves strips that only touch a corner.
  constexpr double side_share = 0.4;
  const std::vector<std::uint8_t> wide = wide_faces(labels, neighbours, params.edge_strip_width);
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

}  // namespace sherd
