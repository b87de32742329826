#include "sherd/roughness.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <limits>
#include <unordered_map>

namespace sherd {

std::vector<float> bending_energy(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                  const Csr& neighbours, double mean_edge, std::span<const std::int32_t> face) {
  const auto scale = static_cast<float>(mean_edge * mean_edge);
  std::vector<float> energy(positions.size(), 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 2048), [&](const auto& range) {
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      const auto ring = neighbours[p];
      if (ring.empty()) continue;
      float sum = 0.0f;
      std::size_t k = 0;
      for (std::uint32_t q : ring) {
        if (!face.empty() && face[q] != face[p]) continue;
        ++k;
        const float distance2 = (positions[p] - positions[q]).squaredNorm();
        if (distance2 > 0) sum += (normals[p] - normals[q]).squaredNorm() / distance2;
      }
      energy[p] = k ? scale * sum / static_cast<float>(k) : 0.0f;
    }
  });
  return energy;
}

namespace {

/// Mean of `energy` over the whole Euclidean ball around every vertex, from
/// a uniform grid of cells one radius wide (the ablation of the connected
/// ball), optionally only over vertices of p's own face.
std::vector<float> integrate_over_euclidean_ball(std::span<const Vec3> positions, std::span<const float> energy,
                                                 float radius, std::span<const std::int32_t> face) {
  const std::size_t n = positions.size();
  Vec3 low = Vec3::Constant(std::numeric_limits<float>::max());
  for (const Vec3& p : positions) low = low.cwiseMin(p);
  const auto cell_of = [&](const Vec3& p) {
    const Vec3 c = (p - low) / radius;
    return std::array<std::int64_t, 3>{std::int64_t(c.x()), std::int64_t(c.y()), std::int64_t(c.z())};
  };
  const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x) << 42) ^ (std::uint64_t(y) << 21) ^ std::uint64_t(z);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t v = 0; v < n; ++v) {
    const auto c = cell_of(positions[v]);
    cells[key(c[0], c[1], c[2])].push_back(v);
  }
  const float radius2 = radius * radius;
  std::vector<float> integrated(n, 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      const auto c = cell_of(positions[p]);
      double sum = 0;
      std::size_t count = 0;
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = cells.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
            if (it == cells.end()) continue;
            for (std::uint32_t q : it->second)
              if ((face.empty() || face[q] == face[p]) && (positions[q] - positions[p]).squaredNorm() <= radius2)
                sum += energy[q], ++count;
          }
      integrated[p] = static_cast<float>(sum / static_cast<double>(count));
    }
  });
  return integrated;
}

}  // namespace

std::vector<float> integrate_over_ball(std::span<const Vec3> positions, std::span<const float> energy,
                                       const Csr& neighbours, double mean_edge, const RoughnessParams& params,
                                       std::span<const std::int32_t> face) {
  if (!params.connected_ball)
    return integrate_over_euclidean_ball(positions, energy, static_cast<float>(params.ball_radius * mean_edge), face);
  const std::size_t n = positions.size();
  const auto radius2 = static_cast<float>(params.ball_radius * params.ball_radius * mean_edge * mean_edge);
  // Per thread: a visit stamp per vertex (no clearing between balls) and
  // the breadth-first queue, allocated once.
  struct Scratch {
    std::vector<std::uint32_t> stamp;
    std::vector<std::uint32_t> queue;
    std::uint32_t current = 0;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([n] { return Scratch{std::vector<std::uint32_t>(n, 0), {}, 0}; });
  std::vector<float> integrated(n, 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
    Scratch& s = scratch.local();
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      const std::uint32_t mark = ++s.current;
      const Vec3 centre = positions[p];
      s.queue.assign(1, static_cast<std::uint32_t>(p));
      s.stamp[p] = mark;
      double sum = 0.0;
      for (std::size_t head = 0; head < s.queue.size(); ++head) {
        const std::uint32_t v = s.queue[head];
        sum += energy[v];
        for (std::uint32_t u : neighbours[v]) {
          if (s.stamp[u] == mark) continue;
          s.stamp[u] = mark;
          if (!face.empty() && face[u] != face[p]) continue;
          if ((positions[u] - centre).squaredNorm() <= radius2) s.queue.push_back(u);
        }
      }
      integrated[p] = static_cast<float>(sum / static_cast<double>(s.queue.size()));
    }
  });
  return integrated;
}

}  // namespace sherd
