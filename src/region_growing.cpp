#include "sherd/region_growing.h"

#include "sherd/normals.h"

namespace sherd {

FaceLabels grow_regions(std::span<const Vec3> normals, const Csr& neighbours,
                        std::span<const std::uint32_t> seeds, const RegionGrowingParams& params) {
  const std::size_t n = normals.size();
  FaceLabels labels{std::vector<std::int32_t>(n, -1), 0};
  const auto omega = static_cast<float>(params.omega);
  const auto beta = static_cast<float>(params.beta);
  // One queue for all faces: each face's breadth-first front is a suffix of it.
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  for (std::uint32_t seed : seeds) {
    if (labels.face_of_vertex[seed] >= 0) continue;
    const std::int32_t face = labels.count++;
    labels.face_of_vertex[seed] = face;
    Vec3 normal_sum = normals[seed];
    queue.clear();
    queue.push_back(seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t vi = queue[head];
      const Vec3 ni = normals[vi];
      for (std::uint32_t vj : neighbours[vi]) {
        if (labels.face_of_vertex[vj] >= 0) continue;
        const auto ring = neighbours[vj];
        float theta = 0.0f;
        for (std::uint32_t vr : ring) theta += angle_degrees(ni, normals[vr]);
        theta /= static_cast<float>(ring.size());
        const float face_angle = angle_degrees(normals[vj], normal_sum.normalized());
        if (omega * theta + (1.0f - omega) * face_angle < beta) {
          labels.face_of_vertex[vj] = face;
          normal_sum += normals[vj];
          queue.push_back(vj);
        }
      }
    }
  }
  return labels;
}

}  // namespace sherd
