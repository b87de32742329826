// Meshes generated in the tests, whose faces are known exactly: a finely
// triangulated box, a thick cylindrical tube, a box with one rough side, a
// thin slab. Each builder welds its parametric patches by exact position.
#pragma once

#include "sherd/mesh.h"

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <tuple>

namespace sherd::test {

/// Accumulates parametric patches into one welded mesh, remembering which
/// patch (true face) each vertex came from first.
class MeshBuilder {
 public:
  /// Adds the grid (s, t) ∈ [0,1]², nu × nv cells, of `at(s, t)`; triangles
  /// are oriented along ∂s × ∂t. Returns the patch id.
  int add_patch(int nu, int nv, const std::function<Vec3(double, double)>& at) {
    const int patch = patches_++;
    std::vector<std::uint32_t> ids((nu + 1) * (nv + 1));
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) ids[j * (nu + 1) + i] = vertex(at(double(i) / nu, double(j) / nv), patch);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const std::uint32_t a = ids[j * (nu + 1) + i], b = ids[j * (nu + 1) + i + 1];
        const std::uint32_t c = ids[(j + 1) * (nu + 1) + i + 1], d = ids[(j + 1) * (nu + 1) + i];
        mesh_.triangles.push_back({a, b, c});
        mesh_.triangles.push_back({a, c, d});
      }
    return patch;
  }
  Mesh& mesh() { return mesh_; }
  /// Patch of every vertex (the first patch that created it).
  const std::vector<int>& patch_of_vertex() const { return patch_; }

 private:
  std::uint32_t vertex(const Vec3& p, int patch) {
    const auto key = std::make_tuple(std::lround(p.x() * 1e5), std::lround(p.y() * 1e5), std::lround(p.z() * 1e5));
    auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(mesh_.positions.size()));
    if (inserted) {
      mesh_.positions.push_back(p);
      patch_.push_back(patch);
    }
    return it->second;
  }
  Mesh mesh_;
  std::vector<int> patch_;
  std::map<std::tuple<long, long, long>, std::uint32_t> index_;
  int patches_ = 0;
};

/// Closed box [0,a]×[0,b]×[0,c] with grid spacing about h; patches 0..5 are
/// −z, +z, −y, +y, −x, +x. `displace(patch, p)` may move a vertex.
inline MeshBuilder box(double a, double b, double c, double h,
                       const std::function<Vec3(int, const Vec3&)>& displace = nullptr) {
  MeshBuilder builder;
  const int na = int(std::lround(a / h)), nb = int(std::lround(b / h)), nc = int(std::lround(c / h));
  const auto patch = [&](int nu, int nv, Vec3 o, Vec3 u, Vec3 v) {
    builder.add_patch(nu, nv, [=](double s, double t) { return Vec3(o + float(s) * u + float(t) * v); });
  };
  const Vec3 X(float(a), 0, 0), Y(0, float(b), 0), Z(0, 0, float(c)), O = Vec3::Zero();
  patch(nb, na, O, Y, X);      // −z
  patch(na, nb, Z, X, Y);      // +z
  patch(na, nc, O, X, Z);      // −y
  patch(nc, na, Y, Z, X);      // +y
  patch(nc, nb, O, Z, Y);      // −x
  patch(nb, nc, X, Y, Z);      // +x
  if (displace) {
    auto& m = builder.mesh();
    for (std::size_t v = 0; v < m.positions.size(); ++v) m.positions[v] = displace(builder.patch_of_vertex()[v], m.positions[v]);
  }
  return builder;
}

/// Box whose +z side (patch 1) is a rough break: its interior vertices move
/// along z by a sum of random waves 3 to 8 h long plus per-vertex noise,
/// with heights up to about ± `amplitude`·h, fading out towards the rim.
/// With `relief` > 0, the waves, heights and fade are in multiples of
/// `relief` instead of h: the same break sampled at any spacing h.
inline MeshBuilder box_with_rough_top(double a, double b, double c, double h, double amplitude,
                                      unsigned seed = 7, double relief = 0) {
  const double unit_length = relief > 0 ? relief : h;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  struct Wave { double kx, ky, phase; };
  std::vector<Wave> waves;
  for (int i = 0; i < 12; ++i) {
    const double length = unit_length * (3 + 5 * unit(random)), direction = 2 * std::numbers::pi * unit(random);
    const double k = 2 * std::numbers::pi / length;
    waves.push_back({k * std::cos(direction), k * std::sin(direction), 2 * std::numbers::pi * unit(random)});
  }
  return box(a, b, c, h, [&](int patch, const Vec3& p) {
    const double x = p.x(), y = p.y();
    const double rim = std::min({x, a - x, y, b - y});
    if (patch != 1 || rim < 1e-6) return p;
    double height = 0.6 * (unit(random) - 0.5);
    for (const Wave& w : waves) height += std::sin(w.kx * p.x() + w.ky * p.y() + w.phase) / 3;
    const double fade = std::min(1.0, rim / (3 * unit_length));
    return Vec3(p + Vec3(0, 0, float(amplitude * unit_length * fade * height)));
  });
}

/// Thick tube: outer wall radius R (patch 0), inner wall radius r (patch 1),
/// top ring (2), bottom ring (3); height H; about `segments` around.
inline MeshBuilder tube(double R, double r, double H, int segments) {
  MeshBuilder builder;
  const double h = 2 * std::numbers::pi * R / segments;
  const int rows = int(std::lround(H / h)), rings = std::max(2, int(std::lround((R - r) / h)));
  const auto ring_point = [](double radius, double angle, double z) {
    return Vec3(float(radius * std::cos(angle)), float(radius * std::sin(angle)), float(z));
  };
  constexpr double turn = 2 * std::numbers::pi;
  builder.add_patch(segments, rows, [&](double s, double t) { return ring_point(R, s * turn, t * H); });
  builder.add_patch(rows, segments, [&](double s, double t) { return ring_point(r, t * turn, s * H); });
  builder.add_patch(rings, segments, [&](double s, double t) { return ring_point(r + s * (R - r), t * turn, H); });
  builder.add_patch(segments, rings, [&](double s, double t) { return ring_point(r + t * (R - r), s * turn, 0); });
  return builder;
}

}  // namespace sherd::test
