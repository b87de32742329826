#include "sherd/smoothing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sherd {

std::vector<Vec3> laplace_smooth(std::span<const Vec3> positions, const Csr& neighbours,
                                 std::span<const std::uint8_t> boundary_edge, const SmoothingParams& params) {
  const std::size_t n = positions.size();
  // A vertex with a boundary edge averages along its boundary edges only.
  std::vector<std::uint8_t> on_boundary(n, 0);
  if (!boundary_edge.empty())
    for (std::size_t v = 0; v < n; ++v)
      for (std::uint32_t k = neighbours.offsets[v]; k < neighbours.offsets[v + 1]; ++k) on_boundary[v] |= boundary_edge[k];
  std::vector<Vec3> current(positions.begin(), positions.end());
  std::vector<Vec3> next(n);
  for (int iteration = 0; iteration < params.iterations; ++iteration) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
      for (std::size_t v = range.begin(); v != range.end(); ++v) {
        Vec3 sum = Vec3::Zero();
        int count = 0;
        for (std::uint32_t k = neighbours.offsets[v]; k < neighbours.offsets[v + 1]; ++k) {
          if (on_boundary[v] && !boundary_edge[k]) continue;
          sum += current[neighbours.items[k]];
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
