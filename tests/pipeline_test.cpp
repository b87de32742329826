// The whole method on shapes whose faces are known: a box has six original
// faces and twelve crease lines, a tube's curved walls stay one face each
// (the cylinder rule), a box with one rough side has exactly that side as
// fracture face and its outline as `outline` lines.
#include "sherd/pipeline.h"

#include "sherd/errors.h"

#include "shapes.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace sherd {
namespace {

std::size_t count_fracture(const SegmentResult& r) {
  std::size_t n = 0;
  for (auto f : r.fracture) n += f;
  return n;
}

bool warns(const SegmentResult& r, const char* what) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const std::string& w) { return w.find(what) != std::string::npos; });
}

std::size_t count_kind(const SegmentResult& r, LineKind kind) {
  std::size_t n = 0;
  for (const auto& line : r.lines) n += line.kind == kind;
  return n;
}

/// Share of vertices whose face is the majority face of their true patch,
/// with each true patch mapped to a different face.
double agreement(const SegmentResult& r, const std::vector<int>& patch, int patches) {
  std::vector<std::map<int, int>> votes(patches);
  for (std::size_t v = 0; v < patch.size(); ++v) ++votes[patch[v]][r.labels.face_of_vertex[v]];
  std::size_t agree = 0;
  std::set<int> used;
  for (const auto& vote : votes) {
    auto best = std::max_element(vote.begin(), vote.end(), [](auto& a, auto& b) { return a.second < b.second; });
    if (!used.insert(best->first).second) return 0;
    agree += best->second;
  }
  return double(agree) / double(patch.size());
}

TEST(Pipeline, BoxHasSixOriginalFacesAndTwelveCreases) {
  auto builder = test::box(2.0, 1.5, 1.0, 0.04);
  const auto patch = builder.patch_of_vertex();
  const SegmentResult r = segment(builder.mesh());
  EXPECT_EQ(r.labels.count, 6);
  EXPECT_EQ(count_fracture(r), 0u);
  EXPECT_EQ(r.lines.size(), 12u);
  EXPECT_EQ(count_kind(r, LineKind::crease), 12u);
  // Crease vertices belong to whichever patch made them first: about 3%.
  EXPECT_GT(agreement(r, patch, 6), 0.95);
}

// The walls are 51 and 36 edge lengths in radius, the rims 15 ℓ wide: the
// walls are one face each only through the cylinder rule, whose seams
// between wall pieces are smooth ((ℓ/R)² = 0.0004 and 0.0008, below the
// smallest automatic ϖ); faces under about 8 ℓ wide read as rough (limits
// noted in bench/README.md).
TEST(Pipeline, TubeWallsStayOneFaceEach) {
  auto builder = test::tube(1.0, 0.7, 1.2, 320);
  const auto patch = builder.patch_of_vertex();
  const SegmentResult r = segment(builder.mesh());
  EXPECT_EQ(r.labels.count, 4);
  EXPECT_EQ(count_fracture(r), 0u);
  EXPECT_GT(agreement(r, patch, 4), 0.95);
}

TEST(Pipeline, TubeSplitsWithoutCylinderRule) {
  auto builder = test::tube(1.0, 0.7, 1.2, 320);
  SegmentParams params;
  params.merging.cylinder_rule = false;
  const SegmentResult r = segment(builder.mesh(), params);
  EXPECT_GT(r.labels.count, 4);
}

/// Whether the face holding most vertices of true patch `p` is fracture.
bool patch_reads_fracture(const SegmentResult& r, const std::vector<int>& patch, int p) {
  std::map<int, int> votes;
  for (std::size_t v = 0; v < patch.size(); ++v)
    if (patch[v] == p) ++votes[r.labels.face_of_vertex[v]];
  const auto best = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) { return a.second < b.second; });
  return r.fracture[best->first] != 0;
}

// Walls 10 and 6 ℓ in radius bend normals by 0.1 and 0.17 rad per edge:
// their bending energy (0.01, 0.03) is far over the smallest automatic ϖ,
// which a fragment with a real break gets, so the paper's measure calls
// the smooth walls fracture there. The normal-fit residual sees surfaces
// that bend evenly and keeps them original at its own smallest ϖ_fit.
// (The rims, 4 ℓ wide between sharp creases, read rough either way: the
// known limit for faces narrower than about 8 ℓ.)
TEST(Pipeline, NarrowTubeWallsAreOriginalByFitResidualOnly) {
  auto builder = test::tube(1.0, 0.6, 1.5, 64);
  const auto patch = builder.patch_of_vertex();
  SegmentParams params;
  params.fit_threshold.fixed = params.fit_threshold.minimum;
  const SegmentResult fit = segment(builder.mesh(), params);
  SegmentParams paper;
  paper.roughness.fit_residual = false;
  paper.threshold.fixed = paper.threshold.minimum;
  const SegmentResult bending = segment(builder.mesh(), paper);
  for (int wall : {0, 1}) {
    EXPECT_FALSE(patch_reads_fracture(fit, patch, wall)) << "wall " << wall;
    EXPECT_TRUE(patch_reads_fracture(bending, patch, wall)) << "wall " << wall;
  }
}

