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

/// Cell cluster id per vertex (no_cluster where no edge touches it):
/// vertices of one cell joined by edges inside it, found breadth first and
/// numbered in vertex order; returns the number of clusters.
std::uint32_t cluster_vertices(const Mesh& mesh, const Csr& neighbours, double cell,
                               std::vector<std::uint32_t>& cluster, std::vector<std::uint32_t>& queue) {
  const std::vector<std::uint64_t> keys = cell_keys(mesh, cell);
  const std::size_t n = mesh.vertex_count();
  cluster.assign(n, no_cluster);
  std::uint32_t count = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (cluster[s] != no_cluster || neighbours.degree(s) == 0) continue;
    queue.clear();
    queue.push_back(s);
    cluster[s] = count;
    for (std::size_t head = 0; head < queue.size(); ++head)
      for (std::uint32_t u : neighbours[queue[head]])
        if (cluster[u] == no_cluster && keys[u] == keys[s]) cluster[u] = count, queue.push_back(u);
    ++count;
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

ResampledMesh resample(const Mesh& mesh, const Csr& neighbours, std::size_t target_vertices) {
  ResampledMesh out;
  const std::size_t n = mesh.vertex_count();
  // Seeds: of every cell cluster, the member nearest to the cluster's mean.
  // Small clusters (under a quarter of the size a vertex's cluster has on
  // average: where the surface clips a cell's corner, or noise pokes into
  // the next cell) give none, or their seeds would crowd their neighbours'.
  std::vector<std::uint32_t> cell_cluster, seed, queue;
  const auto find_seeds = [&](double edge) {
    const std::uint32_t count = cluster_vertices(mesh, neighbours, edge, cell_cluster, queue);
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
  // mesh edges (a Voronoi diagram on the surface, in rings). A component of
  // the mesh without a seed becomes one region.
  out.cluster.assign(n, no_cluster);
  queue.clear();
  const auto add_seed = [&](std::uint32_t v) {
    out.cluster[v] = static_cast<std::uint32_t>(out.representative.size());
    out.representative.push_back(v);
    queue.push_back(v);
  };
  std::size_t head = 0;
  const auto grow = [&] {
    for (; head < queue.size(); ++head)
      for (std::uint32_t u : neighbours[queue[head]])
        if (out.cluster[u] == no_cluster) out.cluster[u] = out.cluster[queue[head]], queue.push_back(u);
  };
  for (std::uint32_t c = 0; c < count; ++c)
    if (seed[c] != no_cluster) add_seed(seed[c]);
  grow();
  for (std::uint32_t v = 0; v < n; ++v)
    if (out.cluster[v] == no_cluster && neighbours.degree(v) > 0) add_seed(v), grow();
  // Rings are a coarse measure on an irregular mesh: a few passes move each
  // vertex to the region, among its own and its neighbours', whose seed is
  // nearest in space, so that regions become compact and their borders
  // straight (what makes their dual a clean triangulation).
  for (int pass = 0; pass < 3; ++pass) {
    for (std::uint32_t v = 0; v < n; ++v) {
      if (out.cluster[v] == no_cluster || out.representative[out.cluster[v]] == v) continue;
      const Vec3& p = mesh.positions[v];
      std::uint32_t best = out.cluster[v];
      float best_distance = (mesh.positions[out.representative[best]] - p).squaredNorm();
      for (std::uint32_t u : neighbours[v]) {
        const std::uint32_t c = out.cluster[u];
        if (c == best) continue;
        const float d = (mesh.positions[out.representative[c]] - p).squaredNorm();
        if (d < best_distance) best_distance = d, best = c;
      }
      out.cluster[v] = best;
    }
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
