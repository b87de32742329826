// The synthetic ground truth: every object gives a closed, manifold, single
// piece whose labels are complete, consecutive and connected per facet; the
// generator is deterministic; noise and abrasion change what they should and
// nothing else.
#include "sherd/synth.h"

#include "sherd/errors.h"
#include "sherd/io/write_mesh.h"
#include "sherd/mesh.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace sherd {
namespace {

constexpr std::size_t kVertices = 6000;

SynthParams params_for(SynthObject object, std::uint64_t seed = 7) {
  SynthParams p;
  p.object = object;
  p.seed = seed;
  p.target_vertices = kVertices;
  return p;
}

/// Every undirected edge is used by exactly two triangles, once in each direction.
bool closed_manifold(const Mesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end() || twin->second != 1) return false;
  }
  return true;
}

/// Connected components of the vertices among `members` (all when empty).
int components(const Csr& neighbours, const std::vector<std::uint8_t>& members) {
  std::vector<std::uint8_t> seen(neighbours.rows(), 0);
  int count = 0;
  for (std::uint32_t s = 0; s < neighbours.rows(); ++s) {
    if (seen[s] || !members[s]) continue;
    ++count;
    std::vector<std::uint32_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::uint32_t u : neighbours[v])
        if (!seen[u] && members[u]) {
          seen[u] = 1;
          stack.push_back(u);
        }
    }
  }
  return count;
}

/// Angles in degrees between the normals of the two triangles of each edge,
/// for the edges whose two triangles pass `keep`.
template <typename Keep>
std::vector<double> dihedrals(const Mesh& mesh, Keep keep) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> first;
  std::vector<double> angles;
  const auto normal = [&](const Triangle& t) {
    return (mesh.positions[t[1]] - mesh.positions[t[0]])
        .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
        .normalized();
  };
  for (std::uint32_t i = 0; i < mesh.triangle_count(); ++i) {
    const Triangle& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = first.emplace(std::minmax(t[k], t[(k + 1) % 3]), i);
      if (fresh || !keep(t) || !keep(mesh.triangles[it->second])) continue;
      const double c = std::clamp(normal(t).dot(normal(mesh.triangles[it->second])), -1.0f, 1.0f);
      angles.push_back(std::acos(c) * 180 / std::numbers::pi);
    }
  }
  return angles;
}

/// Edges between triangles of original vertices only (where the creases
/// between original surfaces are, away from the rough break surfaces) whose
/// triangles turn by more than 50°. A count rather than the largest angle:
/// OpenVDB leaves a few slivers whose angles mean nothing.
std::size_t sharp_original_edges(const SynthFragment& f) {
  const auto original = [&](const Triangle& t) {
    return !f.gt_fracture[t[0]] && !f.gt_fracture[t[1]] && !f.gt_fracture[t[2]];
  };
  const std::vector<double> angles = dihedrals(f.mesh, original);
  return static_cast<std::size_t>(
      std::count_if(angles.begin(), angles.end(), [](double a) { return a > 50; }));
}

/// Whether two original facets share an edge.
bool has_original_crease(const SynthFragment& f) {
  for (const Triangle& t : f.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (!f.gt_fracture[a] && !f.gt_fracture[b] && f.gt_facet[a] != f.gt_facet[b]) return true;
    }
  return false;
}

class SynthObjects : public ::testing::TestWithParam<SynthObject> {};

