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

/// The faces judged again at larger balls, on the sampled centres.
class LargerBalls {
 public:
  LargerBalls(const ScaleCheckInput& in, const RoughnessScaleParams& params)
      : in_(in), every_(std::max(1, params.sample_every)), size_(in.faces.count, 0) {
    for (std::int32_t f : in.faces.face_of_vertex)
      if (f >= 0) ++size_[f], ++labelled_;
    for (std::int32_t f = 0; f < in.faces.count; ++f) fracture_ += in.fracture[f] ? size_[f] : 0;
    // A threshold given by hand was chosen for the scale it was given at.
    if (params.max_factor <= 1 || in.threshold.fixed || in.faces.count == 0) return;
    for (int step = 1; 1 + 0.25 * step <= params.max_factor + 1e-9; ++step)
      ladder_.push_back(in.roughness.ball_radius * (1 + 0.25 * step));
  }
  /// Picks the ball centres; before the first turned_at.
  void sample() {
    centres_ = sample_centres(in_.faces, in_.interior, every_);
    sampled_.assign(in_.positions.size(), 0);
    for (std::uint32_t v : centres_) sampled_[v] = 1;
  }
  /// The radii to try, in steps of r/4 up to r·max_factor (empty: no check).
  [[nodiscard]] const std::vector<double>& ladder() const { return ladder_; }
  [[nodiscard]] double fracture_share() const { return share(fracture_); }

  struct Turned {
    double to_fracture = 0, to_original = 0;  ///< shares of the vertices
  };
  /// The shares of the vertices that a ball of `radius` turns to fracture
  /// and to original.
  [[nodiscard]] Turned turned_at(double radius) const {
    RoughnessParams larger = in_.roughness;
    larger.ball_radius = radius;
    std::vector<float> fit;
    std::vector<float> e_kr =
        integrate_over_ball(in_.positions, in_.bending, in_.neighbours, in_.mean_edge, larger, in_.normals,
                            larger.fit_residual ? &fit : nullptr, centres_);
    const std::vector<float>& judged = larger.fit_residual ? fit : e_kr;
    const FaceRoughness medians = face_roughness(in_.faces, sampled_, judged);
    const RoughThreshold threshold = choose_rough_threshold(medians.median, in_.threshold, medians.vertices);
    const std::vector<std::uint8_t> types =
        classify_faces(in_.faces, sampled_, rough_points(judged, threshold.value), in_.tau);
    std::size_t to_fracture = 0, to_original = 0;
    for (std::int32_t f = 0; f < in_.faces.count; ++f) {
      if (types[f] && !in_.fracture[f]) to_fracture += size_[f];
      if (!types[f] && in_.fracture[f]) to_original += size_[f];
    }
    return {share(to_fracture), share(to_original)};
  }

 private:
  [[nodiscard]] double share(std::size_t count) const {
    return labelled_ ? static_cast<double>(count) / static_cast<double>(labelled_) : 0.0;
  }
  const ScaleCheckInput& in_;
  int every_;
  std::vector<std::size_t> size_;
  std::size_t labelled_ = 0, fracture_ = 0;
  std::vector<double> ladder_;
  std::vector<std::uint32_t> centres_;
  std::vector<std::uint8_t> sampled_;
};

}  // namespace

RoughnessScale choose_roughness_scale(const ScaleCheckInput& in, const RoughnessScaleParams& params) {
  const double base = in.roughness.ball_radius;
  RoughnessScale chosen{base, 0.0, false};
  LargerBalls balls(in, params);
  const std::vector<double>& ladder = balls.ladder();
  if (ladder.empty()) return chosen;
  if (balls.fracture_share() >= params.found_fracture_share) {
    chosen.break_found = true;
    return chosen;
  }
  balls.sample();
  // The largest ball first: a break that reads smooth at every ball of the
  // ladder turns the most at the largest (measured: what a ball turns grows
  // with it), so most meshes need only that one. Then the smallest ball
  // that turns enough.
  const double largest = balls.turned_at(ladder.back()).to_fracture;
  if (largest < params.switch_share) return chosen;
  for (std::size_t k = 0; k + 1 < ladder.size(); ++k)
    if (const double share = balls.turned_at(ladder[k]).to_fracture; share >= params.switch_share)
      return {ladder[k], share, false};
  return {ladder.back(), largest, false};
}

TypesAtLargerBall types_at_larger_ball(const ScaleCheckInput& in, const RoughnessScaleParams& params) {
  RoughnessScaleParams converse = params;
  converse.sample_every = params.converse_sample_every;
  LargerBalls balls(in, converse);
  if (balls.ladder().empty()) return {};
  balls.sample();
  return {balls.ladder().back(), balls.turned_at(balls.ladder().back()).to_original};
}

}  // namespace sherd
