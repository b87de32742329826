#include "sherd/face_types.h"

#include <algorithm>

namespace sherd {

std::vector<std::uint8_t> face_interior(const FaceLabels& labels, const Csr& neighbours, int seam_rings) {
  const auto distance = seam_distance(labels, neighbours, seam_rings);
  std::vector<std::uint8_t> depth(labels.count, 0);
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0) depth[f] = std::max(depth[f], distance[v]);
  std::vector<std::uint8_t> interior(distance.size(), 0);
  for (std::size_t v = 0; v < distance.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0) interior[v] = distance[v] >= depth[f];
  return interior;
}

std::vector<std::uint8_t> rough_points(std::span<const float> roughness, double threshold) {
  std::vector<std::uint8_t> rough(roughness.size());
  for (std::size_t v = 0; v < roughness.size(); ++v) rough[v] = roughness[v] > threshold;
  return rough;
}

FaceRoughness face_roughness(const FaceLabels& labels, std::span<const std::uint8_t> interior,
                             std::span<const float> roughness) {
  const Csr members = face_vertices(labels);
  FaceRoughness result{std::vector<float>(labels.count), std::vector<float>(labels.count)};
  std::vector<float> sample;
  for (std::int32_t f = 0; f < labels.count; ++f) {
    sample.clear();
    for (std::uint32_t v : members[f])
      if (interior[v]) sample.push_back(roughness[v]);
    std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
    result.median[f] = sample[sample.size() / 2];
    result.vertices[f] = static_cast<float>(members.degree(f));
  }
  return result;
}

std::vector<std::uint8_t> classify_faces(const FaceLabels& labels, std::span<const std::uint8_t> interior,
                                         std::span<const std::uint8_t> rough, double tau) {
  std::vector<std::size_t> counted(labels.count, 0), rough_counted(labels.count, 0);
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v) {
    const std::int32_t f = labels.face_of_vertex[v];
    if (f < 0 || !interior[v]) continue;
    counted[f] += 1;
    rough_counted[f] += rough[v];
  }
  std::vector<std::uint8_t> fracture(labels.count);
  for (std::int32_t f = 0; f < labels.count; ++f)
    fracture[f] = counted[f] && static_cast<double>(rough_counted[f]) > tau * static_cast<double>(counted[f]);
  return fracture;
}

std::vector<std::uint8_t> classify_faces(const FaceLabels& labels, const Csr& neighbours,
                                         std::span<const std::uint8_t> rough, const FaceTypeParams& params) {
  return classify_faces(labels, face_interior(labels, neighbours, params.seam_rings), rough, params.tau);
}

}  // namespace sherd
