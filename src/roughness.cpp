#include "sherd/roughness.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <limits>
#include <unordered_map>

namespace sherd {

std::vector<float> bending_energy(std::span<const Vec3> positions, std::span<const Vec3> normals,
                                  const Csr& neighbours, double mean_edge) {
  const auto scale = static_cast<float>(mean_edge * mean_edge);
  std::vector<float> energy(positions.size(), 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 2048), [&](const auto& range) {
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      const auto ring = neighbours[p];
      if (ring.empty()) continue;
      float sum = 0.0f;
      for (std::uint32_t q : ring) {
        const float distance2 = (positions[p] - positions[q]).squaredNorm();
        if (distance2 > 0) sum += (normals[p] - normals[q]).squaredNorm() / distance2;
      }
      energy[p] = scale * sum / static_cast<float>(ring.size());
    }
  });
  return energy;
}

namespace {

/// Calls visit(p, ball) for every vertex p, where `ball` is the list of
/// vertices of N_r(p): the vertices within `radius` of p connected to it
/// through mesh edges inside the ball (SPEC) or, with `connected` false,
/// the whole Euclidean ball found from a uniform grid of cells one radius
/// wide (the ablation). Runs in parallel; `visit` must only write data of p.
template <class Visit>
void for_each_ball(std::span<const Vec3> positions, const Csr& neighbours, float radius, bool connected,
                   Visit&& visit) {
  const std::size_t n = positions.size();
  const float radius2 = radius * radius;
  if (connected) {
    // Per thread: a visit stamp per vertex (no clearing between balls) and
    // the breadth-first queue, allocated once.
    struct Scratch {
      std::vector<std::uint32_t> stamp;
      std::vector<std::uint32_t> queue;
      std::uint32_t current = 0;
    };
    tbb::enumerable_thread_specific<Scratch> scratch([n] { return Scratch{std::vector<std::uint32_t>(n, 0), {}, 0}; });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
      Scratch& s = scratch.local();
      for (std::size_t p = range.begin(); p != range.end(); ++p) {
        const std::uint32_t mark = ++s.current;
        const Vec3 centre = positions[p];
        s.queue.assign(1, static_cast<std::uint32_t>(p));
        s.stamp[p] = mark;
        for (std::size_t head = 0; head < s.queue.size(); ++head)
          for (std::uint32_t u : neighbours[s.queue[head]]) {
            if (s.stamp[u] == mark) continue;
            s.stamp[u] = mark;
            if ((positions[u] - centre).squaredNorm() <= radius2) s.queue.push_back(u);
          }
        visit(p, std::span<const std::uint32_t>(s.queue));
      }
    });
    return;
  }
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
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> balls;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& range) {
    std::vector<std::uint32_t>& ball = balls.local();
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      ball.clear();
      const auto c = cell_of(positions[p]);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = cells.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
            if (it == cells.end()) continue;
            for (std::uint32_t q : it->second)
              if ((positions[q] - positions[p]).squaredNorm() <= radius2) ball.push_back(q);
          }
      visit(p, std::span<const std::uint32_t>(ball));
    }
  });
}

/// Sums over a ball for the affine fit of the tangential normal (a, b) as
/// functions of the tangential offset (u, v), all in p's tangent frame
/// (offsets in units of ℓ).
class TangentialFit {
 public:
  TangentialFit(const Vec3& normal, const Vec3& centre, double unit)
      : t1_(normal.unitOrthogonal()), t2_(normal.cross(t1_)), centre_(centre), unit_(static_cast<float>(unit)) {}

  void add(const Vec3& position, const Vec3& normal) {
    const Vec3 offset = (position - centre_) * unit_;
    const double u = offset.dot(t1_), v = offset.dot(t2_), a = normal.dot(t1_), b = normal.dot(t2_);
    n_ += 1, su_ += u, sv_ += v, sa_ += a, sb_ += b;
    suu_ += u * u, suv_ += u * v, svv_ += v * v;
    sua_ += u * a, sva_ += v * a, sub_ += u * b, svb_ += v * b;
    saa_ += a * a + b * b;
  }

  /// Mean squared residual of the least-squares fit. A small ridge on the
  /// slopes keeps a ball of one or two vertices, or of collinear ones,
  /// solvable.
  [[nodiscard]] double mean_squared_residual() const {
    if (n_ == 0) return 0;
    // Centred sums: the constant term of the fit absorbs the means.
    const double cuu = suu_ - su_ * su_ / n_, cuv = suv_ - su_ * sv_ / n_, cvv = svv_ - sv_ * sv_ / n_;
    const double cua = sua_ - su_ * sa_ / n_, cva = sva_ - sv_ * sa_ / n_;
    const double cub = sub_ - su_ * sb_ / n_, cvb = svb_ - sv_ * sb_ / n_;
    const double total = saa_ - (sa_ * sa_ + sb_ * sb_) / n_;
    const double ridge = 1e-3 * n_, ruu = cuu + ridge, rvv = cvv + ridge;
    const double det = ruu * rvv - cuv * cuv;
    // Slopes (pa, qa) of a and (pb, qb) of b; the residual sum of squares
    // is total − 2·cᵀs + cᵀCc for each, which is exact with the ridge too.
    const double pa = (rvv * cua - cuv * cva) / det, qa = (ruu * cva - cuv * cua) / det;
    const double pb = (rvv * cub - cuv * cvb) / det, qb = (ruu * cvb - cuv * cub) / det;
    const auto quadratic = [&](double p, double q) { return p * p * cuu + 2 * p * q * cuv + q * q * cvv; };
    const double rss = total - 2 * (pa * cua + qa * cva + pb * cub + qb * cvb) + quadratic(pa, qa) + quadratic(pb, qb);
    return std::max(0.0, rss) / n_;
  }

 private:
  Vec3 t1_, t2_, centre_;
  float unit_;
  double n_ = 0, su_ = 0, sv_ = 0, sa_ = 0, sb_ = 0, suu_ = 0, suv_ = 0, svv_ = 0;
  double sua_ = 0, sva_ = 0, sub_ = 0, svb_ = 0, saa_ = 0;
};

}  // namespace

std::vector<float> integrate_over_ball(std::span<const Vec3> positions, std::span<const float> energy,
                                       const Csr& neighbours, double mean_edge, const RoughnessParams& params,
                                       std::span<const Vec3> normals, std::vector<float>* fit_residual) {
  std::vector<float> integrated(positions.size(), 0.0f);
  if (fit_residual) fit_residual->assign(positions.size(), 0.0f);
  for_each_ball(positions, neighbours, static_cast<float>(params.ball_radius * mean_edge), params.connected_ball,
                [&](std::size_t p, std::span<const std::uint32_t> ball) {
                  double sum = 0.0;
                  for (std::uint32_t q : ball) sum += energy[q];
                  integrated[p] = static_cast<float>(sum / static_cast<double>(ball.size()));
                  if (!fit_residual) return;
                  TangentialFit fit(normals[p], positions[p], 1.0 / mean_edge);
                  for (std::uint32_t q : ball) fit.add(positions[q], normals[q]);
                  (*fit_residual)[p] = static_cast<float>(fit.mean_squared_residual());
                });
  return integrated;
}

}  // namespace sherd
