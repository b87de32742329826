#include "sherd/rough_threshold.h"

#include "sherd/errors.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sherd {

RoughThreshold choose_rough_threshold(std::span<const float> roughness, const RoughThresholdParams& params,
                                      std::span<const float> weights) {
  if (params.fixed) {
    if (!(*params.fixed > 0)) throw InvalidParams("the roughness threshold must be positive");
    return {*params.fixed, false, 0, 0};
  }
  constexpr int bins = 256;
  const double low = std::log10(params.log_floor);
  double high = low;
  for (float e : roughness) high = std::max(high, std::log10(std::max<double>(e, params.log_floor)));
  RoughThreshold result{params.minimum, true, params.minimum, 0};
  if (roughness.empty() || high <= low) return result;

  std::array<double, bins> histogram{};
  const double width = (high - low) / bins;
  for (std::size_t i = 0; i < roughness.size(); ++i) {
    const double x = std::log10(std::max<double>(roughness[i], params.log_floor));
    histogram[std::min(bins - 1, static_cast<int>((x - low) / width))] += weights.empty() ? 1.0 : weights[i];
  }
  double total = 0, total_moment = 0, total_square = 0;
  for (int i = 0; i < bins; ++i) {
    const double x = low + (i + 0.5) * width;
    total += histogram[i];
    total_moment += histogram[i] * x;
    total_square += histogram[i] * x * x;
  }
  const double mean = total_moment / total;
  const double variance = total_square / total - mean * mean;
  double weight = 0, moment = 0, best = -1;
  int best_bin = 0;
  for (int i = 0; i < bins - 1; ++i) {
    weight += histogram[i];
    moment += histogram[i] * (low + (i + 0.5) * width);
    if (weight == 0 || weight == total) continue;
    const double between = std::pow(mean * weight - moment, 2) / (weight * (total - weight));
    if (between > best) {
      best = between;
      best_bin = i;
    }
  }
  result.otsu = std::pow(10.0, low + (best_bin + 1) * width);
  result.separability = variance > 0 && best > 0 ? best / variance : 0;
  result.value = std::clamp(result.otsu, params.minimum, params.maximum);
  result.weak = result.value == result.otsu && result.separability < weak_separability;
  return result;
}

}  // namespace sherd
