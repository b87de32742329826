// The evaluator on grid planes labelled in the test, with scores known
// exactly: the oracle is perfect, a trivial labelling is bad, the partition
// scores ignore label names and match a contingency table counted by hand,
// and the edge tolerance decides whether a shifted edge still matches. Then
// `sherd eval` on files written here: pairing, levels, failures, JSON.
#include "sherd/eval/eval.h"

#include "sherd/errors.h"
#include "sherd/eval/calibrate.h"
#include "sherd/io/write_mesh.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <tuple>

namespace sherd {
namespace {

/// A w × h grid of unit spacing in the plane z = 0, each square split by
/// its diagonal; vertex (x, y) is y·w + x.
Mesh grid(std::uint32_t w, std::uint32_t h) {
  Mesh m;
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) m.positions.emplace_back(float(x), float(y), 0.0f);
  for (std::uint32_t y = 0; y + 1 < h; ++y)
    for (std::uint32_t x = 0; x + 1 < w; ++x) {
      const std::uint32_t v = y * w + x;
      m.triangles.push_back({v, v + 1, v + w + 1});
      m.triangles.push_back({v, v + w + 1, v + w});
    }
  return m;
}

/// Labels of a labelled fragment: a facet id and a fracture flag per vertex.
struct Labels {
  std::vector<std::int32_t> facet;
  std::vector<std::uint8_t> fracture;
};

/// Labels from a function of the grid position (x, y) giving (facet, fracture).
Labels label_grid(const Mesh& m, const std::function<std::pair<int, bool>(float, float)>& label) {
  Labels l;
  for (const Vec3& p : m.positions) {
    const auto [facet, fracture] = label(p.x(), p.y());
    l.facet.push_back(facet);
    l.fracture.push_back(fracture);
  }
  return l;
}

/// Three facets on a 10 × 8 grid: original on the left (x < 5), fracture
/// top right, original bottom right (y < 4). Outline: the borders of the
/// fracture facet; the border between the two original facets is a crease.
Labels three_facets(const Mesh& m) {
  return label_grid(m, [](float x, float y) -> std::pair<int, bool> {
    if (x < 5) return {0, false};
    return y < 4 ? std::pair{2, false} : std::pair{1, true};
  });
}

/// Edge points of a labelling as docs/method.md, stage 8, defines them: vertices with a
/// 1-ring neighbour of another face.
std::vector<std::uint8_t> edge_points(const Mesh& m, const std::vector<std::int32_t>& face) {
  const Csr ring = vertex_neighbours(m);
  std::vector<std::uint8_t> edge(m.vertex_count(), 0);
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    for (std::uint32_t u : ring[v]) edge[v] |= face[u] != face[v];
  return edge;
}

EvalScores evaluate_labels(const Mesh& m, const Labels& truth, const std::vector<std::int32_t>& segment,
                           const std::vector<std::uint8_t>& fracture, const std::vector<std::uint8_t>& edge,
                           const EvalParams& params = {}) {
  return evaluate(m, truth.facet, truth.fracture, segment, fracture, edge, params);
}

/// Every ratio of `s` is exactly 1.
void expect_perfect(const EvalScores& s) {
  EXPECT_DOUBLE_EQ(s.fracture_balanced_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.fracture_iou, 1.0);
  EXPECT_DOUBLE_EQ(s.rand_index, 1.0);
  EXPECT_DOUBLE_EQ(s.adjusted_rand_index, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_best_match_iou, 1.0);
  EXPECT_DOUBLE_EQ(s.edge_precision, 1.0);
  EXPECT_DOUBLE_EQ(s.edge_recall, 1.0);
  EXPECT_DOUBLE_EQ(s.edge_f1, 1.0);
  EXPECT_DOUBLE_EQ(s.outline_recall, 1.0);
  EXPECT_DOUBLE_EQ(s.typed_outline_recall, 1.0);
  EXPECT_EQ(s.faces_found, s.faces_true);
  EXPECT_EQ(s.fracture_faces_found, s.fracture_faces_true);
}

TEST(Eval, OracleScoresPerfect) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  const EvalScores s = evaluate_labels(m, truth, truth.facet, truth.fracture, edge_points(m, truth.facet));
  expect_perfect(s);
  EXPECT_EQ(s.vertices, 80u);
  EXPECT_EQ(s.unassigned_vertices, 0u);
  EXPECT_EQ(s.faces_true, 3u);
  EXPECT_EQ(s.fracture_faces_true, 1u);
  // Columns 4 and 5 over the full height, and rows 3 and 4 right of them.
  EXPECT_EQ(s.edge_points_true, 2u * 8 + 2 * 4);
  // All of them but the crease: rows 0–2 of columns 4 and 5 touch only
  // original vertices (the 1-ring reaches (x+1, y+1), so row 3 of column 4
  // touches the fracture facet).
  EXPECT_EQ(s.outline_points_true, 24u - 6);
  EXPECT_DOUBLE_EQ(s.edge_tolerance, 2.0);
  EXPECT_GT(s.mean_edge_length, 1.0);
}

