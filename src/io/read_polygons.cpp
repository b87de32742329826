// Triangulating the polygons of a parsed mesh. The parsers fan every polygon
// out from its first corner as they read it, before all positions are known
// (OBJ may use a vertex before defining it). A fan is right only when the
// polygon is convex: a star-shaped 20-gon's fan folds 8 of its 18 triangles
// over and covers three times its area. So once the positions are known, each
// polygon with a reflex corner (one that turns against the polygon's Newell
// normal) is triangulated again by ear clipping in its plane (D. Eberly,
// "Triangulation by Ear Clipping", Geometric Tools, 2002), into the same
// k − 2 triangle slots and with the polygon's orientation. Triangles and
// convex polygons keep their fan and cost one pass over their corners.
//
// An ear test looks at the reflex corners only (only they can lie inside an
// ear), so a polygon with few of them costs little more than its fan.
#include <Eigen/Geometry>

#include <algorithm>

#include "readers.h"

namespace sherd::readers {
namespace {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;

double cross(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Whether p lies inside or on the counter-clockwise triangle (a, b, c).
bool inside(const Vec2d& p, const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return cross(b - a, p - a) >= 0 && cross(c - b, p - b) >= 0 && cross(a - c, p - c) >= 0;
}

}  // namespace

void ParsedMesh::triangulate_polygons(std::span<const Vec3> vertex_positions) {
  // Work arrays shared by all polygons, grown to the largest one.
  std::vector<std::uint32_t> corner, prev, next, reflex;
  std::vector<Vec3d> point;
  std::vector<Vec2d> flat;
  std::vector<std::uint8_t> clipped;
  for (const Polygon& polygon : polygons_) {
    const std::size_t k = polygon.end - polygon.first + 2;
    corner.assign({triangles[polygon.first][0], triangles[polygon.first][1]});
    for (std::size_t t = polygon.first; t < polygon.end; ++t) corner.push_back(triangles[t][2]);
    if (std::any_of(corner.begin(), corner.end(), [&](std::uint32_t c) { return c >= vertex_positions.size(); }))
      continue;  // cleaning reports the index
    point.resize(k);
    for (std::size_t i = 0; i < k; ++i)
      point[i] = (vertex_positions[corner[i]] - vertex_positions[corner[0]]).cast<double>();
    Vec3d normal = Vec3d::Zero();  // Newell's: twice the vector area
    for (std::size_t i = 0; i < k; ++i) normal += point[i].cross(point[(i + 1) % k]);
    if (normal == Vec3d::Zero()) continue;
    reflex.clear();
    for (std::size_t i = 0; i < k; ++i) {
      const Vec3d& before = point[(i + k - 1) % k];
      const Vec3d& after = point[(i + 1) % k];
      if ((point[i] - before).cross(after - point[i]).dot(normal) < 0) reflex.push_back(static_cast<std::uint32_t>(i));
    }
    if (reflex.empty()) continue;  // convex: the fan is right

    // In the plane's frame (u, v, n̂) the polygon runs counter-clockwise.
    const Vec3d u = normal.unitOrthogonal(), v = normal.normalized().cross(u);
    flat.resize(k);
    prev.resize(k);
    next.resize(k);
    clipped.assign(k, 0);
    for (std::size_t i = 0; i < k; ++i) {
      flat[i] = Vec2d(point[i].dot(u), point[i].dot(v));
      prev[i] = static_cast<std::uint32_t>((i + k - 1) % k);
      next[i] = static_cast<std::uint32_t>((i + 1) % k);
    }
    const auto is_ear = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      if (cross(flat[b] - flat[a], flat[c] - flat[b]) <= 0) return false;
      for (const std::uint32_t r : reflex) {
        if (clipped[r] || r == a || r == b || r == c) continue;
        const Vec2d& p = flat[r];
        if (p == flat[a] || p == flat[b] || p == flat[c]) continue;  // a repeated corner
        if (inside(p, flat[a], flat[b], flat[c])) return false;
      }
      return true;
    };
    std::size_t slot = polygon.first;
    const auto emit = [&](std::uint32_t b) {
      triangles[slot++] = {corner[prev[b]], corner[b], corner[next[b]]};
      clipped[b] = 1;
      next[prev[b]] = next[b];
      prev[next[b]] = prev[b];
    };
    std::uint32_t b = 0;
    for (std::size_t left = k, misses = 0; left > 3;) {
      if (is_ear(prev[b], b, next[b]) || misses == left) {
        // With no ear left (a self-intersecting polygon), clip b anyway.
        const std::uint32_t before = prev[b];
        emit(b);
        b = before;
        --left;
        misses = 0;
      } else {
        b = next[b];
        ++misses;
      }
    }
    emit(b);
  }
}

}  // namespace sherd::readers
