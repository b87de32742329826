#include "sherd/roughness.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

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

std::vector<float> integrate_over_ball(std::span<const Vec3> positions, std::span<const float> energy,
                                       const Csr& neighbours, double mean_edge, const RoughnessParams& params,
                                       std::span<const std::int32_t> face) {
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