TEST(Eval, TrivialLabellingScoresBadly) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  const std::vector<std::int32_t> one_segment(m.vertex_count(), 0);
  const std::vector<std::uint8_t> none(m.vertex_count(), 0);
  const EvalScores s = evaluate_labels(m, truth, one_segment, none, none);
  EXPECT_DOUBLE_EQ(s.adjusted_rand_index, 0.0);
  EXPECT_DOUBLE_EQ(s.fracture_balanced_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(s.fracture_iou, 0.0);
  EXPECT_DOUBLE_EQ(s.edge_recall, 0.0);
  EXPECT_DOUBLE_EQ(s.edge_precision, 0.0);
  EXPECT_DOUBLE_EQ(s.edge_f1, 0.0);
  EXPECT_DOUBLE_EQ(s.outline_recall, 0.0);
  EXPECT_DOUBLE_EQ(s.typed_outline_recall, 0.0);
  EXPECT_EQ(s.faces_found, 1u);
  EXPECT_EQ(s.fracture_faces_found, 0u);
  // Facet 0 (40 of 80 vertices) is the best match of the single segment.
  EXPECT_DOUBLE_EQ(s.mean_best_match_iou, (40.0 / 80 + 20.0 / 80 + 20.0 / 80) / 3);
}

TEST(Eval, RenamedSegmentsStillScorePerfect) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  std::vector<std::int32_t> renamed;
  for (std::int32_t f : truth.facet) renamed.push_back(f == 0 ? 17 : f == 1 ? 3 : 1000000);
  expect_perfect(evaluate_labels(m, truth, renamed, truth.fracture, edge_points(m, truth.facet)));
}

TEST(Eval, RandIndexMatchesHandCountedTable) {
  // Six vertices of a 3 × 2 grid. Truth {0,1,2} {3,4,5}; prediction
  // {0,1} {2,3} {4,5}. Contingency cells 2,1,1,2: I = Σ C(n_ij,2) = 2;
  // rows 3,3: A = 6; columns 2,2,2: B = 3; C(6,2) = 15 pairs.
  // RI = (15 + 2·2 − 6 − 3) / 15 = 10/15.
  // E = A·B/15 = 1.2, M = (A+B)/2 = 4.5, ARI = (2 − 1.2)/(4.5 − 1.2) = 8/33.
  // Best matches: {0,1,2}~{0,1} 2/3, {3,4,5}~{4,5} 2/3, mean 2/3.
  const Mesh m = grid(3, 2);
  const Labels truth{{0, 0, 0, 1, 1, 1}, {0, 0, 0, 0, 0, 0}};
  const std::vector<std::uint8_t> none(6, 0);
  const EvalScores s = evaluate_labels(m, truth, {0, 0, 1, 1, 2, 2}, none, none);
  EXPECT_NEAR(s.rand_index, 10.0 / 15, 1e-12);
  EXPECT_NEAR(s.adjusted_rand_index, 8.0 / 33, 1e-12);
  EXPECT_NEAR(s.mean_best_match_iou, 2.0 / 3, 1e-12);
  EXPECT_EQ(s.faces_found, 3u);
  EXPECT_EQ(s.faces_true, 2u);

  // Degenerate tables: one part against one part agree completely (ARI 1 by
  // definition, its formula being 0/0); one part against singletons is
  // I = 0, E = 0, M = 15/2, ARI 0, and RI = (15 − 15)/15 = 0.
  const Labels one{std::vector<std::int32_t>(6, 4), none};
  EXPECT_DOUBLE_EQ(evaluate_labels(m, one, std::vector<std::int32_t>(6, 9), none, none).adjusted_rand_index,
                   1.0);
  const EvalScores apart = evaluate_labels(m, one, {0, 1, 2, 3, 4, 5}, none, none);
  EXPECT_DOUBLE_EQ(apart.adjusted_rand_index, 0.0);
  EXPECT_DOUBLE_EQ(apart.rand_index, 0.0);
}