TEST(Pipeline, RoughTopIsTheOneFractureFace) {
  auto builder = test::box_with_rough_top(2.0, 1.5, 1.0, 0.04, 1.0);
  const auto patch = builder.patch_of_vertex();
  const SegmentResult r = segment(builder.mesh());
  ASSERT_EQ(count_fracture(r), 1u);
  EXPECT_EQ(r.labels.count, 6);
  // The fracture face is the top patch.
  std::size_t top = 0, top_fracture = 0;
  for (std::size_t v = 0; v < patch.size(); ++v)
    if (patch[v] == 1) {
      ++top;
      top_fracture += r.fracture[r.labels.face_of_vertex[v]];
    }
  EXPECT_GT(double(top_fracture) / double(top), 0.95);
  // Its outline: four outline lines, the other eight edges creases.
  EXPECT_EQ(count_kind(r, LineKind::outline), 4u);
  EXPECT_EQ(count_kind(r, LineKind::crease), 8u);
}

TEST(Pipeline, ResultsAreDeterministic) {
  auto a = test::box_with_rough_top(1.0, 1.0, 0.5, 0.04, 1.0);
  auto b = test::box_with_rough_top(1.0, 1.0, 0.5, 0.04, 1.0);
  const SegmentResult ra = segment(a.mesh());
  const SegmentResult rb = segment(b.mesh());
  EXPECT_EQ(ra.labels.face_of_vertex, rb.labels.face_of_vertex);
  EXPECT_EQ(ra.fracture, rb.fracture);
}

TEST(Pipeline, ResultDoesNotDependOnInputVertexOrder) {
  auto builder = test::box_with_rough_top(1.0, 1.0, 0.5, 0.04, 1.0);
  const Mesh& mesh = builder.mesh();
  // Reverse the vertex numbering: vertex i of the copy is vertex n-1-i.
  const std::size_t n = mesh.vertex_count();
  Mesh reversed;
  reversed.positions.assign(mesh.positions.rbegin(), mesh.positions.rend());
  for (const Triangle& t : mesh.triangles)
    reversed.triangles.push_back({std::uint32_t(n - 1 - t[0]), std::uint32_t(n - 1 - t[1]), std::uint32_t(n - 1 - t[2])});
  const SegmentResult a = segment(mesh);
  const SegmentResult b = segment(reversed);
  ASSERT_EQ(a.labels.count, b.labels.count);
  // Same partition and types; ids may differ since they follow input order.
  std::map<int, int> same;
  for (std::size_t v = 0; v < n; ++v) {
    const int fa = a.labels.face_of_vertex[v], fb = b.labels.face_of_vertex[n - 1 - v];
    EXPECT_EQ(same.try_emplace(fa, fb).first->second, fb);
    EXPECT_EQ(a.fracture[fa], b.fracture[fb]);
  }
  EXPECT_EQ(a.lines.size(), b.lines.size());
}

