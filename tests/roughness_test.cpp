// Stage 6, roughness: the bending energy on shapes whose normal field is
// known in closed form, and the connected ball on grids and a thin slab.
#include "sherd/roughness.h"

#include "grids.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sherd {
namespace {

TEST(Roughness, BendingEnergyOfAPlaneIsZero) {
  const auto g = test::grid(6, 5, 0.2);
  const auto e = bending_energy(g.mesh.positions, g.normals(), g.neighbours, 0.2);
  ASSERT_EQ(e.size(), g.size());
  for (float x : e) EXPECT_EQ(x, 0.0f);
}

TEST(Roughness, BendingEnergyOfASphereIsEdgeOverRadiusSquared) {
  // Box vertices pushed onto the sphere of radius R = 2, normals p/R: then
  // n_p − n_q = (p − q)/R, so every term ‖n_p − n_q‖²/‖p − q‖² is 1/R² and
  // e_k·ℓ² = (ℓ/R)² at every vertex, whatever its ring.
  const float R = 2;
  auto builder =
      test::box(2, 2, 2, 0.1, [&](int, const Vec3& p) { return Vec3(R * (p - Vec3::Ones()).normalized()); });
  const Mesh& m = builder.mesh();
  const Csr n = vertex_neighbours(m);
  std::vector<Vec3> normals;
  for (const Vec3& p : m.positions) normals.push_back(p / R);
  const double l = mean_edge_length(m, n);
  const auto e = bending_energy(m.positions, normals, n, l);
  const double expected = (l / R) * (l / R);
  for (std::size_t v = 0; v < e.size(); ++v) EXPECT_NEAR(e[v], expected, 1e-4 * expected) << "vertex " << v;
}

TEST(Roughness, BallMeanOfAConstantIsTheConstant) {
  auto builder = test::box(1, 1, 1, 0.1);
  const Mesh& m = builder.mesh();
  const Csr n = vertex_neighbours(m);
  const std::vector<float> energy(m.vertex_count(), 0.37f);
  const auto out = integrate_over_ball(m.positions, energy, n, mean_edge_length(m, n), {.ball_radius = 3.0});
  for (float x : out) EXPECT_NEAR(x, 0.37f, 1e-6f);
}

TEST(Roughness, BallHoldsTheVerticesWithinTheRadius) {
  // Flat grid, ℓ passed as 1, radius 1.5: the ball of an interior vertex is
  // itself and its 8 grid neighbours at distance 1 and √2 (2 > 1.5 is out),
  // all connected. Energy 1 at (5,5) only: the 9 vertices whose ball holds
  // (5,5) — those within 1.5 of it, all interior — get 1/9, the rest 0.
  const auto g = test::grid(10, 10);
  std::vector<float> energy(g.size(), 0.0f);
  energy[g.at(5, 5)] = 1;
  const auto out = integrate_over_ball(g.mesh.positions, energy, g.neighbours, 1.0, {.ball_radius = 1.5});
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    const bool near = std::abs(g.col(v) - 5) <= 1 && std::abs(g.row(v) - 5) <= 1;
    EXPECT_FLOAT_EQ(out[v], near ? 1.0f / 9 : 0.0f) << "vertex " << v;
  }
}

TEST(Roughness, ConnectedBallDoesNotCrossAThinSlab) {
  // Closed slab 2×2×0.1, spacing 0.05 (thickness 2 spacings, ℓ ≈ 0.057),
  // ball radius 4ℓ ≈ 0.23, well over the thickness. Energy 1 on the top
  // side (z = 0.1), 0 elsewhere. From a top vertex more than r + 0.05 from
  // the rim, every path to the bottom leaves the ball through the rim, so
  // its connected ball is all top: exactly 1; a bottom one likewise 0.
  // A Euclidean ball would reach straight through: the vertex 0.1 below is
  // inside it, and the mean would be about 1/2.
  auto builder = test::box(2, 2, 0.1, 0.05);
  const Mesh& m = builder.mesh();
  const Csr n = vertex_neighbours(m);
  const double l = mean_edge_length(m, n), r = 4 * l;
  ASSERT_GT(r, 2 * 0.1);
  std::vector<float> energy(m.vertex_count());
  for (std::size_t v = 0; v < m.vertex_count(); ++v) energy[v] = m.positions[v].z() > 0.075f ? 1.0f : 0.0f;
  const auto out = integrate_over_ball(m.positions, energy, n, l, {.ball_radius = 4.0});
  std::size_t top = 0, bottom = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3& p = m.positions[v];
    const double rim = std::min({p.x(), 2 - p.x(), p.y(), 2 - p.y()});
    if (rim <= r + 0.05) continue;
    if (p.z() > 0.075f) {
      ++top;
      EXPECT_EQ(out[v], 1.0f) << "top vertex " << v;
    } else {
      ++bottom;
      EXPECT_EQ(out[v], 0.0f) << "bottom vertex " << v;
    }
  }
  // The Euclidean ball of the top centre holds bottom vertices.
  const Vec3 centre(1, 1, 0.1f);
  std::size_t euclidean = 0, below = 0;
  for (const Vec3& q : m.positions)
    if ((q - centre).norm() <= r) ++euclidean, below += q.z() < 0.025f;
  EXPECT_GT(below, euclidean / 3);
  EXPECT_GT(top, 500u);
  EXPECT_GT(bottom, 500u);
}

