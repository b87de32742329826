// Segmentation scores against ground truth (issue 3); the definitions are in
// sherd/eval/eval.h. Label agreement comes from one contingency table of
// (gt_facet, segment) pairs, built by sorting packed pairs, so the partition
// scores are O(n log n) and never look at vertex pairs. Edge matching asks
// kd-trees (nanoflann) for the nearest point of the other set.
#include "sherd/eval/eval.h"

#include "sherd/errors.h"

#include <fmt/core.h>
#include <nanoflann.hpp>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace sherd {
namespace {

/// Distinct values of `values` with how often each occurs, by ascending value.
template <typename T>
std::vector<std::pair<T, std::size_t>> value_counts(std::vector<T> values) {
  tbb::parallel_sort(values.begin(), values.end());
  std::vector<std::pair<T, std::size_t>> runs;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j < values.size() && values[j] == values[i]) ++j;
    runs.emplace_back(values[i], j - i);
    i = j;
  }
  return runs;
}

/// Position of `id` in runs from value_counts; `id` must occur.
std::size_t index_of(const std::vector<std::pair<std::int32_t, std::size_t>>& runs, std::int32_t id) {
  return static_cast<std::size_t>(
      std::lower_bound(runs.begin(), runs.end(), id,
                       [](const auto& run, std::int32_t v) { return run.first < v; }) -
      runs.begin());
}

/// C(k, 2), the number of unordered pairs among k things.
long double pairs(std::size_t k) {
  const auto x = static_cast<long double>(k);
  return x * (x - 1) / 2;
}

/// num / den, or `if_empty` when den is 0.
double ratio(std::size_t num, std::size_t den, double if_empty) {
  return den ? static_cast<double>(num) / static_cast<double>(den) : if_empty;
}

/// Number of distinct ids among the vertices where `flag` holds.
std::size_t distinct_ids(std::span<const std::int32_t> ids, const std::vector<std::uint32_t>& vertices,
                         const std::function<bool(std::uint32_t)>& flag) {
  std::vector<std::int32_t> chosen;
  for (std::uint32_t v : vertices)
    if (flag(v)) chosen.push_back(ids[v]);
  std::sort(chosen.begin(), chosen.end());
  return static_cast<std::size_t>(std::unique(chosen.begin(), chosen.end()) - chosen.begin());
}

/// Some mesh vertices as a nanoflann point cloud.
struct PointSubset {
  const Mesh& mesh;
  const std::vector<std::uint32_t>& ids;

  [[nodiscard]] std::size_t kdtree_get_point_count() const { return ids.size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return mesh.positions[ids[i]][static_cast<Eigen::Index>(dim)];
  }
  template <typename Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointSubset>, PointSubset, 3>;

/// How many of the `queries` lie within `radius` of some of the `targets`.
std::size_t count_near(const Mesh& mesh, const std::vector<std::uint32_t>& queries,
                       const std::vector<std::uint32_t>& targets, double radius) {
  if (queries.empty() || targets.empty()) return 0;
  const PointSubset cloud{mesh, targets};
  const KdTree tree(3, cloud);
  const auto radius2 = static_cast<float>(radius * radius);
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, queries.size(), 1024), std::size_t{0},
      [&](const auto& range, std::size_t near) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          std::uint32_t nearest = 0;
          float distance2 = 0;
          tree.knnSearch(mesh.positions[queries[i]].data(), 1, &nearest, &distance2);
          near += distance2 <= radius2;
        }
        return near;
      },
      std::plus<>());
}

