#include "sherd/face_types.h"

#include <algorithm>

namespace sherd {

std::vector<std::uint8_t> rough_points(std::span<const float> roughness, double threshold) {
  std::vector<std::uint8_t> rough(roughness.size());
  for (std::size_t v = 0; v < roughness.size(); ++v) rough[v] = roughness[v] > threshold;
  return rough;
}

FaceRoughness face_roughness(const FaceLabels& labels, const Csr& neighbours, std::span<const float> roughness,
                             const FaceTypeParams& params) {
  const auto distance = seam_distance(labels, neighbours, params.seam_rings);
  const Csr members = face_vertices(labels);
  FaceRoughness result{std::vector<float>(labels.count), std::vector<float>(labels.count)};
  std::vector<float> sample;
  for (std::int32_t f = 0; f < labels.count; ++f) {
    sample.clear();
    for (std::uint32_t v : members[f])
      if (distance[v] >= params.seam_rings) sample.push_back(roughness[v]);
    if (sample.empty())
      for (std::uint32_t v : members[f]) sample.push_back(roughness[v]);
    std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
    result.median[f] = sample[sample.size() / 2];
    result.vertices[f] = static_cast<float>(members.degree(f));
  }
  return result;
}

std::vector<std::uint8_t> classify_faces(const FaceLabels& labels, const Csr& neighbours,
                                         std::span<const std::uint8_t> rough, const FaceTypeParams& params) {
  const auto distance = seam_distance(labels, neighbours, params.seam_rings);
  struct Tally {
    std::size_t rough = 0, total = 0, interior_rough = 0, interior = 0;
  };
  std::vector<Tally> tally(labels.count);
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v) {
    const std::int32_t f = labels.face_of_vertex[v];
    if (f < 0) continue;
    tally[f].total += 1;
    tally[f].rough += rough[v];
    if (distance[v] >= params.seam_rings) {
      tally[f].interior += 1;
      tally[f].interior_rough += rough[v];
    }
  }
  std::vector<std::uint8_t> fracture(labels.count);
  for (std::int32_t f = 0; f < labels.count; ++f) {
    const Tally& t = tally[f];
    const double share = t.interior ? static_cast<double>(t.interior_rough) / static_cast<double>(t.interior)
                                    : static_cast<double>(t.rough) / static_cast<double>(std::max<std::size_t>(t.total, 1));
    fracture[f] = share > params.tau;
  }
  return fracture;
}

}  // namespace sherd
