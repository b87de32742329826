// Stage 2, vertex normals and the angle between normals.
#include "sherd/normals.h"

#include "shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sherd {
namespace {

TEST(Normals, ClosedBoxNormalsPointOutward) {
  // Box [0,2]×[0,1.5]×[0,1], centre c. Every normal is a unit vector with
  // n·(p − c) > 0; a vertex inside a side (on no box edge) has only that
  // side's triangles around it, so its normal is exactly the side's axis.
  auto builder = test::box(2.0, 1.5, 1.0, 0.25);
  const Mesh& m = builder.mesh();
  const auto n = vertex_normals(m.positions, m.triangles, vertex_triangles(m));
  const Vec3 centre(1.0f, 0.75f, 0.5f), size(2.0f, 1.5f, 1.0f);
  const Vec3 axis[6] = {-Vec3::UnitZ(), Vec3::UnitZ(),  -Vec3::UnitY(),
                        Vec3::UnitY(),  -Vec3::UnitX(), Vec3::UnitX()};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3& p = m.positions[v];
    EXPECT_NEAR(n[v].norm(), 1.0f, 1e-6f);
    EXPECT_GT(n[v].dot(p - centre), 0.0f) << "vertex " << v;
    int on_planes = 0;
    for (int k = 0; k < 3; ++k) on_planes += std::abs(p[k]) < 1e-6f || std::abs(p[k] - size[k]) < 1e-6f;
    if (on_planes == 1) {
      EXPECT_LT((n[v] - axis[builder.patch_of_vertex()[v]]).norm(), 1e-6f) << "vertex " << v;
    }
  }
}

TEST(Normals, AreaWeightedAtASharedVertex) {
  // Vertex 0 at the origin in two triangles:
  //   big   (0, (2,0,0), (0,2,0)): cross = (2,0,0)×(0,2,0) = (0,0,4), area 2;
  //   small (0, (0,1,0), (0,0,1)): cross = (0,1,0)×(0,0,1) = (1,0,0), area 0.5.
  // Area-weighted: (1,0,4)/√17. (An unweighted mean would give (1,0,1)/√2.)
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  const auto n = vertex_normals(m.positions, m.triangles, vertex_triangles(m));
  const float s = std::sqrt(17.0f);
  EXPECT_LT((n[0] - Vec3(1 / s, 0, 4 / s)).norm(), 1e-6f);
  EXPECT_LT((n[1] - Vec3::UnitZ()).norm(), 1e-6f);  // only in the big triangle
  EXPECT_LT((n[4] - Vec3::UnitX()).norm(), 1e-6f);  // only in the small one
}

TEST(Normals, VertexWithoutTrianglesHasZeroNormal) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}};
  const auto n = vertex_normals(m.positions, m.triangles, vertex_triangles(m));
  EXPECT_EQ(n[3], Vec3::Zero());
  EXPECT_EQ(n[0], Vec3::UnitZ());
}

TEST(Normals, AngleOfPerpendicularIdenticalOppositeVectors) {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY();
  EXPECT_NEAR(angle_degrees(x, y), 90.0f, 1e-4f);
  EXPECT_NEAR(angle_degrees(x, x), 0.0f, 1e-4f);
  EXPECT_NEAR(angle_degrees(x, -x), 180.0f, 1e-4f);
  // 45° between x and (1,1,0)/√2.
  EXPECT_NEAR(angle_degrees(x, Vec3(1, 1, 0).normalized()), 45.0f, 1e-3f);
}

TEST(Normals, AngleClampsDotOutsideUnitRange) {
  // a·b = 1 + 2⁻²³ > 1: acos alone would give NaN; clamped, the angle is 0
  // (and 180 for the opposite, dot < −1).
  const Vec3 a = Vec3::UnitX();
  const Vec3 b = Vec3(std::nextafter(1.0f, 2.0f), 0, 0);
  ASSERT_GT(a.dot(b), 1.0f);
  EXPECT_EQ(angle_degrees(a, b), 0.0f);
  EXPECT_FALSE(std::isnan(angle_degrees(a, -b)));
  EXPECT_NEAR(angle_degrees(a, -b), 180.0f, 1e-4f);
}

}  // namespace
}  // namespace sherd