/// Rand index, adjusted Rand index and mean best-match IoU of the partitions
/// `gt` and `segment` restricted to `vertices`.
void score_partitions(std::span<const std::int32_t> gt, std::span<const std::int32_t> segment,
                      const std::vector<std::uint32_t>& vertices, EvalScores& scores) {
  std::vector<std::uint64_t> packed(vertices.size());
  std::vector<std::int32_t> gt_ids(vertices.size());
  std::vector<std::int32_t> segment_ids(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::uint32_t v = vertices[i];
    gt_ids[i] = gt[v];
    segment_ids[i] = segment[v];
    packed[i] =
        (std::uint64_t{static_cast<std::uint32_t>(gt[v])} << 32) | static_cast<std::uint32_t>(segment[v]);
  }
  const auto cells = value_counts(std::move(packed));
  const auto gt_sizes = value_counts(std::move(gt_ids));
  const auto segment_sizes = value_counts(std::move(segment_ids));

  long double index = 0, gt_pairs = 0, segment_pairs = 0;
  for (const auto& cell : cells) index += pairs(cell.second);
  for (const auto& g : gt_sizes) gt_pairs += pairs(g.second);
  for (const auto& s : segment_sizes) segment_pairs += pairs(s.second);
  const long double all = pairs(vertices.size());
  if (all > 0) {
    scores.rand_index = static_cast<double>((all + 2 * index - gt_pairs - segment_pairs) / all);
    const long double expected = gt_pairs * segment_pairs / all;
    const long double best = (gt_pairs + segment_pairs) / 2;
    // best = expected exactly when both partitions are the same trivial one:
    // one part (A = B = C(n, 2)) or all singletons (A = B = 0).
    const bool trivial = (gt_sizes.size() == 1 && segment_sizes.size() == 1) ||
                         (gt_sizes.size() == vertices.size() && segment_sizes.size() == vertices.size());
    scores.adjusted_rand_index = trivial ? 1.0 : static_cast<double>((index - expected) / (best - expected));
  }

  scores.faces_true = gt_sizes.size();
  scores.faces_found = static_cast<std::size_t>(std::count_if(
      segment_sizes.begin(), segment_sizes.end(), [](const auto& run) { return run.first >= 0; }));

  std::vector<double> best_iou(gt_sizes.size(), 0.0);
  for (const auto& [key, both] : cells) {
    const auto g = static_cast<std::int32_t>(static_cast<std::uint32_t>(key >> 32));
    const auto s = static_cast<std::int32_t>(static_cast<std::uint32_t>(key));
    if (s < 0) continue;
    const std::size_t k = index_of(gt_sizes, g);
    const std::size_t either = gt_sizes[k].second + segment_sizes[index_of(segment_sizes, s)].second - both;
    best_iou[k] = std::max(best_iou[k], ratio(both, either, 0.0));
  }
  if (!best_iou.empty()) {
    double sum = 0;
    for (double iou : best_iou) sum += iou;
    scores.mean_best_match_iou = sum / static_cast<double>(best_iou.size());
  }
}

void require_size(std::size_t size, std::size_t vertices, const char* name) {
  if (size != vertices)
    throw InvalidParams(
        fmt::format("evaluate: {} has {} values for a mesh of {} vertices", name, size, vertices));
}

}  // namespace

