// Writes a fragment-like mesh of about N vertices for the speed benchmark: a
// closed box (four sharp-creased original sides and a bottom) whose top is a
// rough break (random waves plus noise), with vertices and triangles in a
// random order, as scans arrive. Usage: sherd_bench_fragment N OUT.ply
#include "sherd/io/write_mesh.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>

namespace {

using sherd::Mesh;
using sherd::Vec3;

/// Box of cells na × nb × nc (unit cells), its surface triangulated and welded.
Mesh box_surface(int na, int nb, int nc, std::mt19937_64& random) {
  Mesh mesh;
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  index.reserve(std::size_t(2) * (na * nb + nb * nc + na * nc) + 16);
  const auto vertex = [&](int i, int j, int k) {
    const std::uint64_t key = (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
    auto [it, inserted] = index.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
    if (inserted) mesh.positions.emplace_back(float(i), float(j), float(k));
    return it->second;
  };
  // A side: origin o, steps u (nu cells) and v (nv cells), oriented u × v.
  const auto side = [&](std::array<int, 3> o, std::array<int, 3> u, int nu, std::array<int, 3> v, int nv) {
    const auto at = [&](int s, int t) {
      return vertex(o[0] + s * u[0] + t * v[0], o[1] + s * u[1] + t * v[1], o[2] + s * u[2] + t * v[2]);
    };
    for (int t = 0; t < nv; ++t)
      for (int s = 0; s < nu; ++s) {
        const auto a = at(s, t), b = at(s + 1, t), c = at(s + 1, t + 1), d = at(s, t + 1);
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      }
  };
  side({0, 0, 0}, {0, 1, 0}, nb, {1, 0, 0}, na);
  side({0, 0, nc}, {1, 0, 0}, na, {0, 1, 0}, nb);
  side({0, 0, 0}, {1, 0, 0}, na, {0, 0, 1}, nc);
  side({0, nb, 0}, {0, 0, 1}, nc, {1, 0, 0}, na);
  side({0, 0, 0}, {0, 0, 1}, nc, {0, 1, 0}, nb);
  side({na, 0, 0}, {0, 1, 0}, nb, {0, 0, 1}, nc);
  // The top is a break: waves 4 to 12 cells long, heights about ±1.5 cells.
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::array<double, 3>> waves;
  for (int w = 0; w < 16; ++w) {
    const double k = 2 * std::numbers::pi / (4 + 8 * unit(random)), d = 2 * std::numbers::pi * unit(random);
    waves.push_back({k * std::cos(d), k * std::sin(d), 2 * std::numbers::pi * unit(random)});
  }
  for (Vec3& p : mesh.positions) {
    const double rim = std::min({double(p.x()), na - double(p.x()), double(p.y()), nb - double(p.y())});
    if (p.z() < static_cast<float>(nc) || rim <= 0) continue;
    double h = 0.5 * (unit(random) - 0.5);
    for (const auto& w : waves) h += 0.4 * std::sin(w[0] * p.x() + w[1] * p.y() + w[2]);
    p.z() += float(h * std::min(1.0, rim / 3));
  }
  return mesh;
}

/// Renumbers vertices and reorders triangles at random.
void shuffle(Mesh& mesh, std::mt19937_64& random) {
  std::vector<std::uint32_t> order(mesh.vertex_count());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), random);
  std::vector<Vec3> positions(mesh.vertex_count());
  for (std::size_t i = 0; i < order.size(); ++i) positions[order[i]] = mesh.positions[i];
  mesh.positions.swap(positions);
  for (auto& t : mesh.triangles)
    for (auto& c : t) c = order[c];
  std::shuffle(mesh.triangles.begin(), mesh.triangles.end(), random);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    fmt::print(stderr, "usage: {} VERTICES OUT.ply\n", argv[0]);
    return 2;
  }
  const double vertices = std::stod(argv[1]);
  // Proportions 4 : 3 : 1.2; surface cells = 2(12 + 3.6 + 4.8) s² ≈ vertices.
  const double s = std::sqrt(vertices / (2 * (12 + 3.6 + 4.8)));
  std::mt19937_64 random(1);
  Mesh mesh = box_surface(int(4 * s), int(3 * s), int(1.2 * s), random);
  shuffle(mesh, random);
  sherd::write_ply(argv[2], mesh, {});
  fmt::print("{}: {} vertices, {} triangles\n", argv[2], mesh.vertex_count(), mesh.triangle_count());
  return 0;
}