TEST_P(SynthObjects, FragmentIsOneClosedManifoldPieceWithCompleteLabels) {
  const SynthFragment f = make_fragment(params_for(GetParam()));
  const Mesh& m = f.mesh;
  const std::size_t n = m.vertex_count();
  ASSERT_GT(n, 0u);
  EXPECT_NEAR(static_cast<double>(n), static_cast<double>(kVertices), 0.3 * kVertices);
  EXPECT_TRUE(closed_manifold(m));
  const Csr neighbours = vertex_neighbours(m);
  EXPECT_EQ(components(neighbours, std::vector<std::uint8_t>(n, 1)), 1);

  for (const Vec3& p : m.positions) ASSERT_TRUE(p.allFinite());
  for (const Triangle& t : m.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    EXPECT_GT((m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm(),
              0.0f);
  }

  ASSERT_EQ(f.gt_facet.size(), n);
  ASSERT_EQ(f.gt_fracture.size(), n);
  const auto facets = static_cast<std::int32_t>(f.facets.size());
  std::vector<std::size_t> count(f.facets.size(), 0);
  for (std::size_t v = 0; v < n; ++v) {
    ASSERT_GE(f.gt_facet[v], 0);
    ASSERT_LT(f.gt_facet[v], facets);
    ++count[f.gt_facet[v]];
    EXPECT_EQ(f.gt_fracture[v], f.facets[f.gt_facet[v]].fracture ? 1 : 0);
  }
  int original = 0, fracture = 0;
  std::set<std::string> names;
  for (std::int32_t id = 0; id < facets; ++id) {
    const SynthFacet& facet = f.facets[id];
    EXPECT_EQ(count[id], facet.vertex_count) << facet.name;
    EXPECT_GE(facet.vertex_count, SynthParams{}.min_facet_vertices) << facet.name;
    EXPECT_TRUE(names.insert(facet.name).second) << facet.name;
    (facet.fracture ? fracture : original) += 1;
    if (id > 0 && !facet.fracture) {
      EXPECT_FALSE(f.facets[id - 1].fracture) << "original facets come first";
    }
    std::vector<std::uint8_t> members(n, 0);
    for (std::size_t v = 0; v < n; ++v) members[v] = f.gt_facet[v] == id;
    EXPECT_EQ(components(neighbours, members), 1) << facet.name;
  }
  EXPECT_GE(original, 1);
  EXPECT_GE(fracture, 1);

  // Folded triangles (neighbours turned by more than 120°) are rare.
  const std::vector<double> angles = dihedrals(m, [](const Triangle&) { return true; });
  const auto folds = std::count_if(angles.begin(), angles.end(), [](double a) { return a > 120; });
  EXPECT_LE(static_cast<double>(folds), 1e-3 * static_cast<double>(angles.size()));
  if (GetParam() == SynthObject::brick) {
    EXPECT_LE(original, 6);
  }
  if (GetParam() == SynthObject::organic) {
    EXPECT_EQ(original, 1);
  }
}

TEST_P(SynthObjects, SameSeedSameFragmentOtherSeedOther) {
  SynthParams p = params_for(GetParam());
  p.noise_amplitude = 0.2;
  p.irregular = true;
  const SynthFragment a = make_fragment(p);
  const SynthFragment b = make_fragment(p);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.gt_facet, b.gt_facet);
  EXPECT_EQ(a.gt_fracture, b.gt_fracture);
  p.seed += 1;
  const SynthFragment c = make_fragment(p);
  EXPECT_NE(a.mesh.positions, c.mesh.positions);
}

TEST(Synth, OneThreadGivesTheSameFragment) {
  SynthParams p = params_for(SynthObject::organic);
  p.abrasion_radius = 2;
  p.irregular = true;
  const SynthFragment parallel = make_fragment(p);
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const SynthFragment serial = make_fragment(p);
  EXPECT_EQ(parallel.mesh.positions, serial.mesh.positions);
  EXPECT_EQ(parallel.mesh.triangles, serial.mesh.triangles);
  EXPECT_EQ(parallel.gt_facet, serial.gt_facet);
}

INSTANTIATE_TEST_SUITE_P(Synth, SynthObjects, ::testing::ValuesIn(all_synth_objects()),
                         [](const ::testing::TestParamInfo<SynthObject>& param) {
                           return std::string(to_string(param.param));
                         });

TEST(Synth, NoiseMovesVerticesButKeepsTopologyAndLabels) {
  SynthParams p = params_for(SynthObject::pot);
  p.reference_vertices = p.target_vertices;  // noise in ℓ of this mesh
  const SynthFragment clean = make_fragment(p);
  p.noise_amplitude = 0.2;
  const SynthFragment noisy = make_fragment(p);
  EXPECT_EQ(clean.mesh.triangles, noisy.mesh.triangles);
  EXPECT_EQ(clean.gt_facet, noisy.gt_facet);
  EXPECT_EQ(clean.gt_fracture, noisy.gt_fracture);
  ASSERT_EQ(clean.mesh.vertex_count(), noisy.mesh.vertex_count());
  double sum = 0;
  for (std::size_t v = 0; v < clean.mesh.vertex_count(); ++v)
    sum += (clean.mesh.positions[v] - noisy.mesh.positions[v]).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(clean.mesh.vertex_count()));
  EXPECT_NEAR(rms / clean.mean_edge_length, 0.2, 0.03);
}

TEST(Synth, AbrasionRoundsTheBrickCreases) {
  // A brick fragment that keeps a crease between two box faces.
  SynthParams p = params_for(SynthObject::brick);
  SynthFragment sharp = make_fragment(p);
  while (!has_original_crease(sharp) && p.seed < 40) {
    ++p.seed;
    sharp = make_fragment(p);
  }
  ASSERT_TRUE(has_original_crease(sharp));
  p.reference_vertices = p.target_vertices;  // abrasion in ℓ of this mesh
  p.abrasion_radius = 3;
  const SynthFragment round = make_fragment(p);
  EXPECT_TRUE(closed_manifold(round.mesh));
  EXPECT_GE(sharp_original_edges(sharp), 20u);
  EXPECT_LE(sharp_original_edges(round), 5u);
  EXPECT_NEAR(round.abrasion_length / round.mean_edge_length, 3.0, 0.5);
}