EvalScores evaluate(const Mesh& mesh, std::span<const std::int32_t> gt_facet,
                    std::span<const std::uint8_t> gt_fracture, std::span<const std::int32_t> segment,
                    std::optional<std::span<const std::uint8_t>> fracture_flags,
                    std::optional<std::span<const std::uint8_t>> edge_flags, const EvalParams& params) {
  const std::size_t n = mesh.vertex_count();
  require_size(gt_facet.size(), n, "gt_facet");
  require_size(gt_fracture.size(), n, "gt_fracture");
  require_size(segment.size(), n, "segment");
  if (fracture_flags) require_size(fracture_flags->size(), n, "fracture");
  if (edge_flags) require_size(edge_flags->size(), n, "edge");
  if (!std::isfinite(params.edge_tolerance) || params.edge_tolerance < 0)
    throw InvalidParams(
        fmt::format("evaluate: edge tolerance {} is not a finite number ≥ 0", params.edge_tolerance));
  if (!std::isfinite(params.edge_tolerance_length) || params.edge_tolerance_length < 0)
    throw InvalidParams(fmt::format("evaluate: edge tolerance length {} is not a finite number ≥ 0",
                                    params.edge_tolerance_length));

  const Csr neighbours = vertex_neighbours(mesh);
  EvalScores scores;
  scores.fracture_scored = fracture_flags.has_value();
  scores.edges_scored = edge_flags.has_value();
  // What the prediction does not carry reads as all zero below, and the
  // scores made of it are not reported (score_fields).
  const std::vector<std::uint8_t> none(fracture_flags && edge_flags ? 0 : n, 0);
  const std::span<const std::uint8_t> fracture = fracture_flags.value_or(none);
  const std::span<const std::uint8_t> edge = edge_flags.value_or(none);
  scores.mean_edge_length = mean_edge_length(mesh, neighbours);

  std::vector<std::uint32_t> scored, true_edges, true_outline, found_edges, found_outline;
  std::size_t true_fracture = 0, found_fracture = 0, both_fracture = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (neighbours.degree(v) == 0) continue;
    scored.push_back(v);
    scores.unassigned_vertices += segment[v] < 0;
    true_fracture += gt_fracture[v] != 0;
    found_fracture += fracture[v] != 0;
    both_fracture += gt_fracture[v] != 0 && fracture[v] != 0;
    if (edge[v]) found_edges.push_back(v);
    const auto ring = neighbours[v];
    if (std::any_of(ring.begin(), ring.end(), [&](std::uint32_t u) {
          return segment[u] != segment[v] && (fracture[u] != 0) != (fracture[v] != 0);
        }))
      found_outline.push_back(v);
    if (std::any_of(ring.begin(), ring.end(), [&](std::uint32_t u) { return gt_facet[u] != gt_facet[v]; })) {
      true_edges.push_back(v);
      if (std::any_of(ring.begin(), ring.end(),
                      [&](std::uint32_t u) { return (gt_fracture[u] != 0) != (gt_fracture[v] != 0); }))
        true_outline.push_back(v);
    }
  }
  scores.vertices = scored.size();

  const std::size_t true_original = scored.size() - true_fracture;
  const std::size_t found_only = found_fracture - both_fracture;
  const double tpr = ratio(both_fracture, true_fracture, 1.0);
  const double tnr = ratio(true_original - found_only, true_original, 1.0);
  if (true_fracture && true_original)
    scores.fracture_balanced_accuracy = (tpr + tnr) / 2;
  else
    scores.fracture_balanced_accuracy = true_fracture ? tpr : tnr;
  scores.fracture_iou = ratio(both_fracture, true_fracture + found_only, 1.0);

  score_partitions(gt_facet, segment, scored, scores);
  scores.fracture_faces_true =
      distinct_ids(gt_facet, scored, [&](std::uint32_t v) { return gt_fracture[v] != 0; });
  scores.fracture_faces_found =
      distinct_ids(segment, scored, [&](std::uint32_t v) { return segment[v] >= 0 && fracture[v] != 0; });

  const double radius = params.edge_tolerance_length > 0 ? params.edge_tolerance_length
                                                         : params.edge_tolerance * scores.mean_edge_length;
  scores.edge_tolerance = params.edge_tolerance_length <= 0 ? params.edge_tolerance
                          : scores.mean_edge_length > 0     ? radius / scores.mean_edge_length
                                                            : 0.0;
  scores.edge_points_found = found_edges.size();
  scores.edge_points_true = true_edges.size();
  scores.outline_points_true = true_outline.size();
  scores.edge_precision = ratio(count_near(mesh, found_edges, true_edges, radius), found_edges.size(),
                                true_edges.empty() ? 1.0 : 0.0);
  scores.edge_recall = ratio(count_near(mesh, true_edges, found_edges, radius), true_edges.size(),
                             found_edges.empty() ? 1.0 : 0.0);
  const double pr = scores.edge_precision + scores.edge_recall;
  scores.edge_f1 = pr > 0 ? 2 * scores.edge_precision * scores.edge_recall / pr : 0.0;
  scores.outline_recall =
      ratio(count_near(mesh, true_outline, found_edges, radius), true_outline.size(), 1.0);
  scores.typed_outline_recall =
      ratio(count_near(mesh, true_outline, found_outline, radius), true_outline.size(), 1.0);
  return scores;
}

namespace {

/// What a score needs from the prediction beyond its segments.
enum class Needs { segments, fracture, edges };

struct TaggedField {
  ScoreField field;
  Needs needs;
};

/// Every field of EvalScores, scored or not, in declaration order.
std::vector<TaggedField> all_fields(const EvalScores& s) {
  const auto count = [](std::size_t c) { return static_cast<double>(c); };
  using enum Needs;
  return {
      {{"vertices", "vertices scored", count(s.vertices), true}, segments},
      {{"unassigned_vertices", "unassigned vertices", count(s.unassigned_vertices), true}, segments},
      {{"fracture_balanced_accuracy", "fracture balanced accuracy", s.fracture_balanced_accuracy, false},
       fracture},
      {{"fracture_iou", "fracture IoU", s.fracture_iou, false}, fracture},
      {{"rand_index", "Rand index", s.rand_index, false}, segments},
      {{"adjusted_rand_index", "adjusted Rand index", s.adjusted_rand_index, false}, segments},
      {{"faces_found", "faces found", count(s.faces_found), true}, segments},
      {{"faces_true", "faces true", count(s.faces_true), true}, segments},
      {{"fracture_faces_found", "fracture faces found", count(s.fracture_faces_found), true}, fracture},
      {{"fracture_faces_true", "fracture faces true", count(s.fracture_faces_true), true}, segments},
      {{"mean_best_match_iou", "mean best-match IoU", s.mean_best_match_iou, false}, segments},
      {{"edge_points_found", "edge points found", count(s.edge_points_found), true}, edges},
      {{"edge_points_true", "edge points true", count(s.edge_points_true), true}, segments},
      {{"edge_precision", "edge precision", s.edge_precision, false}, edges},
      {{"edge_recall", "edge recall", s.edge_recall, false}, edges},
      {{"edge_f1", "edge F1", s.edge_f1, false}, edges},
      {{"outline_points_true", "outline points true", count(s.outline_points_true), true}, segments},
      {{"outline_recall", "outline recall", s.outline_recall, false}, edges},
      {{"typed_outline_recall", "typed outline recall", s.typed_outline_recall, false}, fracture},
      {{"mean_edge_length", "mean edge length", s.mean_edge_length, false}, segments},
      {{"edge_tolerance", "edge tolerance (mean edge lengths)", s.edge_tolerance, false}, segments},
  };
}

bool scored(const EvalScores& s, Needs needs) {
  return needs == Needs::segments || (needs == Needs::fracture ? s.fracture_scored : s.edges_scored);
}

/// "a, b and c": the labels of the fields that need `needs`.
std::string labels_needing(Needs needs) {
  std::vector<std::string_view> labels;
  for (const TaggedField& f : all_fields({}))
    if (f.needs == needs) labels.push_back(f.field.label);
  std::string out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    out += fmt::format("{}{}", i == 0 ? "" : i + 1 == labels.size() ? " and " : ", ", labels[i]);
  return out;
}

/// What the prediction lacks when the fields needing `needs` are not scored.
const char* lacking(Needs needs) {
  return needs == Needs::fracture ? "fracture flags (vertex property 'fracture')"
                                  : "edge points (vertex property 'edge')";
}

}  // namespace

