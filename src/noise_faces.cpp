#include "sherd/noise_faces.h"

#include "sherd/normals.h"

#include <limits>

namespace sherd {
namespace {

/// Labels every connected group of the remaining noise faces as one face
/// (the id of the group's first face).
void join_isolated_noise_groups(FaceLabels& labels, const Csr& neighbours, const Csr& members,
                                std::span<const std::uint8_t> is_noise) {
  std::vector<std::uint32_t> stack;
  std::vector<std::uint8_t> visited(labels.count, 0);
  for (std::int32_t start = 0; start < labels.count; ++start) {
    if (!is_noise[start] || visited[start]) continue;
    visited[start] = 1;
    stack.assign(1, static_cast<std::uint32_t>(start));
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      for (std::uint32_t v : members[f]) {
        labels.face_of_vertex[v] = start;
        for (std::uint32_t u : neighbours[v]) {
          const std::int32_t g = labels.face_of_vertex[u];
          if (g >= 0 && is_noise[g] && !visited[g]) {
            visited[g] = 1;
            stack.push_back(static_cast<std::uint32_t>(g));
          }
        }
      }
    }
  }
}

}  // namespace

std::size_t merge_noise_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                              const NoiseFaceParams& params) {
  const Csr members = face_vertices(labels);
  std::vector<Vec3> normal_sum(labels.count, Vec3::Zero());
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v)
    if (labels.face_of_vertex[v] >= 0) normal_sum[labels.face_of_vertex[v]] += vertex_normals[v];

  // target[f]: the face f now belongs to; real faces point to themselves.
  std::vector<std::int32_t> target(labels.count);
  std::vector<std::uint8_t> is_noise(labels.count);
  for (std::int32_t f = 0; f < labels.count; ++f) {
    target[f] = f;
    is_noise[f] = members.degree(f) < static_cast<std::uint32_t>(params.min_vertices);
  }
  std::size_t merged = 0;
  // Rounds: each unresolved noise face joins the best real face it touches,
  // judged on the state at the start of the round, so the result does not
  // depend on the order inside a round.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::pair<std::int32_t, std::int32_t>> joins;
    for (std::int32_t f = 0; f < labels.count; ++f) {
      if (!is_noise[f] || target[f] != f) continue;
      const Vec3 own = normal_sum[f].normalized();
      std::int32_t best = -1;
      float best_angle = std::numeric_limits<float>::max();
      for (std::uint32_t v : members[f])
        for (std::uint32_t u : neighbours[v]) {
          const std::int32_t g0 = labels.face_of_vertex[u];
          if (g0 < 0) continue;
          const std::int32_t g = target[g0];
          if (g == f || is_noise[g]) continue;
          const float angle = angle_degrees(own, normal_sum[g].normalized());
          if (angle < best_angle || (angle == best_angle && g < best)) {
            best_angle = angle;
            best = g;
          }
        }
      if (best >= 0) joins.emplace_back(f, best);
    }
    for (auto [f, g] : joins) {
      target[f] = g;
      normal_sum[g] += normal_sum[f];
      ++merged;
      changed = true;
    }
    // A merged noise face now counts as part of its real face for its
    // neighbours in the next round.
    for (auto [f, g] : joins) is_noise[f] = 0;
  }
  for (std::int32_t& f : labels.face_of_vertex)
    if (f >= 0) f = target[f];
  std::vector<std::uint8_t> still_noise(labels.count, 0);
  bool any = false;
  for (std::int32_t f = 0; f < labels.count; ++f)
    if (is_noise[f] && target[f] == f) still_noise[f] = any = true;
  if (any) join_isolated_noise_groups(labels, neighbours, members, still_noise);
  compact_labels(labels);
  return merged;
}

}  // namespace sherd
