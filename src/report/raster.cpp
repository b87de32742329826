#include "raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sherd::raster {
namespace {

/// Sub-pixel precision of the fixed-point edge functions: 1/16 pixel.
constexpr int subpixel_bits = 4;
constexpr float subpixel = 1 << subpixel_bits;

/// Light from the upper left, in front: (right, down, towards the viewer).
const Eigen::Vector3f light = Eigen::Vector3f(-0.35f, -0.5f, 1.0f).normalized();
constexpr float ambient = 0.4f, diffuse = 0.6f;


std::int64_t edge(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t px,
                  std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

}  // namespace

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> normals(mesh.vertex_count(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (const std::uint32_t v : t) normals[v] += n;
  }
  for (Vec3& n : normals) {
    const float length = n.norm();
    n = length > 0 ? Vec3(n / length) : Vec3::Zero();
  }
  return normals;
}

void draw_view(const Scene& scene, const SheetView& view, Image& target, int supersample, Rgb background,
               Workspace& work) {
  const Mesh& mesh = *scene.mesh;
  const int ss = std::max(1, supersample);
  const int size = view.size * ss;
  const std::size_t pixels = static_cast<std::size_t>(size) * size;
  const Eigen::Matrix3f axes = view.axes.cast<float>();
  const float scale = static_cast<float>(view.scale * ss);
  const Eigen::Vector2d origin = (view.origin - Eigen::Vector2d(view.x, view.y)) * ss;

  const std::size_t n = mesh.vertex_count();
  std::vector<Projected>& p = work.vertices;
  p.resize(n);
  {
    const float ox = static_cast<float>(origin.x()), oy = static_cast<float>(origin.y());
    const float limit = static_cast<float>(1 << 20);  // the fixed-point products cannot overflow
    const Eigen::Vector3f shift = axes * (scene.offset - view.centre).cast<float>();
    for (std::size_t v = 0; v < n; ++v) {
      const Eigen::Vector3f s = axes * mesh.positions[v] + shift;
      const float x = std::clamp(s.x() * scale + ox, -limit, limit), y = std::clamp(s.y() * scale + oy, -limit, limit);
      p[v] = {static_cast<std::int32_t>(std::floor(x * subpixel + 0.5f)),
              static_cast<std::int32_t>(std::floor(y * subpixel + 0.5f)), s.z()};
    }
  }
  const auto px_of = [&](std::uint32_t v) { return static_cast<float>(p[v].x) / subpixel; };
  const auto py_of = [&](std::uint32_t v) { return static_cast<float>(p[v].y) / subpixel; };

  constexpr float none = -std::numeric_limits<float>::infinity();
  constexpr std::uint32_t no_triangle = std::numeric_limits<std::uint32_t>::max();
  std::vector<float>& depth = work.depth;
  std::vector<std::uint32_t>& id = work.triangle;
  depth.assign(pixels, none);
  id.assign(pixels, no_triangle);
  const std::int64_t half = 1 << (subpixel_bits - 1);
  const std::int64_t one = 1 << subpixel_bits;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    std::uint32_t a = mesh.triangles[t][0], b = mesh.triangles[t][1], c = mesh.triangles[t][2];
    const std::int64_t area = edge(p[a].x, p[a].y, p[b].x, p[b].y, p[c].x, p[c].y);
    if (area == 0) continue;
    if (area < 0) std::swap(b, c);  // both sides are drawn: scans mix orientations
    const std::int64_t ax = p[a].x, ay = p[a].y, bx = p[b].x, by = p[b].y, cx = p[c].x, cy = p[c].y;
    // Pixel i covers centre i + 1/2: the pixels whose centres the bounding box holds.
    const auto first = [&](std::int64_t lo) { return static_cast<int>((lo - half + one - 1) >> subpixel_bits); };
    const auto last = [&](std::int64_t hi) { return static_cast<int>((hi - half) >> subpixel_bits); };
    const int x0 = std::max(0, first(std::min({ax, bx, cx}))), x1 = std::min(size - 1, last(std::max({ax, bx, cx})));
    const int y0 = std::max(0, first(std::min({ay, by, cy}))), y1 = std::min(size - 1, last(std::max({ay, by, cy})));
    if (x0 > x1 || y0 > y1) continue;
    const float inv = 1.0f / static_cast<float>(std::abs(area));
    const float za = p[a].z, zb = p[b].z, zc = p[c].z;
    for (int y = y0; y <= y1; ++y) {
      const std::int64_t py = (static_cast<std::int64_t>(y) << subpixel_bits) + half;
      for (int x = x0; x <= x1; ++x) {
        const std::int64_t px = (static_cast<std::int64_t>(x) << subpixel_bits) + half;
        // Inclusive on every edge: a centre on a shared edge is drawn by
        // both triangles at the same depth, never by neither.
        const std::int64_t wa = edge(bx, by, cx, cy, px, py), wb = edge(cx, cy, ax, ay, px, py),
                           wc = edge(ax, ay, bx, by, px, py);
        if ((wa | wb | wc) < 0) continue;
        const float z = (static_cast<float>(wa) * za + static_cast<float>(wb) * zb + static_cast<float>(wc) * zc) * inv;
        const std::size_t i = static_cast<std::size_t>(y) * size + x;
        if (z > depth[i]) depth[i] = z, id[i] = static_cast<std::uint32_t>(t);
      }
    }
  }