/// The normal-fit residual alone (integrate_over_ball's second output).
std::vector<float> fit_residual(std::span<const Vec3> positions, std::span<const Vec3> normals, const Csr& neighbours,
                                double mean_edge, const RoughnessParams& params = {}) {
  std::vector<float> residual;
  (void)integrate_over_ball(positions, std::vector<float>(positions.size(), 0.0f), neighbours, mean_edge, params,
                            normals, &residual);
  return residual;
}

/// Box vertices pushed onto the sphere of radius R around its centre, with
/// the exact normals (p − c)/R.
struct Sphere {
  Mesh mesh;
  Csr neighbours;
  std::vector<Vec3> normals;
  double mean_edge = 0;
};
Sphere sphere(float radius, double spacing) {
  auto builder = test::box(2, 2, 2, spacing,
                           [&](int, const Vec3& p) { return Vec3(radius * (p - Vec3::Ones()).normalized()); });
  Sphere s{builder.mesh(), {}, {}, 0};
  s.neighbours = vertex_neighbours(s.mesh);
  for (const Vec3& p : s.mesh.positions) s.normals.push_back(p / radius);
  s.mean_edge = mean_edge_length(s.mesh, s.neighbours);
  return s;
}

TEST(Roughness, FitResidualOfASphereIsZeroWhereBendingEnergyIsNot) {
  // In p's tangent frame the tangential normal of a sphere is (q − p)·t/R:
  // exactly affine in the offset, so the fit leaves nothing but the bias
  // of its small ridge, far below the smallest ϖ_fit (1.5e-4). The bending
  // energy is (ℓ/R)² ≈ 0.01, above the smallest automatic ϖ (0.005): the
  // paper's measure calls this smooth ball rough.
  const Sphere s = sphere(2.0f, 0.2);
  std::vector<float> residual;
  const auto energy = bending_energy(s.mesh.positions, s.normals, s.neighbours, s.mean_edge);
  const auto bending =
      integrate_over_ball(s.mesh.positions, energy, s.neighbours, s.mean_edge, {}, s.normals, &residual);
  for (std::size_t v = 0; v < residual.size(); ++v) {
    EXPECT_LT(residual[v], 1e-5f) << "vertex " << v;
    EXPECT_GT(bending[v], 0.005f) << "vertex " << v;
  }
}

TEST(Roughness, FitResidualOfACylinderIsZero) {
  // Grid rolled onto a cylinder of radius 3 spacings (a rim rounded tighter
  // than the ball is wide), with its exact normals: sin(x/R) across, to
  // within the fit's cubic; the open border's one-sided balls read highest.
  const double radius = 3;
  auto g = test::grid(24, 12);
  std::vector<Vec3> normals(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    const double angle = g.col(v) / radius;
    normals[v] = Vec3(float(std::sin(angle)), 0, float(std::cos(angle)));
    g.mesh.positions[v] = Vec3(float(radius * std::sin(angle)), float(g.row(v)), float(radius * std::cos(angle)));
  }
  const double l = mean_edge_length(g.mesh, g.neighbours);
  const auto residual = fit_residual(g.mesh.positions, normals, g.neighbours, l, {.ball_radius = 3.0});
  for (std::size_t v = 0; v < residual.size(); ++v) EXPECT_LT(residual[v], 1e-5f) << "vertex " << v;
}

