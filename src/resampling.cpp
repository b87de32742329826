#include "sherd/resampling.h"

#include "concurrent_sets.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

namespace sherd {
namespace {

/// Cell of every vertex, three 21-bit coordinates packed into one key.
std::vector<std::uint64_t> cell_keys(const Mesh& mesh, double cell) {
  Vec3 low = Vec3::Constant(std::numeric_limits<float>::max());
  for (const Vec3& p : mesh.positions) low = low.cwiseMin(p);
  const double scale = 1.0 / cell;
  std::vector<std::uint64_t> keys(mesh.vertex_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keys.size(), 16384), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const Eigen::Vector3d q = (mesh.positions[v] - low).cast<double>() * scale;
      const auto axis = [](double c) { return std::min<std::uint64_t>(static_cast<std::uint64_t>(c), 0x1fffff); };
      keys[v] = axis(q.x()) | axis(q.y()) << 21 | axis(q.z()) << 42;
    }
  });
  return keys;
}

/// Cell cluster id per vertex (no_cluster where no edge touches it):
/// vertices of one cell joined by edges inside it, numbered in the order
/// of their smallest vertex; returns the number of clusters. The unions
/// over the edges run in parallel; the numbering is then a scan.
std::uint32_t cluster_vertices(const Mesh& mesh, const Csr& neighbours, double cell,
                               std::vector<std::uint32_t>& cluster) {
  const std::vector<std::uint64_t> keys = cell_keys(mesh, cell);
  const std::size_t n = mesh.vertex_count();
  ConcurrentSets sets(n);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(n), 16384), [&](const auto& range) {
    for (std::uint32_t v = range.begin(); v != range.end(); ++v)
      for (std::uint32_t u : neighbours[v])
        if (u > v && keys[u] == keys[v]) sets.unite(v, u);
  });
  return sets.number(cluster, no_cluster, [&](std::uint32_t v) { return neighbours.degree(v) > 0; });
}

/// The region, among v's own and its neighbours', whose seed is nearest to
/// v in space; region_of(u) is the region v sees at u.
template <class RegionOf>
std::uint32_t nearest_region(const Mesh& mesh, const Csr& neighbours, std::span<const Vec3> seed_position,
                             std::uint32_t v, std::uint32_t own, RegionOf&& region_of) {
  const Vec3& p = mesh.positions[v];
  std::uint32_t best = own;
  float best_distance = (seed_position[best] - p).squaredNorm();
  for (std::uint32_t u : neighbours[v]) {
    const std::uint32_t c = region_of(u);
    if (c == best) continue;
    const float d = (seed_position[c] - p).squaredNorm();
    if (d < best_distance) best_distance = d, best = c;
  }
  return best;
}

/// One pass to the nearest seed over the vertices in order, in place
/// (Gauss–Seidel: a vertex sees the new region of the vertices before it
/// and the old one of those after it), computed in parallel with exactly
/// the sequential loop's result, whatever the number of threads. Blocks of
/// vertices run at once, each seeing the other blocks' regions as they
/// were before the pass; then, block by block in order, the few vertices
/// that saw a region of an earlier block that has since changed are done
/// again, with whatever that changes after them in their own block.
/// Seeds and vertices no triangle uses keep their region.
/// `old` is scratch space for the regions before the pass.
/// `seed_position[c]` is the position of region c's seed `representative[c]`
/// (a small array that stays in cache).
void nearest_seed_pass(const Mesh& mesh, const Csr& neighbours, const std::vector<std::uint32_t>& representative,
                       std::span<const Vec3> seed_position, std::vector<std::uint32_t>& cluster,
                       std::vector<std::uint32_t>& old) {
  const std::size_t n = cluster.size();
  old.assign(cluster.begin(), cluster.end());
  const auto moves = [&](std::uint32_t v) { return old[v] != no_cluster && representative[old[v]] != v; };
  // One block on one thread: the sequential loop itself.
  const auto threads = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  const std::size_t blocks = threads == 1 ? 1 : std::clamp<std::size_t>(n / 65536, 1, 2 * threads);
  const auto start = [&](std::size_t b) { return static_cast<std::uint32_t>(n * b / blocks); };
  // Per block: its vertices whose region changed in the parallel pass.
  std::vector<std::vector<std::uint32_t>> changed(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& range) {
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      const std::uint32_t first = start(b), last = start(b + 1);
      for (std::uint32_t v = first; v < last; ++v) {
        if (!moves(v)) continue;
        const std::uint32_t best = nearest_region(mesh, neighbours, seed_position, v, old[v], [&](std::uint32_t u) {
          return u >= first && u < last ? cluster[u] : old[u];
        });
        if (best != old[v]) cluster[v] = best, changed[b].push_back(v);
      }
    }
  });
  // reach: vertices of later blocks next to a vertex whose region is final
  // and differs from before the pass; they saw the old one.
  std::vector<std::uint32_t> reach;
  const auto reach_from = [&](std::span<const std::uint32_t> vertices, std::uint32_t last) {
    for (std::uint32_t u : vertices)
      if (cluster[u] != old[u])
        for (std::uint32_t w : neighbours[u])
          if (w >= last) reach.push_back(w);
  };
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> again;
  std::vector<std::uint32_t> redone;
  reach_from(changed[0], start(1));
  for (std::size_t b = 1; b < blocks; ++b) {
    const std::uint32_t first = start(b), last = start(b + 1);
    for (std::uint32_t w : reach)
      if (w >= first && w < last) again.push(w);
    redone.clear();
    for (std::uint32_t previous = no_cluster; !again.empty();) {
      const std::uint32_t v = again.top();
      again.pop();
      if (v == previous || !moves(v)) continue;
      previous = v;
      const std::uint32_t best = nearest_region(mesh, neighbours, seed_position, v, old[v],
                                                [&](std::uint32_t u) { return u < v ? cluster[u] : old[u]; });
      if (best == cluster[v]) continue;
      cluster[v] = best;
      redone.push_back(v);
      for (std::uint32_t w : neighbours[v])
        if (w > v && w < last) again.push(w);
    }
    reach_from(changed[b], last);
    reach_from(redone, last);
  }
}

}  // namespace