TEST(Synth, OneSeedIsOnePhysicalFragmentAtAnyResolution) {
  // Abrasion and noise are lengths of the fragment, not of its mesh: four
  // times the vertices halve ℓ but keep the rounding radius and the noise.
  SynthParams p = params_for(SynthObject::brick);
  p.reference_vertices = 6000;
  p.abrasion_radius = 2;
  const SynthFragment coarse = make_fragment(p);
  p.target_vertices *= 4;
  const SynthFragment fine = make_fragment(p);
  EXPECT_NEAR(fine.mean_edge_length / coarse.mean_edge_length, 0.5, 0.06);
  EXPECT_NEAR(fine.abrasion_length / coarse.abrasion_length, 1.0, 0.05);
}

TEST(Synth, OneSeedHasTheSameFacetsAtAnyResolution) {
  // The smallest facet is a size of the fragment too: min_facet_vertices at
  // the reference resolution. This abraded brick (the CLI's brick_abraded_2
  // of seed 7) has 8 facets at the reference 6000 vertices; counted in the
  // mesh's own vertices, at 24000 a sliver of 15 vertices where a break meets
  // a rounded crease was a ninth.
  SynthParams p = params_for(SynthObject::brick, 56000170);
  p.reference_vertices = 6000;
  p.abrasion_radius = 2.5;
  const SynthFragment coarse = make_fragment(p);
  p.target_vertices *= 4;
  const SynthFragment fine = make_fragment(p);
  EXPECT_EQ(coarse.facets.size(), 8u);
  EXPECT_EQ(fine.facets.size(), coarse.facets.size());
  const double finer = static_cast<double>(fine.mesh.vertex_count()) / 6000.0;
  for (const SynthFacet& facet : fine.facets)
    EXPECT_GE(static_cast<double>(facet.vertex_count), std::ceil(10 * finer)) << facet.name;
}

TEST(Synth, IrregularTriangulationVariesValencesAndStaysManifold) {
  SynthParams p = params_for(SynthObject::bowl);
  const auto valence_spread = [](const Mesh& m) {
    const Csr n = vertex_neighbours(m);
    std::set<std::uint32_t> valences;
    for (std::size_t v = 0; v < n.rows(); ++v) valences.insert(n.degree(v));
    return valences.size();
  };
  const SynthFragment regular = make_fragment(p);
  p.irregular = true;
  const SynthFragment irregular = make_fragment(p);
  EXPECT_TRUE(closed_manifold(irregular.mesh));
  EXPECT_NEAR(static_cast<double>(irregular.mesh.vertex_count()), static_cast<double>(kVertices),
              0.3 * kVertices);
  EXPECT_GT(valence_spread(irregular.mesh), valence_spread(regular.mesh));
}

TEST(Synth, WrittenFilesAreByteIdentical) {
  const auto dir = std::filesystem::temp_directory_path() / "sherd_synth_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::filesystem::path& path) {
    const SynthFragment g = make_fragment(params_for(SynthObject::slab));
    const std::vector<PlyVertexProperty> props{{"gt_facet", std::span<const std::int32_t>(g.gt_facet)},
                                               {"gt_fracture", std::span<const std::uint8_t>(g.gt_fracture)}};
    write_ply(path, g.mesh, props);
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = write(dir / "a.ply");
  const std::string b = write(dir / "b.ply");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(dir);
}

TEST(Synth, CommandWritesTheSameFilesTwice) {
  if (!std::filesystem::exists(SHERD_CLI)) GTEST_SKIP() << "the sherd CLI is not built";
  const auto dir = std::filesystem::temp_directory_path() / "sherd_synth_cli_test";
  std::filesystem::remove_all(dir);
  const auto run = [&](const std::string& out) {
    const std::string command = std::string(SHERD_CLI) + " synth -o " + (dir / out).string() +
                                " --objects brick,organic --levels clean,noisy --vertices 3000 --seed 5";
    EXPECT_EQ(std::system((command + " > /dev/null").c_str()), 0) << command;
  };
  run("a");
  run("b");
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "a")) {
    ++files;
    EXPECT_EQ(read(entry.path()), read(dir / "b" / entry.path().filename())) << entry.path();
  }
  EXPECT_EQ(files, 5);  // 2 objects × 2 levels, and the manifest
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "brick_noisy_0.ply"));
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "manifest.json"));
  std::filesystem::remove_all(dir);
}

TEST(Synth, RejectsParametersOutOfRange) {
  SynthParams p;
  p.target_vertices = 10;
  EXPECT_THROW((void)make_fragment(p), InvalidParams);
  p = SynthParams{};
  p.sites = 1;
  EXPECT_THROW((void)make_fragment(p), InvalidParams);
  p = SynthParams{};
  p.noise_amplitude = -1;
  EXPECT_THROW((void)make_fragment(p), InvalidParams);
}

}  // namespace
}  // namespace sherd
