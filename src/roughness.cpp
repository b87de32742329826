#include "sherd/roughness.h"

#include <Eigen/Cholesky>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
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

/// Calls visit(p, ball) for every vertex p (or every vertex of `centres`
/// when it is not empty), where `ball` is the list of
/// vertices of N_r(p): the vertices within `radius` of p connected to it
/// through mesh edges inside the ball (docs/method.md, stage 6) or, with `connected` false,
/// the whole Euclidean ball found from a uniform grid of cells one radius
/// wide (the ablation). Runs in parallel; `visit` must only write data of p.
template <class Visit>
void for_each_ball(std::span<const Vec3> positions, const Csr& neighbours, float radius, bool connected,
                   std::span<const std::uint32_t> centres, Visit&& visit) {
  const std::size_t n = positions.size();
  const std::size_t count = centres.empty() ? n : centres.size();
  const auto centre_at = [&](std::size_t i) { return centres.empty() ? i : std::size_t{centres[i]}; };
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
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const auto& range) {
      Scratch& s = scratch.local();
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const std::size_t p = centre_at(i);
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
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const auto& range) {
    std::vector<std::uint32_t>& ball = balls.local();
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::size_t p = centre_at(i);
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

/// x with m x = rhs, from m's Cholesky factor L (lower): exactly the
/// operations of Eigen 3.4's LLT::solve for a 5×5 matrix and two
/// right-hand sides on x86-64 without FMA (its blocked triangular solver,
/// panels of four rows and a dot product for the fifth), so the residuals
/// keep every bit they had; written out because the general solver spent
/// more in blocking and packing than in arithmetic (a fifth of this stage).
Eigen::Matrix<double, 5, 2> cholesky_solve(const Eigen::Matrix<double, 5, 5>& L, const Eigen::Matrix<double, 5, 2>& rhs) {
  Eigen::Matrix<double, 5, 2> x = rhs;
  for (int j = 0; j < 2; ++j) {
    // L y = rhs.
    for (int i = 0; i < 4; ++i) {
      x(i, j) *= 1.0 / L(i, i);
      for (int r = i + 1; r < 4; ++r) x(r, j) -= x(i, j) * L(r, i);
    }
    double dot = 0;
    for (int k = 0; k < 4; ++k) dot = L(4, k) * x(k, j) + dot;
    x(4, j) -= dot;
    x(4, j) *= 1.0 / L(4, 4);
    // Lᵀ x = y.
    for (int i = 4; i >= 1; --i) {
      double b = 0;
      for (int r = i + 1; r < 5; ++r) b += L(r, i) * x(r, j);
      x(i, j) = (x(i, j) - b) * (1.0 / L(i, i));
    }
    dot = 0;
    for (int k = 1; k < 5; ++k) dot = L(k, 0) * x(k, j) + dot;
    x(0, j) -= dot;
    x(0, j) *= 1.0 / L(0, 0);
  }
  return x;
}

/// The normal-fit residual of p's ball (see roughness.h): the mean squared
/// misfit of the tangential normal m = (n·t₁, n·t₂), in p's tangent frame,
/// fitted by least squares as c₀ + c₁x + c₂x² + c₃x³ + c₄y, where x runs
/// across the direction in which the normal bends most and y along it.
/// That direction comes from a first, affine fit of m over (u, v).
/// Offsets are in units of ℓ. A small ridge on every coefficient but c₀
/// keeps a ball of one or two vertices, or of collinear ones, solvable.
double normal_fit_residual(std::span<const Vec3> positions, std::span<const Vec3> normals, std::size_t p,
                           std::span<const std::uint32_t> ball, double unit) {
  const Vec3 axis = normals[p], t1 = axis.unitOrthogonal(), t2 = axis.cross(t1), centre = positions[p];
  const auto scale = static_cast<float>(unit);
  const double count = static_cast<double>(ball.size()), ridge = 1e-3 * count;
  // Affine fit from centred sums. (Plain sums: with Eigen's fixed-size rank
  // updates instead the roughness stage took 0.63 s at 1M vertices, with
  // these 0.42 s.) Per member (u, v, a, b): its tangential offset and normal, kept for the
  // second fit (one buffer per thread, grown only for a larger ball and written in place:
  // push_back's checks took 5 % of the stage).
  thread_local std::vector<std::array<double, 4>> members;
  if (members.size() < ball.size()) members.resize(ball.size());
  std::array<double, 4>* member = members.data();
  double su = 0, sv = 0, sa = 0, sb = 0, suu = 0, suv = 0, svv = 0, sua = 0, sub = 0, sva = 0, svb = 0;
  for (std::uint32_t q : ball) {
    const Vec3 offset = (positions[q] - centre) * scale;
    const double u = offset.dot(t1), v = offset.dot(t2), a = normals[q].dot(t1), b = normals[q].dot(t2);
    *member++ = {u, v, a, b};
    su += u, sv += v, sa += a, sb += b;
    suu += u * u, suv += u * v, svv += v * v, sua += u * a, sub += u * b, sva += v * a, svb += v * b;
  }
  const double cuu = suu - su * su / count + ridge, cuv = suv - su * sv / count, cvv = svv - sv * sv / count + ridge;
  const double cua = sua - su * sa / count, cub = sub - su * sb / count;
  const double cva = sva - sv * sa / count, cvb = svb - sv * sb / count;
  const double det = cuu * cvv - cuv * cuv;
  // Slopes: row (∂a/∂u, ∂b/∂u), row (∂a/∂v, ∂b/∂v).
  const double au = (cvv * cua - cuv * cva) / det, bu = (cvv * cub - cuv * cvb) / det;
  const double av = (cuu * cva - cuv * cua) / det, bv = (cuu * cvb - cuv * cub) / det;
  // Across: the unit direction d maximising ‖slopesᵀ d‖, the top
  // eigenvector of the 2×2 matrix slopes·slopesᵀ, in closed form.
  const double m00 = au * au + bu * bu, m01 = au * av + bu * bv, m11 = av * av + bv * bv;
  const double top = 0.5 * (m00 + m11) + std::hypot(0.5 * (m00 - m11), m01);
  Eigen::Vector2d across = top - m11 >= top - m00 ? Eigen::Vector2d(top - m11, m01) : Eigen::Vector2d(m01, top - m00);
  across = across.squaredNorm() > 0 ? across.normalized() : Eigen::Vector2d(1, 0);  // no bend: any direction
  const double cx = across.x(), cy = across.y();
  // The generalized-cylinder fit: basis (1, x, x², x³, y). Its Gram matrix
  // needs Σxᵏ (k ≤ 6), Σxᵏy (k ≤ 3) and Σy²; its moments Σxᵏm, Σym.
  std::array<double, 7> xk{};
  std::array<double, 4> xky{};
  double yy = 0, square = 0;
  std::array<Eigen::Vector2d, 5> moment;
  moment.fill(Eigen::Vector2d::Zero());
  for (const auto& [u, v, a, b] : std::span(members.data(), ball.size())) {
    const Eigen::Vector2d m(a, b);
    const double x = cx * u + cy * v, y = cx * v - cy * u;
    const double x2 = x * x, x3 = x2 * x;
    xk[0] += 1, xk[1] += x, xk[2] += x2, xk[3] += x3, xk[4] += x2 * x2, xk[5] += x2 * x3, xk[6] += x3 * x3;
    xky[0] += y, xky[1] += x * y, xky[2] += x2 * y, xky[3] += x3 * y;
    moment[0] += m, moment[1] += x * m, moment[2] += x2 * m, moment[3] += x3 * m;
    yy += y * y;
    moment[4] += y * m;
    square += m.squaredNorm();
  }
  Eigen::Matrix<double, 5, 5> gram;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) gram(i, k) = xk[i + k];
  for (int i = 0; i < 4; ++i) gram(i, 4) = gram(4, i) = xky[i];
  gram(4, 4) = yy;
  Eigen::Matrix<double, 5, 2> moments;
  for (int i = 0; i < 5; ++i) moments.row(i) = moment[i].transpose();
  Eigen::Matrix<double, 5, 5> regularised = gram;
  regularised.diagonal().tail<4>().array() += ridge;
  // Positive definite by the ridge.
  const Eigen::Matrix<double, 5, 2> fit = cholesky_solve(regularised.llt().matrixLLT(), moments);
  // Residual sum of squares, exact with the ridge too.
  const double squared_residuals =
      square - 2 * (fit.transpose() * moments).trace() + (fit.transpose() * gram * fit).trace();
  return std::max(0.0, squared_residuals) / count;
}

}  // namespace

std::vector<float> integrate_over_ball(std::span<const Vec3> positions, std::span<const float> energy,
                                       const Csr& neighbours, double mean_edge, const RoughnessParams& params,
                                       std::span<const Vec3> normals, std::vector<float>* fit_residual,
                                       std::span<const std::uint32_t> centres) {
  std::vector<float> integrated(positions.size(), 0.0f);
  if (fit_residual) fit_residual->assign(positions.size(), 0.0f);
  for_each_ball(positions, neighbours, static_cast<float>(params.ball_radius * mean_edge), params.connected_ball,
                centres, [&](std::size_t p, std::span<const std::uint32_t> ball) {
                  double sum = 0.0;
                  for (std::uint32_t q : ball) sum += energy[q];
                  integrated[p] = static_cast<float>(sum / static_cast<double>(ball.size()));
                  if (fit_residual)
                    (*fit_residual)[p] = static_cast<float>(normal_fit_residual(positions, normals, p, ball, 1.0 / mean_edge));
                });
  return integrated;
}

}  // namespace sherd
