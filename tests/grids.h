// Small regular grids for the stage tests, whose answers follow by hand.
//
// Grid (nx × ny cells, spacing h): vertex (i, j), 0 ≤ i ≤ nx, 0 ≤ j ≤ ny,
// sits at (i·h, j·h, height(i, j)) and has index j·(nx+1) + i. Cell (i, j)
// with corners a = (i,j), b = (i+1,j), c = (i+1,j+1), d = (i,j+1) is split
// along its diagonal a–c into triangles (a,b,c) and (a,c,d), counter-
// clockwise seen from +z. An interior vertex therefore has six neighbours,
// at offsets (±1,0), (0,±1), (1,1), (−1,−1): their mean is the vertex.
#pragma once

#include "sherd/faces.h"
#include "sherd/mesh.h"
#include "sherd/normals.h"

#include <algorithm>
#include <functional>
#include <vector>

namespace sherd::test {

struct Grid {
  Mesh mesh;
  int nx = 0, ny = 0;
  double h = 1;
  Csr neighbours;
  Csr triangles_of_vertex;

  [[nodiscard]] std::uint32_t at(int i, int j) const { return static_cast<std::uint32_t>(j * (nx + 1) + i); }
  [[nodiscard]] int col(std::uint32_t v) const { return static_cast<int>(v) % (nx + 1); }
  [[nodiscard]] int row(std::uint32_t v) const { return static_cast<int>(v) / (nx + 1); }
  [[nodiscard]] std::size_t size() const { return mesh.vertex_count(); }
  /// Area-weighted normals of the grid's own positions.
  [[nodiscard]] std::vector<Vec3> normals() const {
    return vertex_normals(mesh.positions, mesh.triangles, triangles_of_vertex);
  }
  /// Face id per vertex from a function of (i, j); count = largest id + 1.
  [[nodiscard]] FaceLabels labels(const std::function<int(int, int)>& face_at) const {
    FaceLabels labels{std::vector<std::int32_t>(size()), 0};
    for (std::uint32_t v = 0; v < size(); ++v) {
      labels.face_of_vertex[v] = face_at(col(v), row(v));
      labels.count = std::max(labels.count, labels.face_of_vertex[v] + 1);
    }
    return labels;
  }
};

inline Grid grid(int nx, int ny, double h = 1.0, const std::function<double(int, int)>& height = nullptr) {
  Grid g;
  g.nx = nx, g.ny = ny, g.h = h;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      g.mesh.positions.emplace_back(float(i * h), float(j * h), height ? float(height(i, j)) : 0.0f);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = g.at(i, j), b = g.at(i + 1, j), c = g.at(i + 1, j + 1), d = g.at(i, j + 1);
      g.mesh.triangles.push_back({a, b, c});
      g.mesh.triangles.push_back({a, c, d});
    }
  g.neighbours = vertex_neighbours(g.mesh);
  g.triangles_of_vertex = vertex_triangles(g.mesh);
  return g;
}

/// Grid folded along column `crease`: flat (z = 0) for i ≤ crease, rising
/// with slope `slope` after it. Vertices with i < crease have normal +z,
/// those with i > crease have normal (−slope, 0, 1)/√(1+slope²).
inline Grid folded_grid(int nx, int ny, int crease, double slope) {
  return grid(nx, ny, 1.0, [=](int i, int) { return i <= crease ? 0.0 : slope * (i - crease); });
}

/// Number of non-zero entries (rough points, edge points, fracture faces).
template <class T>
std::size_t count_nonzero(const std::vector<T>& values) {
  return static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](T x) { return x != T{}; }));
}

}  // namespace sherd::test
