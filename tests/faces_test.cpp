// The per-face helpers several stages share (faces.h), on grids
// (tests/grids.h) whose neighbours are at offsets (±1,0), (0,±1), (1,1),
// (−1,−1), so that each answer follows by hand.
#include "sherd/faces.h"

#include "grids.h"

#include <gtest/gtest.h>

namespace sherd {
namespace {

TEST(Faces, SplitFacesFindsFacesOfSeveralRegions) {
  // 11×3 grid: face 0 = columns 0..2 and 8..10 (two regions), face 1 =
  // columns 3..7 (one).
  const auto g = test::grid(10, 2);
  const FaceLabels labels = g.labels([](int i, int) { return i >= 3 && i <= 7 ? 1 : 0; });
  EXPECT_EQ(split_faces(labels, g.neighbours), (std::vector<std::uint8_t>{1, 0}));
  // Restricted to face 1, face 0 is not walked.
  const std::vector<std::uint8_t> only_second{0, 1};
  EXPECT_EQ(split_faces(labels, g.neighbours, only_second), (std::vector<std::uint8_t>{0, 0}));
}

TEST(Faces, VoteSeamsStraightensAOneVertexZigzag) {
  // 21×11 grid: face 0 holds columns 0..9, and column 10 on the odd rows.
  // Column 10 sees a zigzag from both sides: (10, odd) has four of its six
  // neighbours in face 1 — (11, j), (10, j±1), (11, j+1) — and (10, even)
  // four in face 0 — (9, j), (10, j±1), (9, j−1). Moving both would only
  // swap the zigzag; the votes tie, so the moves into face 0 (the lower
  // id) are the ones made: (10, 2), (10, 4), … (10, 10), five vertices
  // ((10, 10) on the top edge has three of four neighbours in face 0). The
  // seam is then straight between columns 10 and 11, but on row 0, whose
  // (10, 0) has two neighbours on each side and no majority; the second
  // pass finds nothing to move.
  const auto g = test::grid(20, 10);
  FaceLabels labels = g.labels([](int i, int j) { return i <= 9 + j % 2 ? 0 : 1; });
  EXPECT_EQ(vote_seams(labels, g.neighbours, 2), 5u);
  for (std::uint32_t v = 0; v < g.size(); ++v)
    EXPECT_EQ(labels.face_of_vertex[v], g.col(v) <= (g.row(v) == 0 ? 9 : 10) ? 0 : 1)
        << "(" << g.col(v) << "," << g.row(v) << ")";
  EXPECT_EQ(labels.count, 2);
}

TEST(Faces, VoteSeamsLeavesAStraightSeamAndTakesInAStrayVertex) {
  const auto g = test::grid(20, 10);
  FaceLabels straight = g.labels([](int i, int) { return i <= 9 ? 0 : 1; });
  const FaceLabels before = straight;
  EXPECT_EQ(vote_seams(straight, g.neighbours, 2), 0u);
  EXPECT_EQ(straight.face_of_vertex, before.face_of_vertex);
  // One vertex of face 1 alone inside face 0: all six neighbours vote 0.
  FaceLabels stray = g.labels([](int i, int) { return i <= 9 ? 0 : 1; });
  stray.face_of_vertex[g.at(4, 5)] = 1;
  EXPECT_EQ(vote_seams(stray, g.neighbours, 2), 1u);
  EXPECT_EQ(stray.face_of_vertex, before.face_of_vertex);
}

}  // namespace
}  // namespace sherd