  // Shading: each covered sample takes its triangle's colour under the
  // headlight, with the normal interpolated across the triangle.
  std::vector<Rgb>& colour = work.colour;
  colour.assign(pixels, background);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size + x;
      const std::uint32_t t = id[i];
      if (t == no_triangle) continue;
      const Triangle& tri = mesh.triangles[t];
      const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
      const auto e = [&](std::uint32_t u, std::uint32_t v) {
        return (px_of(v) - px_of(u)) * (py - py_of(u)) - (py_of(v) - py_of(u)) * (px - px_of(u));
      };
      float la = e(tri[1], tri[2]), lb = e(tri[2], tri[0]), lc = e(tri[0], tri[1]);
      const float sum = la + lb + lc;
      la /= sum, lb /= sum, lc /= sum;
      la = std::clamp(la, 0.0f, 1.0f), lb = std::clamp(lb, 0.0f, 1.0f), lc = std::clamp(lc, 0.0f, 1.0f);
      Vec3 normal = la * scene.normals[tri[0]] + lb * scene.normals[tri[1]] + lc * scene.normals[tri[2]];
      if (normal.squaredNorm() < 1e-12f)
        normal = (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
      Eigen::Vector3f s = axes * normal;
      if (s.z() < 0) s = -s;  // two-sided
      const float norm = s.norm();
      const float lambert = norm > 0 ? std::max(0.0f, s.dot(light) / norm) : 1.0f;
      const float shade = ambient + diffuse * lambert;
      const Rgb& base = scene.triangle_colour[t];
      for (int k = 0; k < 3; ++k)
        colour[i][k] = static_cast<std::uint8_t>(std::lround(std::min(255.0f, static_cast<float>(base[k]) * shade)));
    }

  // Lines: a point of a line shows where it is no more than the tolerance
  // behind the surface drawn at its sample (or where no surface is, at a
  // silhouette); it is stamped as a square of the line's width.
  const float tolerance = static_cast<float>(scene.depth_tolerance);
  const auto stamp = [&](float x, float y, float z, float width, Rgb rgb) {
    const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
    if (cx < 0 || cy < 0 || cx >= size || cy >= size) return;
    const float d = depth[static_cast<std::size_t>(cy) * size + cx];
    if (d != none && z < d - tolerance) return;
    const float r = width * 0.5f;
    const int x0 = std::max(0, static_cast<int>(std::lround(x - r))), x1 = std::min(size, static_cast<int>(std::lround(x + r)));
    const int y0 = std::max(0, static_cast<int>(std::lround(y - r))), y1 = std::min(size, static_cast<int>(std::lround(y + r)));
    for (int yy = y0; yy < y1; ++yy)
      for (int xx = x0; xx < x1; ++xx) colour[static_cast<std::size_t>(yy) * size + xx] = rgb;
  };
  const auto draw = [&](const Polyline& line, float width, Rgb rgb) {
    for (std::size_t k = 1; k < line.vertices.size(); ++k) {
      const std::uint32_t a = line.vertices[k - 1], b = line.vertices[k];
      const float dx = px_of(b) - px_of(a), dy = py_of(b) - py_of(a);
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(dx), std::abs(dy)))));
      for (int s = 0; s <= steps; ++s) {
        const float u = static_cast<float>(s) / static_cast<float>(steps);
        stamp(px_of(a) + u * dx, py_of(a) + u * dy, p[a].z + u * (p[b].z - p[a].z), width, rgb);
      }
    }
  };
  const float pixel = static_cast<float>(ss);
  for (std::size_t first = 0; first < scene.lines.size();) {
    // Lines of one look form a group: all its halos first, then all its lines.
    std::size_t end = first;
    while (end < scene.lines.size() && scene.lines[end].colour == scene.lines[first].colour &&
           scene.lines[end].halo == scene.lines[first].halo)
      ++end;
    for (std::size_t l = first; l < end; ++l)
      if (scene.lines[l].halo > 0)
        draw(scene.lines[l], static_cast<float>(scene.lines[l].width + 2 * scene.lines[l].halo) * pixel, Rgb{20, 20, 20});
    for (std::size_t l = first; l < end; ++l)
      draw(scene.lines[l], static_cast<float>(scene.lines[l].width) * pixel, scene.lines[l].colour);
    first = end;
  }

  // Down to the tile: the mean of each pixel's samples.
  const int samples = ss * ss;
  for (int y = 0; y < view.size; ++y) {
    const int ty = view.y + y;
    if (ty < 0 || ty >= target.height) continue;
    for (int x = 0; x < view.size; ++x) {
      const int tx = view.x + x;
      if (tx < 0 || tx >= target.width) continue;
      std::array<int, 3> sum{};
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          const Rgb& c = colour[static_cast<std::size_t>(y * ss + j) * size + x * ss + i];
          sum[0] += c[0], sum[1] += c[1], sum[2] += c[2];
        }
      std::uint8_t* out = target.rgb.data() + (static_cast<std::size_t>(ty) * target.width + tx) * 3;
      for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>((sum[k] + samples / 2) / samples);
    }
  }
}

}  // namespace sherd::raster
