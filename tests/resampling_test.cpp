// The analysis resolution: a fine mesh resampled to about the wanted number
// of vertices, as a clean, nearly uniform triangulation whose regions are
// patches of the input; and the whole method giving the same faces on the
// same shape sampled four times more finely.
#include "sherd/pipeline.h"
#include "sherd/resampling.h"

#include "shapes.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <map>

namespace sherd {
namespace {

// Box 2 × 1.5 × 1 at spacing 0.01: about 130k vertices.
constexpr double kFine = 0.01;

TEST(Resampling, FineBoxComesOutNearTheWantedSize) {
  const Mesh fine = test::box(2.0, 1.5, 1.0, kFine).mesh();
  const ResampledMesh r = resample(fine, vertex_neighbours(fine), 20000);
  EXPECT_GT(r.mesh.vertex_count(), 16000u);
  EXPECT_LT(r.mesh.vertex_count(), 25000u);
  // Its mean edge is that of a uniform mesh of its size, and it is closed:
  // almost every edge has two triangles.
  const Csr rings = vertex_neighbours(r.mesh);
  const double expected = uniform_edge_length(surface_area(fine), r.mesh.vertex_count());
  EXPECT_NEAR(mean_edge_length(r.mesh, rings) / expected, 1.0, 0.2);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const Triangle& t : r.mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  std::size_t two = 0;
  for (const auto& [edge, count] : uses) two += count == 2;
  EXPECT_GT(double(two) / double(uses.size()), 0.99);
  // Every vertex has a region; every region is represented by one of its own.
  for (std::uint32_t c : r.cluster) ASSERT_LT(c, r.mesh.vertex_count());
  for (std::uint32_t c = 0; c < r.mesh.vertex_count(); ++c) EXPECT_EQ(r.cluster[r.representative[c]], c);
  for (std::uint32_t c = 0; c < r.mesh.vertex_count(); ++c)
    EXPECT_EQ(r.mesh.positions[c], fine.positions[r.representative[c]]);
}

TEST(Resampling, SameRegionsOnOneThreadAsOnMany) {
  // About 520k vertices: the passes to the nearest seed run in several
  // blocks at once on many threads, and as one sequential loop on one.
  const Mesh fine = test::box_with_rough_top(2.0, 1.5, 1.0, 0.005, 1.0).mesh();
  const Csr rings = vertex_neighbours(fine);
  ResampledMesh one, many;
  tbb::task_arena(1).execute([&] { one = resample(fine, rings, 30000); });
  tbb::task_arena(8).execute([&] { many = resample(fine, rings, 30000); });
  EXPECT_EQ(one.cluster, many.cluster);
  EXPECT_EQ(one.representative, many.representative);
  EXPECT_EQ(one.mesh.triangles, many.mesh.triangles);
}

TEST(Resampling, UniformEdgeLengthOfAKnownMesh) {
  // 2 triangles per vertex, each equilateral of side 1: area √3/2 per vertex.
  EXPECT_NEAR(uniform_edge_length(1000 * std::sqrt(3.0) / 2, 1000), 1.0, 1e-12);
}

TEST(Resampling, FineBoxIsStillSixOriginalFacesAndTwelveCreases) {
  const SegmentResult r = segment(test::box(2.0, 1.5, 1.0, kFine).mesh());
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_TRUE(r.pieces[0].resampled);
  EXPECT_EQ(r.labels.count, 6);
  EXPECT_EQ(std::count(r.fracture.begin(), r.fracture.end(), 1), 0);
  EXPECT_EQ(r.lines.size(), 12u);
  for (std::int32_t f : r.labels.face_of_vertex) ASSERT_GE(f, 0);
}

/// Share of the top patch's vertices on fracture faces, and of the other
/// patches' on original ones.
std::pair<double, double> top_reads(const SegmentResult& r, const std::vector<int>& patch) {
  std::size_t top = 0, top_fracture = 0, sides = 0, sides_original = 0;
  for (std::size_t v = 0; v < patch.size(); ++v) {
    const bool fracture = r.fracture[r.labels.face_of_vertex[v]] != 0;
    if (patch[v] == 1) ++top, top_fracture += fracture;
    else ++sides, sides_original += !fracture;
  }
  return {double(top_fracture) / double(top), double(sides_original) / double(sides)};
}

TEST(Resampling, SameBreakAtFourTimesTheResolutionReadsTheSame) {
  // One break (waves and noise in lengths of 0.04) sampled at 0.04 and at
  // 0.01, analysed at 8k vertices: the coarse box (8k) as it is, the fine
  // one (130k) resampled.
  auto coarse = test::box_with_rough_top(2.0, 1.5, 1.0, 0.04, 1.0, 7, 0.04);
  auto fine = test::box_with_rough_top(2.0, 1.5, 1.0, kFine, 1.0, 7, 0.04);
  SegmentParams params;
  params.resampling.analysis_vertices = 8000;
  const SegmentResult a = segment(coarse.mesh(), params);
  const SegmentResult b = segment(fine.mesh(), params);
  EXPECT_FALSE(a.pieces[0].resampled);
  EXPECT_TRUE(b.pieces[0].resampled);
  for (const SegmentResult* r : {&a, &b}) {
    SCOPED_TRACE(r == &a ? "at 0.04" : "at 0.01");
    EXPECT_EQ(std::count(r->fracture.begin(), r->fracture.end(), 1), 1);
    EXPECT_EQ(r->labels.count, 6);
    // One line per edge of the box, the top's four outlines and eight
    // creases, at both resolutions: carried-back faces leave no islands or
    // broken seams. (Where three faces meet at a corner a line of two
    // vertices can split off; the resampled box has one, as without the
    // seam votes.)
    EXPECT_EQ(std::count_if(r->lines.begin(), r->lines.end(), [](const EdgeLine& l) { return l.vertices.size() > 2; }),
              12);
  }
  const auto [top_a, sides_a] = top_reads(a, coarse.patch_of_vertex());
  const auto [top_b, sides_b] = top_reads(b, fine.patch_of_vertex());
  EXPECT_GT(top_a, 0.95);
  EXPECT_GT(top_b, 0.95);
  EXPECT_GT(sides_a, 0.97);
  EXPECT_GT(sides_b, 0.97);
}

TEST(Resampling, AnalysisVerticesSetTheScale) {
  const Mesh fine = test::box(2.0, 1.5, 1.0, kFine).mesh();
  SegmentParams coarse, finer;
  coarse.resampling.analysis_vertices = 10000;
  finer.resampling.analysis_vertices = 40000;
  const SegmentResult a = segment(fine, coarse), b = segment(fine, finer);
  // Four times the vertices: half the analysis edge length.
  EXPECT_NEAR(b.analysis_edge / a.analysis_edge, 0.5, 0.08);
  EXPECT_EQ(a.labels.count, 6);
  EXPECT_EQ(b.labels.count, 6);
}

}  // namespace
}  // namespace sherd