TEST(Roughness, FitResidualOfARoundedEdgeIsSmallEvenWhereTheArcMeetsAFlat) {
  // A 90° edge rounded to 2.5 spacings between two flats, exact positions
  // and normals along the profile (arc length = column; the arc spans
  // columns 10 to 13.9). Where the arc meets a flat the normal's slope
  // jumps. An affine fit misses that kink: 0.0065–0.018 on columns 9–11 and
  // 13–15 (least squares in numpy on the same balls), up to 18 times the
  // median of a break (about 0.001). The cubic across the bend takes it up
  // to under 0.003 there, and to nothing on the flats and the arc.
  const double radius = 2.5, start = 10, arc = radius * std::numbers::pi / 2;
  auto g = test::grid(30, 10);
  std::vector<Vec3> normals(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    const double s = g.col(v);
    const double turn = std::clamp((s - start) / radius, 0.0, std::numbers::pi / 2);
    // Profile point: flat to `start`, the arc, then straight up.
    const double x = std::min(s, start) + radius * std::sin(turn);
    const double z = radius * (1 - std::cos(turn)) + std::max(0.0, s - start - arc);
    g.mesh.positions[v] = Vec3(float(x), float(g.row(v)), float(z));
    normals[v] = Vec3(float(-std::sin(turn)), 0, float(std::cos(turn)));
  }
  const auto residual = fit_residual(g.mesh.positions, normals, g.neighbours, 1.0);
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    if (g.row(v) < 2 || g.row(v) > 8) continue;  // the open ends: one-sided balls
    const int column = g.col(v);
    const bool junction = std::abs(column - 10) <= 1 || std::abs(column - 14) <= 1;
    EXPECT_LT(residual[v], junction ? 3e-3f : 1e-4f) << "column " << column;
  }
}

TEST(Roughness, FitResidualSeesRoughnessAndSharpCreases) {
  // Heights of ±0.3 spacings at random: the normals wobble within every
  // ball, which reads over six times the smallest automatic ϖ_fit. A sharp
  // 90° fold (normals +z, then +x) is a step no cubic follows: the fold
  // line reads rough, a plane beside it reads 0.
  std::mt19937 random(7);
  std::vector<double> heights(17 * 17);
  for (double& z : heights) z = 0.6 * (double(random()) / double(random.max()) - 0.5);
  auto rough = test::grid(16, 16, 1.0, [&](int i, int j) { return heights[j * 17 + i]; });
  const auto rough_normals = rough.normals();
  const auto r = fit_residual(rough.mesh.positions, rough_normals, rough.neighbours, 1.0);
  for (int j = 3; j <= 13; ++j)
    for (int i = 3; i <= 13; ++i) EXPECT_GT(r[rough.at(i, j)], 0.001f) << i << "," << j;

  const auto flat = test::grid(16, 16);
  std::vector<Vec3> folded(flat.size());
  for (std::uint32_t v = 0; v < flat.size(); ++v) folded[v] = flat.col(v) <= 8 ? Vec3::UnitZ() : Vec3::UnitX();
  const auto f = fit_residual(flat.mesh.positions, folded, flat.neighbours, 1.0);
  for (int j = 3; j <= 13; ++j) {
    EXPECT_GT(f[flat.at(8, j)], 0.01f) << j;
    EXPECT_EQ(f[flat.at(3, j)], 0.0f) << j;
  }
}

TEST(Roughness, BallsAroundChosenCentresAreTheBallsOfTheWholeMesh) {
  // The scale check computes only some balls: those must read exactly as
  // in the full computation, every other vertex 0.
  std::mt19937 random(3);
  std::vector<double> heights(21 * 21);
  for (double& z : heights) z = 0.4 * (double(random()) / double(random.max()) - 0.5);
  auto g = test::grid(20, 20, 1.0, [&](int i, int j) { return heights[j * 21 + i]; });
  const auto normals = g.normals();
  std::vector<float> energy(g.size());
  for (std::size_t v = 0; v < energy.size(); ++v) energy[v] = float(v % 7);
  std::vector<float> all_fit, some_fit;
  const auto all = integrate_over_ball(g.mesh.positions, energy, g.neighbours, 1.0, {.ball_radius = 2.5}, normals, &all_fit);
  const std::vector<std::uint32_t> centres{0, 17, g.at(10, 10), g.at(19, 3)};
  const auto some =
      integrate_over_ball(g.mesh.positions, energy, g.neighbours, 1.0, {.ball_radius = 2.5}, normals, &some_fit, centres);
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    const bool centre = std::find(centres.begin(), centres.end(), v) != centres.end();
    EXPECT_EQ(some[v], centre ? all[v] : 0.0f) << v;
    EXPECT_EQ(some_fit[v], centre ? all_fit[v] : 0.0f) << v;
  }
  EXPECT_GT(all_fit[g.at(10, 10)], 0.0f);
}

}  // namespace
}  // namespace sherd