double surface_area(const Mesh& mesh) {
  // Each triangle's cross product in parallel, a chunk at a time; the sum
  // in triangle order, so that it does not depend on the threads.
  constexpr std::size_t chunk = 65536;
  std::vector<float> twice(std::min(chunk, mesh.triangle_count()));
  double area = 0;
  for (std::size_t first = 0; first < mesh.triangle_count(); first += chunk) {
    const std::size_t last = std::min(mesh.triangle_count(), first + chunk);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last, 4096), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const Triangle& t = mesh.triangles[i];
        const Vec3& a = mesh.positions[t[0]];
        twice[i - first] = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
      }
    });
    for (std::size_t i = first; i < last; ++i) area += 0.5 * static_cast<double>(twice[i - first]);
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
    const std::uint32_t count = cluster_vertices(mesh, neighbours, edge, cell_cluster);
    // Each cluster's members in vertex order, so that its sums and its
    // nearest member come out as a scan over the vertices gives them,
    // with the clusters in parallel.
    const Csr member = group_into_rows(std::span<const std::uint32_t>(cell_cluster), count);
    std::vector<Eigen::Vector3d> mean(count, Eigen::Vector3d::Zero());
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, count, 4096), [&](const auto& range) {
      for (std::uint32_t c = range.begin(); c != range.end(); ++c)
        for (std::uint32_t v : member[c]) mean[c] += mesh.positions[v].cast<double>();
    });
    double sum = 0, sum_squares = 0;
    for (std::uint32_t c = 0; c < count; ++c) {
      const double m = member.degree(c);
      sum += m, sum_squares += m * m;
    }
    const double small = 0.25 * sum_squares / std::max(sum, 1.0);
    seed.assign(count, no_cluster);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, count, 4096), [&](const auto& range) {
      for (std::uint32_t c = range.begin(); c != range.end(); ++c) {
        const std::uint32_t members = member.degree(c);
        if (members < small) continue;
        double nearest = std::numeric_limits<double>::max();
        for (std::uint32_t v : member[c]) {
          const double d = (mesh.positions[v].cast<double>() - mean[c] / members).squaredNorm();
          if (d < nearest) nearest = d, seed[c] = v;
        }
      }
    });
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
  queue.reserve(n);  // every vertex a triangle uses joins it once
  const auto add_seed = [&](std::uint32_t v) {
    out.cluster[v] = static_cast<std::uint32_t>(out.representative.size());
    out.representative.push_back(v);
    queue.push_back(v);
  };
  std::size_t head = 0;
  // The queue's order jumps about the mesh, so every vertex's row and its
  // neighbours' regions were cache misses, one after another. They are
  // asked for early, for vertices already in the queue, in three steps:
  // the row's offset, then (once that has come) its items, then their
  // regions (the whole resampling of 3.94M vertices: 0.70–0.76 s before,
  // 0.57–0.59 s after).
  constexpr std::size_t offset_ahead = 24, row_ahead = 16, regions_ahead = 8;
  const auto grow = [&] {
    for (; head < queue.size(); ++head) {
      if (head + offset_ahead < queue.size())
        __builtin_prefetch(&neighbours.offsets[queue[head + offset_ahead]]);
      if (head + row_ahead < queue.size())
        __builtin_prefetch(neighbours.items.data() + neighbours.offsets[queue[head + row_ahead]]);
      if (head + regions_ahead < queue.size())
        for (std::uint32_t u : neighbours[queue[head + regions_ahead]]) __builtin_prefetch(&out.cluster[u]);
      for (std::uint32_t u : neighbours[queue[head]])
        if (out.cluster[u] == no_cluster) out.cluster[u] = out.cluster[queue[head]], queue.push_back(u);
    }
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
  // The queue, which held every vertex, lends its memory to the passes.
  out.mesh.positions.resize(out.representative.size());
  for (std::size_t c = 0; c < out.representative.size(); ++c)
    out.mesh.positions[c] = mesh.positions[out.representative[c]];
  for (int pass = 0; pass < 3; ++pass)
    nearest_seed_pass(mesh, neighbours, out.representative, out.mesh.positions, out.cluster, queue);

  // Triangles across three regions, each once: rotated so that the
  // smallest corner comes first (the orientation kept), sorted, unique.
  // Found in parallel, a block of input triangles each; the sort makes the
  // order they are joined in irrelevant.
  constexpr std::size_t block = 65536;
  std::vector<std::vector<Triangle>> found((mesh.triangle_count() + block - 1) / block);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, found.size(), 1), [&](const auto& range) {
    for (std::size_t b = range.begin(); b != range.end(); ++b)
      for (std::size_t i = b * block; i < std::min(mesh.triangle_count(), (b + 1) * block); ++i) {
        const Triangle& t = mesh.triangles[i];
        Triangle c{out.cluster[t[0]], out.cluster[t[1]], out.cluster[t[2]]};
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
        std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
        found[b].push_back(c);
      }
  });
  std::vector<Triangle>& triangles = out.mesh.triangles;
  for (const auto& part : found) triangles.insert(triangles.end(), part.begin(), part.end());
  tbb::parallel_sort(triangles.begin(), triangles.end());
  triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
  return out;
}

}  // namespace sherd
