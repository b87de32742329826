#include "sherd/seed_order.h"

#include "sherd/normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cstring>

namespace sherd {

std::vector<float> flatness(std::span<const Vec3> normals, const Csr& neighbours) {
  std::vector<float> result(normals.size(), 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, normals.size(), 2048), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      float worst = 0.0f;
      for (std::uint32_t u : neighbours[v]) worst = std::max(worst, angle_degrees(normals[v], normals[u]));
      result[v] = worst;
    }
  });
  return result;
}

std::vector<std::uint32_t> seed_order(std::span<const float> flatness, const Csr& neighbours) {
  // Flatness is non-negative, so its IEEE bits order like the value; a
  // 64-bit key (bits, index) sorts by value then index in one pass.
  std::vector<std::uint64_t> keys;
  keys.reserve(flatness.size());
  for (std::uint32_t v = 0; v < flatness.size(); ++v) {
    if (neighbours.degree(v) == 0) continue;
    std::uint32_t bits;
    std::memcpy(&bits, &flatness[v], sizeof bits);
    keys.push_back((std::uint64_t{bits} << 32) | v);
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> order(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = static_cast<std::uint32_t>(keys[i]);
  return order;
}

}  // namespace sherd
