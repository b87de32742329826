// Stage 6, roughness: the bending energy on shapes whose normal field is
// known in closed form, and the connected ball on grids and a thin slab.
#include "sherd/roughness.h"

#include "grids.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(Roughness, FaceRestrictedBendingEnergyIgnoresOtherFaces) {
  // Flat 11×11 grid, h = ℓ = 1; face 0 = columns 0..4 with normal +z,
  // face 1 = columns 5..10 with normal tilted 30°: ‖n_0 − n_1‖² =
  // 2 − 2cos30° = 0.26795. Vertex (4,5) has six neighbours, two in face 1:
  // (5,5) at distance 1 and (5,6) at √2, so e = (1/6)(0.26795/1 + 0.26795/2)
  // = 0.066987; (5,5) likewise, through (4,5) and (4,4). Restricted to its
  // own face, every vertex sees only equal normals: 0.
  const auto g = test::grid(10, 10);
  const auto face = g.labels([](int i, int) { return i <= 4 ? 0 : 1; }).face_of_vertex;
  const float c = std::cos(std::numbers::pi_v<float> / 6), s = std::sin(std::numbers::pi_v<float> / 6);
  std::vector<Vec3> normals(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) normals[v] = face[v] == 0 ? Vec3::UnitZ() : Vec3(s, 0, c);
  const auto plain = bending_energy(g.mesh.positions, normals, g.neighbours, 1.0);
  const float expected = float((2 - 2 * std::cos(std::numbers::pi / 6)) * 1.5 / 6);
  EXPECT_NEAR(plain[g.at(4, 5)], expected, 1e-6f);
  EXPECT_NEAR(plain[g.at(5, 5)], expected, 1e-6f);
  EXPECT_EQ(plain[g.at(2, 5)], 0.0f);
  const auto restricted = bending_energy(g.mesh.positions, normals, g.neighbours, 1.0, face);
  for (float x : restricted) EXPECT_EQ(x, 0.0f);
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

TEST(Roughness, FaceRestrictedBallStopsAtTheFaceBoundary) {
  // Flat grid split into face 0 (columns 0..4) with energy 1 and face 1
  // (columns 5..10) with energy 0, ℓ = 1, radius 3. Restricted to faces,
  // every vertex of face 0 reads exactly 1 and of face 1 exactly 0; without
  // faces, (4,5) and (5,5) see both and read strictly between.
  const auto g = test::grid(10, 10);
  const auto face = g.labels([](int i, int) { return i <= 4 ? 0 : 1; }).face_of_vertex;
  std::vector<float> energy(g.size());
  for (std::uint32_t v = 0; v < g.size(); ++v) energy[v] = face[v] == 0 ? 1.0f : 0.0f;
  const auto restricted =
      integrate_over_ball(g.mesh.positions, energy, g.neighbours, 1.0, {.ball_radius = 3.0}, face);
  for (std::uint32_t v = 0; v < g.size(); ++v) EXPECT_EQ(restricted[v], energy[v]) << "vertex " << v;
  const auto plain = integrate_over_ball(g.mesh.positions, energy, g.neighbours, 1.0, {.ball_radius = 3.0});
  for (std::uint32_t v : {g.at(4, 5), g.at(5, 5)}) {
    EXPECT_GT(plain[v], 0.0f);
    EXPECT_LT(plain[v], 1.0f);
  }
}

}  // namespace
}  // namespace sherd
