// Stage 4, region growing on vertex normals.
#include "sherd/region_growing.h"

#include "sherd/seed_order.h"

#include "grids.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace sherd {
namespace {

FaceLabels grow(const Mesh& m, const RegionGrowingParams& params = {}) {
  const Csr n = vertex_neighbours(m);
  const auto normals = vertex_normals(m.positions, m.triangles, vertex_triangles(m));
  return grow_regions(normals, n, seed_order(flatness(normals, n), n), params);
}

TEST(RegionGrowing, FlatGridIsOneFace) {
  // All normals are exactly +z: every θ and face angle is 0 < β.
  const auto g = test::grid(8, 6, 0.1);
  const FaceLabels labels = grow(g.mesh);
  EXPECT_EQ(labels.count, 1);
  EXPECT_EQ(labels.face_of_vertex, std::vector<std::int32_t>(g.size(), 0));
}

TEST(RegionGrowing, RawBoxGrowsOneFacePerSide) {
  // Unsmoothed box, default ω = 0.5, β = 12. A vertex on no box edge has its
  // side's axis as normal, a box-edge vertex the bisector (45° off each
  // side). From a side's flattest vertex its interior joins with θ = 0, face
  // angle 0; the row next to a box edge, whose ring holds two edge vertices,
  // with θ = (45 + 45 + 0·4)/6 = 15, proximity 7.5 < β; box-edge vertices
  // are refused (face angle 45°, proximity ≥ 22.5). Left out of the check:
  // the one vertex per side corner whose ring holds three or four box-edge
  // or corner vertices, proximity ≥ (3·45)/12 = 11.25 — with a box corner
  // (54.74° when its normal is the diagonal) 12.06, with four edge vertices
  // 15: refused or not by the corner's triangulation, left for stage 5.
  // So each side's other non-edge vertices form one face, a different one
  // per side.
  auto builder = test::box(2.0, 1.5, 1.0, 0.1);
  const Mesh& m = builder.mesh();
  const Csr n = vertex_neighbours(m);
  const FaceLabels labels = grow(m);
  const Vec3 size(2.0f, 1.5f, 1.0f);
  std::vector<int> planes(m.vertex_count(), 0);  // box planes a vertex lies on: 1 side, 2 edge, 3 corner
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k)
      planes[v] += std::abs(m.positions[v][k]) < 1e-6f || std::abs(m.positions[v][k] - size[k]) < 1e-6f;
  std::vector<std::set<std::int32_t>> faces_of_patch(6);
  std::size_t near_corner = 0;
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    if (planes[v] != 1) continue;
    if (std::ranges::count_if(n[v], [&](std::uint32_t u) { return planes[u] >= 2; }) >= 3)
      ++near_corner;
    else
      faces_of_patch[builder.patch_of_vertex()[v]].insert(labels.face_of_vertex[v]);
  }
  EXPECT_EQ(near_corner, 24u);  // one per corner of each side
  std::set<std::int32_t> all;
  for (int p = 0; p < 6; ++p) {
    ASSERT_EQ(faces_of_patch[p].size(), 1u) << "patch " << p;
    all.insert(*faces_of_patch[p].begin());
  }
  EXPECT_EQ(all.size(), 6u);
}

TEST(RegionGrowing, RefusedFromOneParentAcceptedFromAnother) {
  // Hand-made graph 0–1, 0–2, 1–3, 2–3, 3–4 with normals z, z, t, t, t,
  // t = z tilted by 30°; ω = 1 (θ only), β = 17, seeds 0..4.
  // Pop 0: θ(1,0) = mean ∠(n0, ·) over N(1) = {0,3} = (0+30)/2 = 15 < 17 ✓;
  //        θ(2,0) over N(2) = {0,3} = 15 ✓.
  // Pop 1: θ(3,1) over N(3) = {1,2,4} = (0+30+30)/3 = 20 ≥ 17: refused.
  // Pop 2: θ(3,2) = (30+0+0)/3 = 10 < 17: accepted from the other parent.
  // Pop 3: θ(4,3) over N(4) = {3} = 0 ✓. One face; had the refusal marked
  // vertex 3 as done, 3 and 4 would form a second face.
  const Csr graph{{0, 2, 4, 6, 9, 10}, {1, 2, 0, 3, 0, 3, 1, 2, 4, 3}};
  const float c = std::cos(30 * std::numbers::pi_v<float> / 180),
              s = std::sin(30 * std::numbers::pi_v<float> / 180);
  const Vec3 z = Vec3::UnitZ(), t(s, 0, c);
  const std::vector<Vec3> normals = {z, z, t, t, t};
  const std::vector<std::uint32_t> seeds = {0, 1, 2, 3, 4};
  const FaceLabels labels = grow_regions(normals, graph, seeds, {.omega = 1.0, .beta = 17.0});
  EXPECT_EQ(labels.count, 1);
  EXPECT_EQ(labels.face_of_vertex, (std::vector<std::int32_t>{0, 0, 0, 0, 0}));
  // With β = 14 nothing joins from 0 (15 ≥ 14) nor from 1 (θ(3,1) = 20):
  // faces {0}, {1}; seed 2 then takes 3 (θ(3,2) = 10) and 4: {2, 3, 4}.
  const FaceLabels strict = grow_regions(normals, graph, seeds, {.omega = 1.0, .beta = 14.0});
  EXPECT_EQ(strict.face_of_vertex, (std::vector<std::int32_t>{0, 1, 2, 2, 2}));
}

TEST(RegionGrowing, BetaBoundsTheNumberOfFaces) {
  // β = 180 exceeds every proximity (each term ≤ 180, never both 180 here):
  // a connected mesh is one face. On a sphere (box projected to radius 1,
  // normals p/|p| all different), β = 0.01° is below every proximity from a
  // neighbour, so every vertex is a face of its own.
  auto builder = test::box(1.0, 1.0, 1.0, 0.1,
                           [](int, const Vec3& p) { return Vec3((p - Vec3::Constant(0.5f)).normalized()); });
  const Mesh& m = builder.mesh();
  EXPECT_EQ(grow(m, {.beta = 180.0}).count, 1);
  const Csr n = vertex_neighbours(m);
  const std::vector<Vec3> exact(m.positions.begin(), m.positions.end());
  const FaceLabels tiny = grow_regions(exact, n, seed_order(flatness(exact, n), n), {.beta = 0.01});
  EXPECT_EQ(tiny.count, static_cast<std::int32_t>(m.vertex_count()));
}

}  // namespace
}  // namespace sherd
