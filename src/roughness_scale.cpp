#include "sherd/roughness_scale.h"

#include <algorithm>

namespace sherd {
namespace {

/// Every `every`-th interior vertex of each face, and each face's first
/// vertex when it has no interior one, so that every face has a sample.
std::vector<std::uint32_t> sample_centres(const FaceLabels& faces, std::span<const std::uint8_t> interior, int every) {
  const Csr members = face_vertices(faces);
  std::vector<std::uint32_t> centres;
  for (std::int32_t f = 0; f < faces.count; ++f) {
    const auto row = members[f];
    if (row.empty()) continue;
    int seen = 0;
    for (std::uint32_t v : row)
      if (interior[v] && seen++ % every == 0) centres.push_back(v);
    if (seen == 0) centres.push_back(row.front());
  }
  std::sort(centres.begin(), centres.end());  // Morton order: neighbouring balls share cache lines
  return centres;
}

}  // namespace

RoughnessScale choose_roughness_scale(const ScaleCheckInput& in, const RoughnessScaleParams& params) {
  const double base = in.roughness.ball_radius;
  RoughnessScale chosen{base, 0.0};
  // A threshold given by hand was chosen for the scale it was given at.
  if (params.max_factor <= 1 || in.threshold.fixed || in.faces.count == 0) return chosen;
  std::vector<std::size_t> size(in.faces.count, 0);
  std::size_t labelled = 0;
  for (std::int32_t f : in.faces.face_of_vertex)
    if (f >= 0) ++size[f], ++labelled;
  std::size_t fracture = 0;
  for (std::int32_t f = 0; f < in.faces.count; ++f) fracture += in.fracture[f] ? size[f] : 0;
  if (static_cast<double>(fracture) >= params.found_fracture_share * static_cast<double>(labelled)) return chosen;
  const std::vector<std::uint32_t> centres = sample_centres(in.faces, in.interior, std::max(1, params.sample_every));
  std::vector<std::uint8_t> sampled(in.positions.size(), 0);
  for (std::uint32_t v : centres) sampled[v] = 1;
  // Share of the vertices that a ball of `radius` turns to fracture.
  const auto turned_at = [&](double radius) {
    RoughnessParams larger = in.roughness;
    larger.ball_radius = radius;
    std::vector<float> fit;
    std::vector<float> e_kr = integrate_over_ball(in.positions, in.bending, in.neighbours, in.mean_edge, larger, in.normals,
                                                  larger.fit_residual ? &fit : nullptr, centres);
    const std::vector<float>& judged = larger.fit_residual ? fit : e_kr;
    const FaceRoughness medians = face_roughness(in.faces, sampled, judged);
    const RoughThreshold threshold = choose_rough_threshold(medians.median, in.threshold, medians.vertices);
    const std::vector<std::uint8_t> types =
        classify_faces(in.faces, sampled, rough_points(judged, threshold.value), in.tau);
    std::size_t turned = 0;
    for (std::int32_t f = 0; f < in.faces.count; ++f)
      if (types[f] && !in.fracture[f]) turned += size[f];
    return labelled ? static_cast<double>(turned) / static_cast<double>(labelled) : 0.0;
  };
  // The largest ball first: a break that reads smooth at every ball of the
  // ladder turns the most at the largest (measured: what a ball turns grows
  // with it), so most meshes need only that one. Then the smallest ball
  // that turns enough.
  std::vector<double> ladder;
  for (int step = 1; 1 + 0.25 * step <= params.max_factor + 1e-9; ++step) ladder.push_back(base * (1 + 0.25 * step));
  if (ladder.empty()) return chosen;
  const double largest = turned_at(ladder.back());
  if (largest < params.switch_share) return chosen;
  for (std::size_t k = 0; k + 1 < ladder.size(); ++k)
    if (const double share = turned_at(ladder[k]); share >= params.switch_share) return {ladder[k], share};
  return {ladder.back(), largest};
}

}  // namespace sherd