std::vector<std::string> score_notes(const EvalScores& scores) {
  std::vector<std::string> notes;
  for (const Needs needs : {Needs::fracture, Needs::edges})
    if (!scored(scores, needs))
      notes.push_back(fmt::format("the prediction has no {}: {} are not scored", lacking(needs),
                                  labels_needing(needs)));
  return notes;
}

std::vector<ScoreField> score_fields(const EvalScores& s) {
  std::vector<ScoreField> fields;
  for (const TaggedField& f : all_fields(s))
    if (scored(s, f.needs)) fields.push_back(f.field);
  return fields;
}

nlohmann::json to_json(const EvalScores& scores) {
  nlohmann::json j = nlohmann::json::object();
  for (const ScoreField& f : score_fields(scores)) {
    if (f.is_count)
      j[std::string(f.key)] = static_cast<std::size_t>(f.value);
    else
      j[std::string(f.key)] = f.value;
  }
  if (const auto notes = score_notes(scores); !notes.empty()) j["notes"] = notes;
  return j;
}

ScoreMeans mean_scores(std::span<const EvalScores> scores) {
  ScoreMeans means;
  means.fragments = scores.size();
  if (scores.empty()) return means;
  const std::vector<TaggedField> fields = all_fields({});
  std::vector<double> sums(fields.size(), 0.0);
  std::vector<std::size_t> counts(fields.size(), 0);
  for (const EvalScores& s : scores) {
    const std::vector<TaggedField> values = all_fields(s);
    for (std::size_t i = 0; i < values.size(); ++i)
      if (scored(s, values[i].needs)) sums[i] += values[i].field.value, ++counts[i];
  }
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (counts[i] > 0)
      means.values.emplace_back(fields[i].field.key, sums[i] / static_cast<double>(counts[i]));
  for (const Needs needs : {Needs::fracture, Needs::edges}) {
    const auto with = static_cast<std::size_t>(
        std::count_if(scores.begin(), scores.end(), [&](const EvalScores& s) { return scored(s, needs); }));
    if (with == 0)
      means.notes.push_back(
          fmt::format("{}: not scored, no prediction has {}", labels_needing(needs), lacking(needs)));
    else if (with < scores.size())
      means.notes.push_back(fmt::format("{}: mean of {} of {} fragments, the other predictions have no {}",
                                        labels_needing(needs), with, scores.size(), lacking(needs)));
  }
  return means;
}

std::map<std::string, ScoreMeans> mean_scores_by_group(std::span<const EvalScores> scores,
                                                       std::span<const std::string> groups) {
  if (scores.size() != groups.size())
    throw InvalidParams(
        fmt::format("mean_scores_by_group: {} scores but {} group names", scores.size(), groups.size()));
  std::map<std::string, std::vector<EvalScores>> members;
  for (std::size_t i = 0; i < scores.size(); ++i) members[groups[i]].push_back(scores[i]);
  std::map<std::string, ScoreMeans> means;
  for (const auto& [group, list] : members) means.emplace(group, mean_scores(list));
  return means;
}

nlohmann::json to_json(const ScoreMeans& means) {
  nlohmann::json j = nlohmann::json::object();
  j["fragments"] = means.fragments;
  for (const auto& [key, value] : means.values) j[key] = value;
  if (!means.notes.empty()) j["notes"] = means.notes;
  return j;
}

}  // namespace sherd
