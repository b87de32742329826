// Welding and orientation for the analysis, on meshes whose repaired form is
// known exactly: the 12-triangle cube with its own corners per triangle welds
// to its 8 vertices; a finely triangulated box with a rough top, unwelded per
// triangle or split along its sides (texture seams), segments into the same
// six faces as when welded; with half its triangles flipped it is turned back
// into exactly the box, and so is the box turned inside out; an open sheet
// keeps the orientation most of its triangles had.
#include "sherd/input_repair.h"
#include "sherd/vertex_order.h"

#include "sherd/pipeline.h"

#include "shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

namespace sherd {
namespace {

/// `mesh` with every triangle carrying its own three corners.
Mesh own_corners(const Mesh& mesh) {
  Mesh out;
  for (const Triangle& t : mesh.triangles) {
    const auto first = static_cast<std::uint32_t>(out.positions.size());
    for (const std::uint32_t c : t) out.positions.push_back(mesh.positions[c]);
    out.triangles.push_back({first, first + 1, first + 2});
  }
  return out;
}

/// A box mesh split along its six sides, as a textured export splits it
/// along texture seams: a vertex gets one copy per side it lies on. A
/// triangle's side is the axis and sign of its normal.
Mesh split_sides(const Mesh& mesh) {
  Mesh out;
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> copy;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 normal =
        (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    int axis = 0;
    normal.cwiseAbs().maxCoeff(&axis);
    const int side = 2 * axis + (normal[axis] > 0);
    Triangle split;
    for (int k = 0; k < 3; ++k) {
      const auto [it, inserted] = copy.try_emplace({t[k], side}, static_cast<std::uint32_t>(out.positions.size()));
      if (inserted) out.positions.push_back(mesh.positions[t[k]]);
      split[k] = it->second;
    }
    out.triangles.push_back(split);
  }
  return out;
}

/// `mesh` with triangle t turned over where `turn(t)`.
template <class Turn>
Mesh flipped(Mesh mesh, Turn turn) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    if (turn(t)) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  return mesh;
}

std::size_t count_fracture(const SegmentResult& r) {
  std::size_t n = 0;
  for (auto f : r.fracture) n += f;
  return n;
}

TEST(InputRepair, CubeWhoseTrianglesCarryTheirOwnCornersWeldsToEightVertices) {
  const Mesh cube = test::box(1.0, 1.0, 1.0, 1.0).mesh();
  ASSERT_EQ(cube.vertex_count(), 8u);
  ASSERT_EQ(cube.triangle_count(), 12u);
  Mesh loose = own_corners(cube);
  loose.positions.push_back(cube.positions[0]);  // unreferenced: not welded
  const RepairedMesh welded = weld_coincident_vertices(loose);
  EXPECT_EQ(welded.welded_vertices, 36u - 8u);
  ASSERT_EQ(welded.mesh.vertex_count(), 8u + 1u);
  EXPECT_EQ(welded.analysis_vertex.back(), 8u);
  for (std::size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(welded.analysis_vertex[3 * t + k], welded.mesh.triangles[t][k]);
      EXPECT_EQ(welded.mesh.positions[welded.mesh.triangles[t][k]], cube.positions[cube.triangles[t][k]]);
    }
  // Welding leaves orientation alone; the cube is closed and outward already.
  Mesh oriented = welded.mesh;
  EXPECT_EQ(orient_consistently(oriented), 0u);
  EXPECT_EQ(oriented.triangles, welded.mesh.triangles);
}

TEST(InputRepair, CopiesWeldInACellCrowdedByAFarAwayTriangle) {
  // A triangle 10^6 away makes the Morton cells larger than the cube: all
  // 36 corner copies share one cell, more than are compared pairwise, and
  // are welded by sorting the cell.
  const Mesh cube = test::box(1.0, 1.0, 1.0, 1.0).mesh();
  Mesh loose = own_corners(cube);
  const auto far = static_cast<std::uint32_t>(loose.vertex_count());
  for (float x : {1e6f, 1e6f + 1, 1e6f}) loose.positions.push_back(Vec3(x, x == 1e6f ? 0.0f : 1.0f, 0.0f));
  loose.positions[far + 2].y() = 1.0f, loose.positions[far + 2].z() = 1.0f;
  loose.triangles.push_back({far, far + 1, far + 2});
  const VertexOrder order = spatial_order(loose);
  ASSERT_FALSE(order.shared_cells.empty());
  ASSERT_GE(order.shared_cells.front()[1] - order.shared_cells.front()[0], 36u);  // one cell, beyond pairwise
  const RepairedMesh welded = weld_coincident_vertices(loose);
  EXPECT_EQ(welded.welded_vertices, 36u - 8u);
  ASSERT_EQ(welded.mesh.vertex_count(), 8u + 3u);
  for (std::size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(welded.mesh.positions[welded.mesh.triangles[t][k]], cube.positions[cube.triangles[t][k]]);
  // Numbered by first appearance: the first copy of each corner keeps the
  // lowest number, and the far triangle's corners come last.
  for (std::size_t v = 1; v < 36; ++v)
    EXPECT_LE(welded.analysis_vertex[v], *std::max_element(welded.analysis_vertex.begin(), welded.analysis_vertex.begin() + v) + 1);
  EXPECT_EQ(welded.mesh.triangles.back(), (Triangle{8, 9, 10}));
}

TEST(InputRepair, MeshWithoutCoincidentVerticesWeldsInPlaceUnchanged) {
  Mesh box = test::box(1.0, 1.0, 1.0, 0.25).mesh();
  box.positions[0].x() = -0.0f;  // a lone −0 is still its own position, made +0
  const Mesh before = box;
  const Vec3* storage = box.positions.data();
  const RepairedMesh welded = weld_coincident_vertices(std::move(box));
  EXPECT_EQ(welded.welded_vertices, 0u);
  EXPECT_TRUE(welded.analysis_vertex.empty());
  EXPECT_EQ(welded.mesh.positions.data(), storage);  // no copy
  EXPECT_EQ(welded.mesh.triangles, before.triangles);
  EXPECT_EQ(welded.mesh.positions, before.positions);
  EXPECT_FALSE(std::signbit(welded.mesh.positions[0].x()));
}

TEST(InputRepair, UnweldedBoxSegmentsIntoTheSixFacesOfTheWeldedBox) {
  const Mesh box = test::box_with_rough_top(1.0, 0.8, 0.5, 0.04, 1.0).mesh();
  const SegmentResult reference = segment(box);
  ASSERT_EQ(reference.labels.count, 6);
  ASSERT_EQ(count_fracture(reference), 1u);
  for (const Mesh& loose : {own_corners(box), split_sides(box)}) {
    const SegmentResult r = segment(loose);
    EXPECT_EQ(r.welded_vertices, loose.vertex_count() - box.vertex_count());
    EXPECT_EQ(r.labels.count, 6);
    EXPECT_EQ(count_fracture(r), 1u);
    // Every input vertex is labelled, copies at one position alike, and the
    // lines run over input vertices.
    ASSERT_EQ(r.labels.face_of_vertex.size(), loose.vertex_count());
    std::map<std::tuple<float, float, float>, std::int32_t> face_at;
    for (std::size_t v = 0; v < loose.vertex_count(); ++v) {
      const Vec3& p = loose.positions[v];
      const auto [it, inserted] = face_at.try_emplace({p.x(), p.y(), p.z()}, r.labels.face_of_vertex[v]);
      EXPECT_EQ(it->second, r.labels.face_of_vertex[v]) << "vertex " << v;
    }
    std::size_t counted = 0;
    for (const FaceDescriptor& face : r.faces) counted += face.vertex_count;
    EXPECT_EQ(counted, loose.vertex_count());
    for (const EdgeLine& line : r.lines)
      for (const std::uint32_t v : line.vertices) EXPECT_LT(v, loose.vertex_count());
  }
}

TEST(InputRepair, BoxWithHalfItsTrianglesFlippedIsTheBoxAgain) {
  const Mesh box = test::box_with_rough_top(1.0, 0.8, 0.5, 0.04, 1.0).mesh();
  Mesh mixed = flipped(box, [](std::size_t t) { return t % 2 == 1; });
  EXPECT_EQ(orient_consistently(mixed), box.triangle_count() / 2);
  EXPECT_EQ(mixed.triangles, box.triangles);
  const SegmentResult reference = segment(box);
  const SegmentResult r = segment(flipped(box, [](std::size_t t) { return t % 2 == 1; }));
  EXPECT_EQ(r.flipped_triangles, box.triangle_count() / 2);
  EXPECT_EQ(r.labels.face_of_vertex, reference.labels.face_of_vertex);
  EXPECT_EQ(r.fracture, reference.fracture);
}

/// Two boxes in one mesh, the second (triangles from half on) inside out.
Mesh box_and_inside_out_box(std::size_t& half) {
  Mesh two = test::box(1.0, 1.0, 1.0, 0.25).mesh();
  half = two.triangle_count();
  const Mesh original = two;
  for (std::size_t t = 0; t < half; ++t) {
    Triangle copy = original.triangles[t];
    for (std::uint32_t& c : copy) c += static_cast<std::uint32_t>(original.vertex_count());
    two.triangles.push_back({copy[0], copy[2], copy[1]});
  }
  for (const Vec3& p : original.positions) two.positions.push_back(p + Vec3(3, 0, 0));
  return two;
}

TEST(InputRepair, ClosedPiecesTurnOutwardEachOnItsOwn) {
  // Only the box inside out turns.
  std::size_t half = 0;
  Mesh two = box_and_inside_out_box(half);
  const Mesh expected = flipped(two, [&](std::size_t t) { return t >= half; });
  EXPECT_EQ(orient_consistently(two), half);
  EXPECT_EQ(two.triangles, expected.triangles);
}

TEST(InputRepair, ClosedPiecesTurnOutwardAlsoWhenATriangleDisagrees) {
  // As above, with one triangle of the first box flipped as well: the
  // pieces are found by the search instead (no longer every edge agrees),
  // with the same result.
  std::size_t half = 0;
  const Mesh two = box_and_inside_out_box(half);
  const Mesh expected = flipped(two, [&](std::size_t t) { return t >= half; });
  Mesh mixed = flipped(two, [](std::size_t t) { return t == 5; });
  EXPECT_EQ(orient_consistently(mixed), half + 1);
  EXPECT_EQ(mixed.triangles, expected.triangles);
}

TEST(InputRepair, OpenSheetKeepsTheOrientationMostOfItsTrianglesHad) {
  Mesh sheet = test::box(1.0, 1.0, 1.0, 0.1).mesh();
  sheet.triangles.resize(2 * 10 * 10);  // the −z side only: open
  const std::size_t count = sheet.triangle_count();
  Mesh third = flipped(sheet, [](std::size_t t) { return t % 3 == 0; });
  EXPECT_EQ(orient_consistently(third), count / 3 + 1);  // t = 0, 3, ..., 198
  EXPECT_EQ(third.triangles, sheet.triangles);
  Mesh most = flipped(sheet, [](std::size_t t) { return t % 3 != 0; });
  EXPECT_EQ(orient_consistently(most), count / 3 + 1);
  EXPECT_EQ(most.triangles, flipped(sheet, [](std::size_t) { return true; }).triangles);
}

}  // namespace
}  // namespace sherd