/// `a` and `b` side by side in one mesh, b shifted along x by `gap`.
Mesh side_by_side(const Mesh& a, const Mesh& b, float gap) {
  Mesh both = a;
  const auto offset = static_cast<std::uint32_t>(a.vertex_count());
  for (const Vec3& p : b.positions) both.positions.push_back(p + Vec3(gap, 0, 0));
  for (const Triangle& t : b.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return both;
}

TEST(Pipeline, EachPieceIsSegmentedOnItsOwn) {
  // A plain box beside a box with a rough top: alone, the plain box would
  // be all original with the automatic threshold at its floor; in one file
  // its result must not change because of its neighbour.
  const Mesh plain = test::box(2.0, 1.5, 1.0, 0.04).mesh();
  const Mesh rough = test::box_with_rough_top(2.0, 1.5, 1.0, 0.04, 1.0).mesh();
  const SegmentResult alone_plain = segment(plain), alone_rough = segment(rough);
  const SegmentResult both = segment(side_by_side(plain, rough, 5.0f));
  ASSERT_EQ(both.pieces.size(), 2u);
  EXPECT_EQ(both.labels.count, alone_plain.labels.count + alone_rough.labels.count);
  EXPECT_EQ(count_fracture(both), count_fracture(alone_plain) + count_fracture(alone_rough));
  // Vertex by vertex the same faces, up to numbering.
  std::map<int, int> same;
  for (std::size_t v = 0; v < plain.vertex_count(); ++v) {
    const int f = both.labels.face_of_vertex[v];
    EXPECT_EQ(same.try_emplace(f, alone_plain.labels.face_of_vertex[v]).first->second,
              alone_plain.labels.face_of_vertex[v]);
  }
  const std::size_t offset = plain.vertex_count();
  for (std::size_t v = 0; v < rough.vertex_count(); ++v) {
    const int f = both.labels.face_of_vertex[offset + v];
    EXPECT_EQ(same.try_emplace(f, 1000 + alone_rough.labels.face_of_vertex[v]).first->second,
              1000 + alone_rough.labels.face_of_vertex[v]);
    EXPECT_EQ(both.fracture[f], alone_rough.fracture[alone_rough.labels.face_of_vertex[v]]);
  }
}

TEST(Pipeline, TinyLoosePieceIsOneFaceAndSaidSo) {
  Mesh scan = test::box(2.0, 1.5, 1.0, 0.04).mesh();
  const auto first = static_cast<std::uint32_t>(scan.vertex_count());
  for (const Vec3& p : {Vec3(5, 0, 0), Vec3(5.1f, 0, 0), Vec3(5, 0.1f, 0), Vec3(5, 0, 0.1f)})
    scan.positions.push_back(p);
  for (const Triangle& t : std::vector<Triangle>{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}})
    scan.triangles.push_back({first + t[0], first + t[1], first + t[2]});
  const SegmentResult r = segment(scan);
  EXPECT_EQ(r.pieces.size(), 1u);
  EXPECT_EQ(r.small_pieces, 1u);
  EXPECT_EQ(r.labels.count, 7);
  for (std::uint32_t v = first; v < first + 4; ++v) EXPECT_EQ(r.labels.face_of_vertex[v], r.labels.face_of_vertex[first]);
  EXPECT_TRUE(warns(r, "loose piece"));
}

TEST(Pipeline, CoarseMeshIsSaidToBeCoarse) {
  // 8k vertices, under a third of the 30k the method analyses at; 32k not.
  EXPECT_TRUE(warns(segment(test::box(2.0, 1.5, 1.0, 0.04).mesh()), "coarse mesh"));
  EXPECT_FALSE(warns(segment(test::box(2.0, 1.5, 1.0, 0.02).mesh()), "coarse mesh"));
}

TEST(Pipeline, MostlyTinyFacesAreSaidToBeOverSegmented) {
  // Without noise-face merging or smoothing, the rough top falls apart
  // into many faces of a few vertices.
  SegmentParams params;
  params.noise.min_vertices = 1;
  params.smoothing.iterations = 0;
  params.merging.splinter_share = 0;
  const SegmentResult r = segment(test::box_with_rough_top(2.0, 1.5, 1.0, 0.02, 3.0).mesh(), params);
  ASSERT_GE(r.labels.count, 20);
  EXPECT_TRUE(warns(r, "over-segmented"));
  EXPECT_FALSE(warns(segment(test::box_with_rough_top(2.0, 1.5, 1.0, 0.02, 3.0).mesh()), "over-segmented"));
}

// prepare grows the faces for its parameters beside the roughness; a
// segment with other growing parameters must grow them again, as a run
// from scratch does.
TEST(Pipeline, PreparedScanGrowsFacesAgainForOtherGrowingParams) {
  const Mesh mesh = test::box_with_rough_top(2.0, 1.5, 1.0, 0.04, 1.0).mesh();
  const PreparedScan prepared = prepare(mesh);
  SegmentParams narrow;
  narrow.growing.beta = 4;
  const SegmentResult as_prepared = segment(prepared, SegmentParams{});
  const SegmentResult regrown = segment(prepared, narrow);
  const SegmentResult fresh = segment(mesh, narrow);
  ASSERT_NE(regrown.counts.grown_faces, as_prepared.counts.grown_faces);
  EXPECT_EQ(regrown.counts.grown_faces, fresh.counts.grown_faces);
  EXPECT_EQ(regrown.labels.face_of_vertex, fresh.labels.face_of_vertex);
  EXPECT_EQ(regrown.fracture, fresh.fracture);
  EXPECT_EQ(as_prepared.labels.face_of_vertex, segment(mesh).labels.face_of_vertex);
}

TEST(Pipeline, PreparedScanRejectsOtherSmoothing) {
  auto builder = test::box(1.0, 1.0, 1.0, 0.1);
  const PreparedScan prepared = prepare(builder.mesh());
  SegmentParams params;
  params.smoothing.iterations = 5;
  EXPECT_THROW((void)segment(prepared, params), InvalidParams);
}

}  // namespace
}  // namespace sherd