TEST(Eval, UnassignedVerticesFormOneLabelButNoFace) {
  // As above with segment 0 renamed -1: the partition, hence RI and ARI,
  // is unchanged, but {0,1} is no face, so {0,1,2} is best matched by
  // {2,3} with IoU 1/4.
  const Mesh m = grid(3, 2);
  const Labels truth{{0, 0, 0, 1, 1, 1}, {0, 0, 0, 0, 0, 0}};
  const std::vector<std::uint8_t> none(6, 0);
  const EvalScores s = evaluate_labels(m, truth, {-1, -1, 1, 1, 2, 2}, none, none);
  EXPECT_NEAR(s.rand_index, 10.0 / 15, 1e-12);
  EXPECT_NEAR(s.adjusted_rand_index, 8.0 / 33, 1e-12);
  EXPECT_NEAR(s.mean_best_match_iou, (1.0 / 4 + 2.0 / 3) / 2, 1e-12);
  EXPECT_EQ(s.faces_found, 2u);
  EXPECT_EQ(s.unassigned_vertices, 2u);
}

TEST(Eval, FractureScoresCountVertices) {
  // Truth: right half (x ≥ 5, 40 vertices) fracture. Prediction: x ≥ 7
  // (24 vertices), so TPR = 24/40, TNR = 1, IoU = 24/40.
  const Mesh m = grid(10, 8);
  const Labels truth = label_grid(m, [](float x, float) { return std::pair{x < 5 ? 0 : 1, x >= 5}; });
  const Labels predicted = label_grid(m, [](float x, float) { return std::pair{x < 7 ? 0 : 1, x >= 7}; });
  const EvalScores s =
      evaluate_labels(m, truth, predicted.facet, predicted.fracture, edge_points(m, predicted.facet));
  EXPECT_DOUBLE_EQ(s.fracture_balanced_accuracy, (24.0 / 40 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(s.fracture_iou, 24.0 / 40);
  // With no true fracture, the accuracy on the original class alone: 56/80.
  const Labels all_original = label_grid(m, [](float, float) { return std::pair{0, false}; });
  EXPECT_DOUBLE_EQ(
      evaluate_labels(m, all_original, predicted.facet, predicted.fracture, edge_points(m, predicted.facet))
          .fracture_balanced_accuracy,
      56.0 / 80);
}

TEST(Eval, EdgeToleranceDecidesWhetherAShiftedEdgeMatches) {
  // Truth split between columns 4 | 5, prediction between 5 | 6: true edge
  // points are columns 4, 5, predicted ones 5, 6, one unit apart. ℓ ≈ 1.13
  // (unit sides and √2 diagonals), so 2ℓ reaches the next column and 0.5ℓ
  // does not: then only the shared column 5 matches, half of each set.
  const Mesh m = grid(10, 8);
  const Labels truth = label_grid(m, [](float x, float) { return std::pair{x < 5 ? 0 : 1, x >= 5}; });
  const Labels shifted = label_grid(m, [](float x, float) { return std::pair{x < 6 ? 0 : 1, x >= 6}; });
  const auto edge = edge_points(m, shifted.facet);
  const EvalScores loose =
      evaluate_labels(m, truth, shifted.facet, shifted.fracture, edge, {.edge_tolerance = 2});
  EXPECT_DOUBLE_EQ(loose.edge_precision, 1.0);
  EXPECT_DOUBLE_EQ(loose.edge_recall, 1.0);
  EXPECT_DOUBLE_EQ(loose.outline_recall, 1.0);
  const EvalScores tight =
      evaluate_labels(m, truth, shifted.facet, shifted.fracture, edge, {.edge_tolerance = 0.5});
  EXPECT_DOUBLE_EQ(tight.edge_precision, 0.5);
  EXPECT_DOUBLE_EQ(tight.edge_recall, 0.5);
  EXPECT_DOUBLE_EQ(tight.edge_f1, 0.5);
  EXPECT_DOUBLE_EQ(tight.outline_recall, 0.5);
}

TEST(Eval, EdgeToleranceLengthIsInTheMeshsUnits) {
  // The shifted edge above, one unit off: 0.5 units match only the shared
  // column, 1.5 units reach the next one; the tolerance reported is in ℓ.
  const Mesh m = grid(10, 8);
  const Labels truth = label_grid(m, [](float x, float) { return std::pair{x < 5 ? 0 : 1, x >= 5}; });
  const Labels shifted = label_grid(m, [](float x, float) { return std::pair{x < 6 ? 0 : 1, x >= 6}; });
  const auto edge = edge_points(m, shifted.facet);
  const auto score = [&](double length) {
    return evaluate_labels(m, truth, shifted.facet, shifted.fracture, edge,
                           {.edge_tolerance = 100, .edge_tolerance_length = length});
  };
  EXPECT_DOUBLE_EQ(score(0.5).edge_recall, 0.5);
  EXPECT_DOUBLE_EQ(score(1.5).edge_recall, 1.0);
  EXPECT_DOUBLE_EQ(score(1.5).edge_tolerance, 1.5 / score(1.5).mean_edge_length);
  EXPECT_THROW(score(-1), InvalidParams);
}

TEST(Eval, TypedOutlineRecallNeedsTheSeamBetweenTypes) {
  // Truth: original x < 5, fracture x >= 5; true outline points are
  // columns 4 and 5. The prediction splits a fracture strip 3 <= x < 5 off
  // the original side: its seam with the break (columns 4, 5) is an edge
  // where the true outline is, but between two fracture faces; the
  // original–fracture seam it draws is columns 2 and 3. ℓ ≈ 1.13.
  const Mesh m = grid(10, 8);
  const Labels truth = label_grid(m, [](float x, float) { return std::pair{x < 5 ? 0 : 1, x >= 5}; });
  const Labels strip = label_grid(m, [](float x, float) { return std::pair{x < 3 ? 0 : x < 5 ? 1 : 2, x >= 3}; });
  const auto edge = edge_points(m, strip.facet);
  const auto score = [&](double tolerance) {
    return evaluate_labels(m, truth, strip.facet, strip.fracture, edge, {.edge_tolerance = tolerance});
  };
  EXPECT_DOUBLE_EQ(score(0.5).outline_recall, 1.0);
  EXPECT_DOUBLE_EQ(score(0.5).typed_outline_recall, 0.0);  // column 3 is a unit from column 4
  EXPECT_DOUBLE_EQ(score(1).typed_outline_recall, 0.5);    // reaches column 4, not 5
  EXPECT_DOUBLE_EQ(score(2).typed_outline_recall, 1.0);
}

TEST(Eval, UnreferencedVerticesAreNotScored) {
  Mesh m = grid(10, 8);
  Labels truth = three_facets(m);
  m.positions.emplace_back(100.0f, 100.0f, 0.0f);
  truth.facet.push_back(5);
  truth.fracture.push_back(1);
  std::vector<std::int32_t> segment = truth.facet;
  segment.back() = -1;
  const EvalScores s = evaluate_labels(m, truth, segment, truth.fracture, edge_points(m, truth.facet));
  expect_perfect(s);
  EXPECT_EQ(s.vertices, 80u);
  EXPECT_EQ(s.faces_true, 3u);
}

TEST(Eval, MismatchedSizesThrow) {
  const Mesh m = grid(3, 2);
  const std::vector<std::int32_t> six(6, 0), five(5, 0);
  const std::vector<std::uint8_t> flags(6, 0);
  EXPECT_THROW((void)evaluate(m, six, flags, five, flags, flags), InvalidParams);
  EXPECT_THROW((void)evaluate(m, six, flags, six, flags, flags, {.edge_tolerance = -1}), InvalidParams);
}

TEST(Eval, MeansAverageEveryFieldPerGroup) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  const std::vector<std::uint8_t> none(m.vertex_count(), 0);
  const std::vector<EvalScores> scores{
      evaluate_labels(m, truth, truth.facet, truth.fracture, edge_points(m, truth.facet)),
      evaluate_labels(m, truth, std::vector<std::int32_t>(m.vertex_count(), 0), none, none)};
  const ScoreMeans all = mean_scores(scores);
  EXPECT_EQ(all.fragments, 2u);
  const auto value = [](const ScoreMeans& means, std::string_view key) {
    for (const auto& [k, v] : means.values)
      if (k == key) return v;
    ADD_FAILURE() << "no field " << key;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(value(all, "adjusted_rand_index"), 0.5);
  EXPECT_DOUBLE_EQ(value(all, "faces_found"), 2.0);
  EXPECT_TRUE(mean_scores({}).values.empty());

  const std::vector<std::string> groups{"good", "bad"};
  const auto by_group = mean_scores_by_group(scores, groups);
  ASSERT_EQ(by_group.size(), 2u);
  EXPECT_DOUBLE_EQ(value(by_group.at("good"), "edge_f1"), 1.0);
  EXPECT_DOUBLE_EQ(value(by_group.at("bad"), "edge_f1"), 0.0);
  EXPECT_THROW((void)mean_scores_by_group(scores, std::span(groups).first(1)), InvalidParams);

  const nlohmann::json j = to_json(scores[0]);
  EXPECT_EQ(j.at("faces_true").get<int>(), 3);
  EXPECT_TRUE(j.at("faces_true").is_number_integer());
  EXPECT_DOUBLE_EQ(j.at("edge_f1").get<double>(), 1.0);
  EXPECT_EQ(to_json(all).at("fragments").get<int>(), 2);
}

/// The value of field `key` among `fields`, or NaN when it is not there.
double field(const std::vector<ScoreField>& fields, std::string_view key) {
  for (const ScoreField& f : fields)
    if (f.key == key) return f.value;
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(Eval, PredictionWithoutFractureOrEdgeGetsTheOtherScoresAndANote) {
  // A prediction that is off (a shifted fracture facet, the fracture flags
  // of the shift, its own edge points), so that every score is something
  // other than 0 or 1, scored with all its labels and without each kind.
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  const Labels predicted = label_grid(m, [](float x, float y) -> std::pair<int, bool> {
    if (x < 4) return {0, false};
    return y < 5 ? std::pair{2, false} : std::pair{1, true};
  });
  const std::vector<std::uint8_t> edge = edge_points(m, predicted.facet);
  const auto score = [&](std::optional<std::span<const std::uint8_t>> fracture,
                         std::optional<std::span<const std::uint8_t>> edges) {
    // Edges shifted by one match within half an edge length only where they do not move.
    return evaluate(m, truth.facet, truth.fracture, predicted.facet, fracture, edges,
                    {.edge_tolerance = 0.5});
  };
  const EvalScores full = score(predicted.fracture, edge);
  const EvalScores no_fracture = score(std::nullopt, edge);
  const EvalScores no_edge = score(predicted.fracture, std::nullopt);
  const EvalScores segments_only = score(std::nullopt, std::nullopt);
  ASSERT_GT(full.fracture_iou, 0.0);
  ASSERT_LT(full.fracture_iou, 1.0);
  ASSERT_LT(full.edge_f1, 1.0);
  EXPECT_TRUE(score_notes(full).empty());
  EXPECT_FALSE(to_json(full).contains("notes"));

  const std::vector<std::string> fracture_scores{"fracture_balanced_accuracy", "fracture_iou",
                                                 "fracture_faces_found", "typed_outline_recall"};
  const std::vector<std::string> edge_scores{"edge_points_found", "edge_precision", "edge_recall", "edge_f1",
                                             "outline_recall"};
  const auto full_fields = score_fields(full);
  for (const auto& [partial, left_out, lacks] :
       {std::tuple{no_fracture, fracture_scores, "fracture flags"},
        std::tuple{no_edge, edge_scores, "edge points"}}) {
    const auto fields = score_fields(partial);
    EXPECT_EQ(fields.size() + left_out.size(), full_fields.size());
    // What is there is what the full prediction scores; what is not, is left out.
    for (const ScoreField& f : fields) EXPECT_EQ(f.value, field(full_fields, f.key)) << f.key;
    const nlohmann::json j = to_json(partial);
    for (const std::string& key : left_out) {
      EXPECT_TRUE(std::isnan(field(fields, key))) << key;
      EXPECT_FALSE(j.contains(key)) << key;
    }
    ASSERT_EQ(score_notes(partial).size(), 1u);
    EXPECT_NE(score_notes(partial)[0].find(lacks), std::string::npos) << score_notes(partial)[0];
    EXPECT_EQ(j.at("notes"), nlohmann::json(score_notes(partial)));
  }
  EXPECT_EQ(score_fields(segments_only).size() + fracture_scores.size() + edge_scores.size(),
            full_fields.size());
  EXPECT_EQ(score_notes(segments_only).size(), 2u);
  EXPECT_EQ(field(score_fields(segments_only), "adjusted_rand_index"), full.adjusted_rand_index);

  // Means take each score over the fragments that have it, and say so.
  const auto mean = [](const ScoreMeans& means, std::string_view key) {
    for (const auto& [k, v] : means.values)
      if (k == key) return v;
    return std::numeric_limits<double>::quiet_NaN();
  };
  const EvalScores mixed[] = {full, no_edge};
  const ScoreMeans means = mean_scores(mixed);
  EXPECT_DOUBLE_EQ(mean(means, "edge_f1"), full.edge_f1);
  EXPECT_DOUBLE_EQ(mean(means, "fracture_iou"), full.fracture_iou);
  ASSERT_EQ(means.notes.size(), 1u);
  EXPECT_NE(means.notes[0].find("mean of 1 of 2 fragments"), std::string::npos) << means.notes[0];
  const ScoreMeans none = mean_scores(std::span(&no_fracture, 1));
  EXPECT_TRUE(std::isnan(mean(none, "fracture_iou")));
  ASSERT_EQ(none.notes.size(), 1u);
  EXPECT_NE(none.notes[0].find("not scored"), std::string::npos) << none.notes[0];
}

namespace fs = std::filesystem;

TEST(Calibrate, APathTheFileSystemCannotFollowIsAnIoError) {
  // A link to itself (ELOOP): read_mesh's IoError, not a std::filesystem_error.
  const fs::path loop = fs::temp_directory_path() / ("sherd_eval_loop_" + std::to_string(::getpid()));
  fs::remove(loop);
  fs::create_symlink(loop, loop);
  try {
    (void)read_labelled_fragments(loop);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(loop.string() + ": cannot open"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not sherd's IoError: " << e.what();
  }
  fs::remove(loop);
}

/// A fresh folder for one CLI test, removed afterwards.
class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(SHERD_CLI)) GTEST_SKIP() << "the sherd CLI is not built: " << SHERD_CLI;
    dir_ = fs::temp_directory_path() / ("sherd_eval_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "gt");
    fs::create_directories(dir_ / "pred");
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  /// Runs `sherd eval ARGS`, returns its exit status; stderr goes to err().
  int run(const std::string& args) const {
    const std::string command = std::string(SHERD_CLI) + " eval " + args + " > " +
                                (dir_ / "out.txt").string() + " 2> " + (dir_ / "err.txt").string();
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string err() const {
    std::ifstream in(dir_ / "err.txt");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  nlohmann::json json(const std::string& name) const {
    return nlohmann::json::parse(std::ifstream(dir_ / name));
  }

  void write_truth(const std::string& name, const Mesh& m, const Labels& truth) const {
    const PlyVertexProperty properties[] = {{"gt_facet", std::span<const std::int32_t>(truth.facet)},
                                            {"gt_fracture", std::span<const std::uint8_t>(truth.fracture)}};
    write_ply(dir_ / "gt" / (name + ".ply"), m, properties);
  }
  void write_prediction(const std::string& name, const Mesh& m, const std::vector<std::int32_t>& segment,
                        const std::vector<std::uint8_t>& fracture,
                        const std::vector<std::uint8_t>& edge) const {
    const PlyVertexProperty properties[] = {{"segment", std::span<const std::int32_t>(segment)},
                                            {"fracture", std::span<const std::uint8_t>(fracture)},
                                            {"edge", std::span<const std::uint8_t>(edge)}};
    write_ply(dir_ / "pred" / (name + ".segmented.ply"), m, properties);
  }
  /// A prediction with only the given vertex properties.
  void write_prediction(const std::string& name, const Mesh& m,
                        std::span<const PlyVertexProperty> properties) const {
    write_ply(dir_ / "pred" / (name + ".segmented.ply"), m, properties);
  }
  std::string out() const {
    std::ifstream in(dir_ / "out.txt");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }

  fs::path dir_;
};

TEST_F(EvalCli, ScoresOnePairAndWritesJson) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  write_truth("plate", m, truth);
  write_prediction("plate", m, truth.facet, truth.fracture, edge_points(m, truth.facet));
  ASSERT_EQ(run(path("gt/plate.ply") + " " + path("pred") + " --json " + path("plate.json")), 0) << err();
  const nlohmann::json j = json("plate.json");
  EXPECT_DOUBLE_EQ(j.at("scores").at("adjusted_rand_index").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j.at("scores").at("outline_recall").get<double>(), 1.0);
  EXPECT_EQ(j.at("scores").at("faces_found").get<int>(), 3);
}

TEST_F(EvalCli, PredictionWithoutEdgeOrFractureGetsTheOtherScoresAndANote) {
  // The same (imperfect) prediction written whole, without `edge` and
  // without `fracture`: every score of a partial one is the whole one's.
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  write_truth("plate", m, truth);
  const Labels predicted = label_grid(m, [](float x, float y) -> std::pair<int, bool> {
    if (x < 4) return {0, false};
    return y < 5 ? std::pair{2, false} : std::pair{1, true};
  });
  const std::vector<std::uint8_t> edge = edge_points(m, predicted.facet);
  const PlyVertexProperty segment{"segment", std::span<const std::int32_t>(predicted.facet)};
  const PlyVertexProperty fracture{"fracture", std::span<const std::uint8_t>(predicted.fracture)};
  const PlyVertexProperty edges{"edge", std::span<const std::uint8_t>(edge)};
  const std::vector<std::pair<std::string, std::vector<PlyVertexProperty>>> predictions{
      {"whole", {segment, fracture, edges}},
      {"no_edge", {segment, fracture}},
      {"no_fracture", {segment, edges}}};
  for (const auto& [name, properties] : predictions) {
    write_prediction(name, m, properties);
    ASSERT_EQ(run(path("gt/plate.ply") + " " + path("pred/" + name + ".segmented.ply") +
                  " --edge-tolerance 0.5 --json " + path(name + ".json")),
              0)
        << name << ": " << err();
    if (name != "whole") {
      const std::string lacks = name == "no_edge" ? "no edge points (vertex property 'edge')"
                                                  : "no fracture flags (vertex property 'fracture')";
      EXPECT_NE(out().find("note: the prediction has " + lacks), std::string::npos) << out();
    }
  }
  const nlohmann::json whole = json("whole.json").at("scores");
  EXPECT_FALSE(whole.contains("notes"));
  EXPECT_LT(whole.at("edge_f1").get<double>(), 1.0);
  EXPECT_LT(whole.at("fracture_iou").get<double>(), 1.0);
  for (const std::string name : {"no_edge", "no_fracture"}) {
    const nlohmann::json partial = json(name + ".json").at("scores");
    ASSERT_EQ(partial.at("notes").size(), 1u) << name;
    std::size_t compared = 0;
    for (const auto& [key, value] : partial.items()) {
      if (key == "notes") continue;
      EXPECT_EQ(value, whole.at(key)) << name << ": " << key;
      ++compared;
    }
    EXPECT_EQ(compared, whole.size() - (name == "no_edge" ? 5 : 4)) << name;
  }
  EXPECT_FALSE(json("no_edge.json").at("scores").contains("edge_f1"));
  EXPECT_FALSE(json("no_fracture.json").at("scores").contains("fracture_iou"));
}

TEST_F(EvalCli, MismatchedVertexCountNamesBothFiles) {
  const Mesh m = grid(10, 8), other = grid(9, 8);
  write_truth("plate", m, three_facets(m));
  const std::vector<std::uint8_t> none(other.vertex_count(), 0);
  write_prediction("plate", other, std::vector<std::int32_t>(other.vertex_count(), 0), none, none);
  EXPECT_EQ(run(path("gt/plate.ply") + " " + path("pred/plate.segmented.ply")), 1);
  EXPECT_NE(err().find("gt/plate.ply"), std::string::npos) << err();
  EXPECT_NE(err().find("pred/plate.segmented.ply"), std::string::npos) << err();
}

TEST_F(EvalCli, FoldersArePairedGroupedByLevelAndFailuresCounted) {
  const Mesh m = grid(10, 8);
  const Labels truth = three_facets(m);
  const std::vector<std::uint8_t> none(m.vertex_count(), 0);
  for (const char* name : {"bowl_easy_0", "bowl_hard_0", "bowl_hard_1"}) write_truth(name, m, truth);
  write_prediction("bowl_easy_0", m, truth.facet, truth.fracture, edge_points(m, truth.facet));
  write_prediction("bowl_hard_0", m, std::vector<std::int32_t>(m.vertex_count(), 0), none, none);
  std::ofstream(dir_ / "gt" / "manifest.json") << R"({"fragments": [
      {"file": "bowl_easy_0.ply", "level": "easy"}, {"file": "bowl_hard_0.ply", "level": "hard"},
      {"file": "bowl_hard_1.ply", "level": "hard"}]})";

  EXPECT_EQ(run(path("gt") + " " + path("pred") + " --json " + path("all.json")), 1);
  EXPECT_NE(err().find("bowl_hard_1"), std::string::npos) << err();
  const nlohmann::json j = json("all.json");
  EXPECT_EQ(j.at("fragments").size(), 3u);
  EXPECT_EQ(j.at("failed").get<int>(), 1);
  EXPECT_TRUE(j.at("fragments").at(2).contains("error"));
  EXPECT_EQ(j.at("mean").at("fragments").get<int>(), 2);
  EXPECT_DOUBLE_EQ(j.at("mean").at("adjusted_rand_index").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("mean_by_level").at("easy").at("edge_f1").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j.at("mean_by_level").at("hard").at("edge_f1").get<double>(), 0.0);
}

}  // namespace
}  // namespace sherd
