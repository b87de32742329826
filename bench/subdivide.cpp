// Makes a real scan finer, for the resolution sweep: every triangle is split
// into four at its edge midpoints LEVELS times (about 4^LEVELS times the
// vertices), then every vertex moves along its normal by Gaussian noise of
// standard deviation NOISE times the input's mean edge length — a length of
// the surface, the same at every level, as a finer scan of the same sherd
// would carry. Labels (gt_facet, gt_fracture) follow: a midpoint takes the
// label of its lower-numbered end, so a true seam stays a row of edges.
// Vertices and triangles are shuffled, as scans arrive.
//
//   sherd_bench_subdivide IN.ply OUT.ply LEVELS [NOISE=0.05] [SEED=1]
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_mesh.h"
#include "sherd/normals.h"

#include <fmt/core.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>

namespace {

using namespace sherd;

struct Labelled {
  Mesh mesh;
  std::vector<std::int32_t> facet;
  std::vector<std::uint8_t> fracture;
};

/// One level of midpoint subdivision.
Labelled split(const Labelled& in) {
  Labelled out = in;
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(in.mesh.triangle_count() * 2);
  const auto middle = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(out.mesh.positions.size()));
    if (inserted) {
      out.mesh.positions.push_back(0.5f * (in.mesh.positions[a] + in.mesh.positions[b]));
      const std::uint32_t lower = std::min(a, b);
      if (!in.facet.empty()) out.facet.push_back(in.facet[lower]), out.fracture.push_back(in.fracture[lower]);
    }
    return it->second;
  };
  out.mesh.triangles.clear();
  for (const Triangle& t : in.mesh.triangles) {
    const std::uint32_t ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
    out.mesh.triangles.push_back({t[0], ab, ca});
    out.mesh.triangles.push_back({ab, t[1], bc});
    out.mesh.triangles.push_back({ca, bc, t[2]});
    out.mesh.triangles.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: sherd_bench_subdivide IN OUT.ply LEVELS [NOISE=0.05] [SEED=1]\n");
    return 2;
  }
  const LoadedMesh loaded = read_mesh(argv[1]);
  const int levels = std::stoi(argv[3]);
  const double noise = argc > 4 ? std::stod(argv[4]) : 0.05;
  std::mt19937_64 random(argc > 5 ? std::stoull(argv[5]) : 1);
  Labelled m{loaded.mesh, {}, {}};
  const auto property = [&](const char* name) { return loaded.vertex_properties.find(name); };
  if (property("gt_facet") != loaded.vertex_properties.end()) {
    for (double f : property("gt_facet")->second) m.facet.push_back(static_cast<std::int32_t>(f));
    for (double f : property("gt_fracture")->second) m.fracture.push_back(static_cast<std::uint8_t>(f));
  }
  const double sigma = noise * mean_edge_length(m.mesh, vertex_neighbours(m.mesh));
  for (int level = 0; level < levels; ++level) m = split(m);

  const std::vector<Vec3> normals =
      vertex_normals(m.mesh.positions, m.mesh.triangles, vertex_triangles(m.mesh));
  std::normal_distribution<double> gaussian(0.0, sigma);
  for (std::size_t v = 0; v < m.mesh.vertex_count(); ++v)
    m.mesh.positions[v] += static_cast<float>(gaussian(random)) * normals[v];

  // Shuffle vertices and triangles.
  const std::size_t n = m.mesh.vertex_count();
  std::vector<std::uint32_t> order(n), place(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), random);
  Labelled shuffled;
  shuffled.mesh.positions.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    place[order[i]] = i;
    shuffled.mesh.positions[i] = m.mesh.positions[order[i]];
    if (!m.facet.empty()) shuffled.facet.push_back(m.facet[order[i]]), shuffled.fracture.push_back(m.fracture[order[i]]);
  }
  for (const Triangle& t : m.mesh.triangles) shuffled.mesh.triangles.push_back({place[t[0]], place[t[1]], place[t[2]]});
  std::shuffle(shuffled.mesh.triangles.begin(), shuffled.mesh.triangles.end(), random);

  std::vector<PlyVertexProperty> properties;
  if (!shuffled.facet.empty()) {
    properties.push_back({"gt_facet", std::span<const std::int32_t>(shuffled.facet)});
    properties.push_back({"gt_fracture", std::span<const std::uint8_t>(shuffled.fracture)});
  }
  write_ply(argv[2], shuffled.mesh, properties);
  fmt::print("{}: {} vertices, {} triangles, noise {:.3g}\n", argv[2], n, shuffled.mesh.triangle_count(), sigma);
  return 0;
}
