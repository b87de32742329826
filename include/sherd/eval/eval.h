// Scores a segmentation against ground truth (issue 3): how well faces,
// the fracture/original labelling and the edge points agree with the true
// facets of a labelled fragment. What `sherd eval` prints and the benchmark
// averages; a pure function of the labels so that tests and calibration can
// call it on meshes in memory.
//
// Vertices that no triangle uses are left out of every score: the segmenter
// gives them segment -1 by contract (docs/method.md, stage 0), so they say nothing
// about its quality. A prediction scores whatever labels it carries: one
// without fracture flags, or without edge points, gets the other scores and
// a note saying which were left out.
#pragma once

#include "sherd/mesh.h"

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sherd {

/// Parameters of evaluate().
struct EvalParams {
  /// Distance, in multiples of the mean edge length ℓ of the ground-truth
  /// mesh, within which a predicted edge point matches a true one (issue 3:
  /// "within 2 mean edge lengths"). Euclidean, inclusive.
  double edge_tolerance = 2.0;
  /// When above 0: the same distance in the mesh's own units instead, so
  /// that fragments meshed at different resolutions are scored within one
  /// physical distance (2 ℓ of a 1M-vertex mesh is a seventh of 2 ℓ at 20k).
  double edge_tolerance_length = 0.0;
};

/// The scores of one fragment. Every ratio is in [0, 1], 1 being perfect.
struct EvalScores {
  std::size_t vertices = 0;             ///< vertices scored (those some triangle uses)
  std::size_t unassigned_vertices = 0;  ///< scored vertices with segment -1

  /// Whether the prediction carried fracture flags: without them,
  /// fracture_balanced_accuracy, fracture_iou and fracture_faces_found are
  /// not scored (they keep their defaults and score_fields leaves them out).
  bool fracture_scored = true;
  /// Whether the prediction carried edge points: without them,
  /// edge_points_found, edge_precision, edge_recall, edge_f1 and
  /// outline_recall are not scored.
  bool edges_scored = true;

  /// (TPR + TNR) / 2 per vertex, fracture being the positive class. When
  /// the ground truth has one class only, the accuracy on that class; 1 when
  /// no vertex is scored.
  double fracture_balanced_accuracy = 1;
  /// |predicted ∩ true fracture vertices| / |predicted ∪ true|; 1 when both
  /// are empty.
  double fracture_iou = 1;

  /// Rand index between the partitions `gt_facet` and `segment` of the
  /// vertices: the share of vertex pairs on which they agree (same part in
  /// both or different parts in both). Segment -1 is one more part. 1 for
  /// fewer than two vertices.
  double rand_index = 1;
  /// Hubert–Arabie adjusted Rand index: (I − E) / (M − E) with I = Σ C(n_ij, 2)
  /// over the contingency table, E = A·B / C(n, 2), M = (A + B) / 2, A and B
  /// the Σ C(·, 2) of its row and column sums. 0 for a labelling no better than
  /// chance (everything one segment), can be negative. When M = E both
  /// partitions are the same trivial one (all one part, or all singletons),
  /// and it is 1.
  double adjusted_rand_index = 1;

  std::size_t faces_found = 0;           ///< distinct segment ids ≥ 0
  std::size_t faces_true = 0;            ///< distinct gt_facet ids
  std::size_t fracture_faces_found = 0;  ///< segment ids ≥ 0 with a vertex of fracture = 1
  std::size_t fracture_faces_true = 0;   ///< gt_facet ids with a vertex of gt_fracture = 1

  /// Mean over true facets of the best IoU of its vertex set with the vertex
  /// set of one predicted face (segment ≥ 0); 1 when there is no true facet.
  double mean_best_match_iou = 1;

  /// Predicted edge points: scored vertices with `edge` set.
  std::size_t edge_points_found = 0;
  /// True edge points: scored vertices with a 1-ring neighbour of another
  /// gt_facet.
  std::size_t edge_points_true = 0;
  /// Share of predicted edge points within tolerance of a true edge point.
  /// With no predicted edge point: 1 when there is no true one either, else 0.
  double edge_precision = 1;
  /// Share of true edge points within tolerance of a predicted edge point.
  /// With no true edge point: 1 when there is no predicted one either, else 0.
  double edge_recall = 1;
  /// Harmonic mean of precision and recall; 0 when both are 0.
  double edge_f1 = 1;

  /// True outline points: true edge points with a 1-ring neighbour whose
  /// gt_fracture differs (the original–fracture boundary reassembly needs).
  std::size_t outline_points_true = 0;
  /// Share of true outline points within tolerance of a predicted edge point;
  /// 1 when the fragment has no outline (nothing to miss).
  double outline_recall = 1;
  /// Share of true outline points within tolerance of a predicted outline
  /// point: a vertex with a 1-ring neighbour in another face of the other
  /// predicted type. Stricter than outline_recall, which any predicted edge
  /// satisfies: a fracture–fracture seam beside the true outline (a strip
  /// split off along a break's edge) counts there, not here. 1 when the
  /// fragment has no outline.
  double typed_outline_recall = 1;

  double mean_edge_length = 0;  ///< ℓ of the ground-truth mesh
  double edge_tolerance = 0;    ///< the tolerance used, in ℓ
};

/// Scores the prediction (segment, fracture, edge) against the ground truth
/// (gt_facet, gt_fracture) on `mesh`, the ground-truth mesh; every span has
/// one value per vertex of it, a flag being set when non-zero. A prediction
/// without `fracture` or `edge` (nullopt) gets the scores of what it has
/// (EvalScores::fracture_scored, edges_scored). Linear in the mesh apart
/// from sorting the label pairs and the kd-tree queries (n log n).
/// \throw InvalidParams when a span's size is not the vertex count or the
///        tolerance is negative or not finite.
[[nodiscard]] EvalScores evaluate(const Mesh& mesh, std::span<const std::int32_t> gt_facet,
                                  std::span<const std::uint8_t> gt_fracture,
                                  std::span<const std::int32_t> segment,
                                  std::optional<std::span<const std::uint8_t>> fracture,
                                  std::optional<std::span<const std::uint8_t>> edge,
                                  const EvalParams& params = {});

/// One line per group of scores left out of `scores` (no fracture flags, no
/// edge points in the prediction), saying which and why; empty when every
/// score was scored.
[[nodiscard]] std::vector<std::string> score_notes(const EvalScores& scores);

/// One field of EvalScores by name, for tables, JSON and means.
struct ScoreField {
  std::string_view key;    ///< JSON key, the field's name
  std::string_view label;  ///< words for a table
  double value;
  bool is_count;  ///< a number of things rather than a ratio or a length
};

/// Every field of `scores` that was scored, in declaration order.
[[nodiscard]] std::vector<ScoreField> score_fields(const EvalScores& scores);

/// `scores` as a JSON object keyed by field name (counts as integers), the
/// fields scored only, and "notes" (score_notes) when some were not.
[[nodiscard]] nlohmann::json to_json(const EvalScores& scores);

/// The mean of every score field over several fragments.
struct ScoreMeans {
  std::size_t fragments = 0;
  /// Field key → mean over the fragments that scored it, in field order; a
  /// field none scored is left out.
  std::vector<std::pair<std::string, double>> values;
  /// One line per group of scores that some fragments did not score,
  /// saying over how many the mean is.
  std::vector<std::string> notes;
};

/// Mean of each field over `scores`; `values` is empty when `scores` is.
[[nodiscard]] ScoreMeans mean_scores(std::span<const EvalScores> scores);

/// Means per group: `groups[i]` names the group of `scores[i]`.
/// \throw InvalidParams when the two spans differ in size.
[[nodiscard]] std::map<std::string, ScoreMeans> mean_scores_by_group(std::span<const EvalScores> scores,
                                                                     std::span<const std::string> groups);

/// `means` as a JSON object: "fragments", one key per field, and "notes"
/// when there are any.
[[nodiscard]] nlohmann::json to_json(const ScoreMeans& means);

}  // namespace sherd
