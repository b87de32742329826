#include "sherd/resampling.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sherd {
namespace {

/// Cell of every vertex, three 21-bit coordinates packed into one key.
std::vector<std::uint64_t> cell_keys(const Mesh& mesh, double cell) {
  Vec3 low = Vec3::Constant(std::numeric_limits<float>::max());
  for (const Vec3& p : mesh.positions) low = low.cwiseMin(p);
  const double scale = 1.0 / cell;
  std::vector<std::uint64_t> keys(mesh.vertex_count());
  for (std::size_t v = 0; v < keys.size(); ++v) {
    const Eigen::Vector3d q = (mesh.positions[v] - low).cast<double>() * scale;
    const auto axis = [](double c) { return std::min<std::uint64_t>(static_cast<std::uint64_t>(c), 0x1fffff); };
    keys[v] = axis(q.x()) | axis(q.y()) << 21 | axis(q.z()) << 42;
  }
  return keys;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

/// Cluster id per vertex (no_cluster where no triangle uses it), numbered in
/// vertex order; returns the number of clusters.
std::uint32_t cluster_vertices(const Mesh& mesh, double cell, std::vector<std::uint32_t>& cluster) {
  const std::vector<std::uint64_t> keys = cell_keys(mesh, cell);
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::uint8_t> used(n, 0);
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      used[a] = 1;
      if (keys[a] != keys[b]) continue;
      const std::uint32_t ra = find(parent, a), rb = find(parent, b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  cluster.assign(n, no_cluster);
  std::uint32_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const std::uint32_t root = find(parent, v);
    // Roots are the smallest vertex of their cluster, so they come first.
    cluster[v] = root == v ? count++ : cluster[root];
  }
  return count;
}

}  // namespace

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    area += 0.5 * static_cast<double>((mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm());
  }
  return area;
}

double uniform_edge_length(double area, std::size_t vertices) {
  return std::sqrt(2.0 * area / (std::sqrt(3.0) * static_cast<double>(std::max<std::size_t>(vertices, 1))));
}

ResampledMesh resample(const Mesh& mesh, std::size_t target_vertices) {
  ResampledMesh out;
  const std::size_t n = mesh.vertex_count();
  // Seeds: of every cell cluster, the member nearest to the cluster's mean.
  // Small clusters (under a quarter of the size a vertex's cluster has on
  // average: where the surface clips a cell's corner, or noise pokes into
  // the next cell) give none, or their seeds would crowd their neighbours'.
  std::vector<std::uint32_t> cell_cluster, seed;
  const auto find_seeds = [&](double edge) {
    const std::uint32_t count = cluster_vertices(mesh, edge, cell_cluster);
    std::vector<Eigen::Vector3d> mean(count, Eigen::Vector3d::Zero());
    std::vector<std::uint32_t> members(count, 0);
    for (std::size_t v = 0; v < n; ++v) {
      if (cell_cluster[v] == no_cluster) continue;
      mean[cell_cluster[v]] += mesh.positions[v].cast<double>();
      ++members[cell_cluster[v]];
    }
    double sum = 0, sum_squares = 0;
    for (std::uint32_t m : members) sum += m, sum_squares += static_cast<double>(m) * m;
    const double small = 0.25 * sum_squares / std::max(sum, 1.0);
    seed.assign(count, no_cluster);
    std::vector<double> nearest(count, std::numeric_limits<double>::max());
    for (std::uint32_t v = 0; v < n; ++v) {
      const std::uint32_t c = cell_cluster[v];
      if (c == no_cluster || members[c] < small) continue;
      const double d = (mesh.positions[v].cast<double>() - mean[c] / members[c]).squaredNorm();
      if (d < nearest[c]) nearest[c] = d, seed[c] = v;
    }
    return static_cast<double>(std::count_if(seed.begin(), seed.end(), [](std::uint32_t s) { return s != no_cluster; }));
  };
  // A surface crosses about 1.5·area/c² cells of a grid of edge c (random
  // orientation); one correction from the count of seeds fits the rest.
  const double target = static_cast<double>(std::max<std::size_t>(target_vertices, 4));
  double cell = std::sqrt(1.5 * surface_area(mesh) / target);
  if (cell > 0) {
    cell *= std::sqrt(find_seeds(cell) / target);
    find_seeds(cell);
  }
  out.cell_size = cell;
  const auto count = static_cast<std::uint32_t>(seed.size());

  // Regions: every vertex joins its nearest seed, breadth first over the
  // mesh edges (a Voronoi diagram on the surface, in rings).
  const Csr neighbours = vertex_neighbours(mesh);
  out.cluster.assign(n, no_cluster);
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  for (std::uint32_t c = 0; c < count; ++c)
    if (seed[c] != no_cluster) {
      out.cluster[seed[c]] = static_cast<std::uint32_t>(out.representative.size());
      out.representative.push_back(seed[c]);
      queue.push_back(seed[c]);
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t v = queue[head];
    for (std::uint32_t u : neighbours[v])
      if (out.cluster[u] == no_cluster) out.cluster[u] = out.cluster[v], queue.push_back(u);
  }
  // A piece of the mesh without a seed of its own keeps its cell clusters.
  for (std::uint32_t v = 0; v < n; ++v) {
    if (out.cluster[v] != no_cluster || cell_cluster[v] == no_cluster) continue;
    out.cluster[v] = static_cast<std::uint32_t>(out.representative.size());
    out.representative.push_back(v);
    for (std::size_t head = queue.size(), end = (queue.push_back(v), queue.size()); head < end;
         ++head, end = queue.size())
      for (std::uint32_t u : neighbours[queue[head]])
        if (out.cluster[u] == no_cluster) out.cluster[u] = out.cluster[v], queue.push_back(u);
  }

  out.mesh.positions.resize(out.representative.size());
  for (std::size_t c = 0; c < out.representative.size(); ++c)
    out.mesh.positions[c] = mesh.positions[out.representative[c]];
  // Triangles across three regions, each once: rotated so that the
  // smallest corner comes first (the orientation kept), sorted, unique.
  std::vector<Triangle>& triangles = out.mesh.triangles;
  for (const Triangle& t : mesh.triangles) {
    Triangle c{out.cluster[t[0]], out.cluster[t[1]], out.cluster[t[2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    triangles.push_back(c);
  }
  std::sort(triangles.begin(), triangles.end());
  triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
  return out;
}

}  // namespace sherd
