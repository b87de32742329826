#include "sherd/smoothing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sherd {

std::vector<Vec3> laplace_smooth(std::span<const Vec3> positions, const Csr& neighbours,
                                 std::span<const std::uint8_t> is_boundary, const SmoothingParams& params) {
  const std::size_t n = positions.size();
  std::vector<Vec3> current(positions.begin(), positions.end());
  std::vector<Vec3> next(n);
  for (int iteration = 0; iteration < params.iterations; ++iteration) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
      for (std::size_t v = range.begin(); v != range.end(); ++v) {
        Vec3 sum = Vec3::Zero();
        int count = 0;
        for (std::uint32_t u : neighbours[v]) {
          if (is_boundary[v] && !is_boundary[u]) continue;
          sum += current[u];
          ++count;
        }
        next[v] = count ? Vec3(sum / static_cast<float>(count)) : current[v];
      }
    });
    current.swap(next);
  }
  return current;
}

}  // namespace sherd
