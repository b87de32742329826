// `sherd eval GT PRED`: scores a segmentation written by `sherd segment`
// against a labelled fragment (issue 3), or every fragment of a folder
// against a folder of predictions, with means overall and per difficulty
// level, so that the benchmark and parameter choices rest on numbers. The
// scores are defined in sherd/eval/eval.h; this file pairs, reads and reports.
#include "commands.h"

#include "sherd/errors.h"
#include "sherd/eval/eval.h"
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_mesh.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace sherd::cli {
namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  fs::path ground_truth;
  fs::path prediction;
  fs::path json;
  EvalParams params;
};

/// What `sherd segment` names its labelled output for input `ground_truth`.
fs::path prediction_name(const fs::path& ground_truth) {
  return ground_truth.stem().string() + ".segmented.ply";
}

/// The vertex property `name` of a mesh read from `file`.
const std::vector<double>& property(const LoadedMesh& loaded, const fs::path& file, const std::string& name) {
  const auto found = loaded.vertex_properties.find(name);
  if (found == loaded.vertex_properties.end())
    throw InvalidInput(file, fmt::format("has no vertex property '{}'", name));
  return found->second;
}

std::vector<std::int32_t> ids(const std::vector<double>& values) {
  std::vector<std::int32_t> out(values.size());
  std::transform(values.begin(), values.end(), out.begin(),
                 [](double v) { return static_cast<std::int32_t>(std::llround(v)); });
  return out;
}

std::vector<std::uint8_t> flags(const std::vector<double>& values) {
  std::vector<std::uint8_t> out(values.size());
  std::transform(values.begin(), values.end(), out.begin(), [](double v) { return std::uint8_t{v != 0}; });
  return out;
}

/// The vertex property `name` as flags, or nullopt when the file has none.
std::optional<std::vector<std::uint8_t>> flags_if_any(const LoadedMesh& loaded, const std::string& name) {
  const auto found = loaded.vertex_properties.find(name);
  if (found == loaded.vertex_properties.end()) return std::nullopt;
  return flags(found->second);
}

/// Refuses a prediction that is not of the ground-truth mesh: another vertex
/// count, or a vertex moved by more than 0.1 % of the bounding-box diagonal
/// (the segmenter copies input positions, so they normally agree exactly).
void require_same_vertices(const Mesh& truth, const fs::path& truth_file, const Mesh& predicted,
                           const fs::path& predicted_file) {
  if (truth.vertex_count() != predicted.vertex_count())
    throw InvalidInput(predicted_file,
                       fmt::format("has {} vertices but its ground truth {} has {}", predicted.vertex_count(),
                                   truth_file.string(), truth.vertex_count()));
  if (truth.positions.empty()) return;
  Vec3 low = truth.positions.front(), high = low;
  for (const Vec3& p : truth.positions) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const float tolerance = 1e-3f * (high - low).norm();
  const Eigen::Vector3d shift = predicted.origin - truth.origin;
  for (std::size_t v = 0; v < truth.vertex_count(); ++v)
    if ((truth.positions[v].cast<double>() - predicted.positions[v].cast<double>() - shift).norm() > tolerance)
      throw InvalidInput(predicted_file, fmt::format("vertex {} is not where it is in its ground truth {}: "
                                                     "not a segmentation of that mesh",
                                                     v, truth_file.string()));
}

EvalScores evaluate_files(const fs::path& truth_file, const fs::path& predicted_file,
                          const EvalParams& params) {
  std::error_code ec;
  if (!fs::exists(predicted_file, ec))
    throw IoError(predicted_file,
                  ec ? ec.message() : fmt::format("missing: no prediction for {}", truth_file.string()));
  const LoadedMesh truth = read_mesh(truth_file);
  const LoadedMesh predicted = read_mesh(predicted_file);
  require_same_vertices(truth.mesh, truth_file, predicted.mesh, predicted_file);
  // A prediction is its segments; fracture flags and edge points are
  // scored when it has them (eval.h).
  const auto fracture = flags_if_any(predicted, "fracture");
  const auto edge = flags_if_any(predicted, "edge");
  using Flags = std::optional<std::span<const std::uint8_t>>;
  return evaluate(truth.mesh, ids(property(truth, truth_file, "gt_facet")),
                  flags(property(truth, truth_file, "gt_fracture")),
                  ids(property(predicted, predicted_file, "segment")),
                  fracture ? Flags(*fracture) : std::nullopt, edge ? Flags(*edge) : std::nullopt, params);
}

/// Writes `document`; bytes of file names that are not UTF-8 become U+FFFD.
void write_json(const fs::path& path, const nlohmann::json& document) {
  const std::string text = document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  write_file_atomically(path, [&](std::ostream& out) { out << text << '\n'; });
}

/// A name as the manifest may give it ("dir/x.ply", "x.ply" or "x") → "x".
std::string fragment_name(const std::string& name) {
  std::string file = fs::path(name).filename().string();
  if (file.size() > 4 && file.ends_with(".ply")) file.resize(file.size() - 4);
  return file;
}

/// Gathers name → level from any object holding a "level" beside a name
/// ("file", "name", "path" or "mesh"), or held under its name as key, at any
/// depth: the manifest's layout is the generator's to choose.
void collect_levels(const nlohmann::json& node, const std::string& key,
                    std::map<std::string, std::string>& levels) {
  if (node.is_array()) {
    for (const auto& item : node) collect_levels(item, "", levels);
    return;
  }
  if (!node.is_object()) return;
  if (const auto level = node.find("level"); level != node.end() && !level->is_structured()) {
    std::string name = key;
    for (const char* field : {"file", "name", "path", "mesh"})
      if (const auto f = node.find(field); f != node.end() && f->is_string()) {
        name = f->get<std::string>();
        break;
      }
    if (!name.empty())
      levels[fragment_name(name)] = level->is_string() ? level->get<std::string>() : level->dump();
  }
  for (const auto& [child_key, child] : node.items()) collect_levels(child, child_key, levels);
}

/// Levels per fragment from `folder`/manifest.json; none when it is missing
/// or unreadable (with a warning then), so that any folder can be scored.
std::map<std::string, std::string> read_levels(const fs::path& folder) {
  std::map<std::string, std::string> levels;
  const fs::path manifest = folder / "manifest.json";
  std::error_code ec;
  if (!fs::exists(manifest, ec)) return levels;
  std::ifstream in(manifest);
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  if (document.is_discarded())
    fmt::print(stderr, "sherd: warning: {}: not valid JSON, fragments are not grouped by level\n",
               manifest.string());
  else
    collect_levels(document, "", levels);
  return levels;
}

/// The value of field `key` in `values`.
double value_of(const std::vector<std::pair<std::string, double>>& values, std::string_view key) {
  for (const auto& [k, v] : values)
    if (k == key) return v;
  return NAN;
}

std::vector<std::pair<std::string, double>> values_of(const EvalScores& scores) {
  std::vector<std::pair<std::string, double>> values;
  for (const ScoreField& f : score_fields(scores)) values.emplace_back(f.key, f.value);
  return values;
}

constexpr const char* kRowFormat = "{:<32} {:>8} {:>8} {:>7} {:>11} {:>8} {:>8} {:>8}\n";

void print_row_header() {
  fmt::print(kRowFormat, "fragment", "bal.acc", "frac.IoU", "ARI", "faces f/t", "best.IoU", "edge.F1",
             "outline");
}

/// One line of the folder table; `counts_precision` decimals for face counts
/// (0 for one fragment, 1 for means).
void print_row(const std::string& label, const std::vector<std::pair<std::string, double>>& v,
               int counts_precision) {
  // A score the prediction could not have (no fracture flags, no edge points) is "-".
  const auto ratio = [&](std::string_view key) {
    const double value = value_of(v, key);
    return std::isnan(value) ? std::string("-") : fmt::format("{:.3f}", value);
  };
  fmt::print(kRowFormat, label, ratio("fracture_balanced_accuracy"), ratio("fracture_iou"),
             ratio("adjusted_rand_index"),
             fmt::format("{:.{}f}/{:.{}f}", value_of(v, "faces_found"), counts_precision,
                         value_of(v, "faces_true"), counts_precision),
             ratio("mean_best_match_iou"), ratio("edge_f1"), ratio("outline_recall"));
}

// The file system is asked with error codes throughout: a path it cannot
// follow (a link loop, a name too long) is then the IoError of the file
// read or the folder walked, not a std::filesystem_error.

void run_pair(const EvalOptions& options) {
  std::error_code ec;
  const fs::path predicted = fs::is_directory(options.prediction, ec)
                                 ? options.prediction / prediction_name(options.ground_truth)
                                 : options.prediction;
  const EvalScores scores = evaluate_files(options.ground_truth, predicted, options.params);
  fmt::print("ground truth  {}\nprediction    {}\n", options.ground_truth.string(), predicted.string());
  for (const ScoreField& f : score_fields(scores)) {
    const std::string value = f.is_count ? fmt::format("{:.0f}", f.value) : fmt::format("{:.4g}", f.value);
    fmt::print("  {:<36} {:>10}\n", f.label, value);
  }
  for (const std::string& note : score_notes(scores)) fmt::print("  note: {}\n", note);
  if (!options.json.empty())
    write_json(options.json, {{"ground_truth", options.ground_truth.string()},
                              {"prediction", predicted.string()},
                              {"scores", to_json(scores)}});
}

void run_folders(const EvalOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(options.prediction, ec))
    throw InvalidParams(fmt::format("{} is a folder, so the prediction {} must be one too",
                                    options.ground_truth.string(), options.prediction.string()));
  std::vector<fs::path> truths;
  for (fs::directory_iterator it(options.ground_truth, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& file = it->path();
    std::error_code regular;
    if (it->is_regular_file(regular) && file.extension() == ".ply" && !file.stem().string().ends_with(".segmented"))
      truths.push_back(file);
  }
  if (ec) throw IoError(options.ground_truth, "cannot list the folder: " + ec.message());
  if (truths.empty()) throw InvalidInput(options.ground_truth, "holds no .ply ground truth");
  std::sort(truths.begin(), truths.end());
  const auto levels = read_levels(options.ground_truth);

  nlohmann::json fragments = nlohmann::json::array();
  std::vector<EvalScores> scored;
  std::vector<std::string> scored_levels;
  std::size_t failed = 0;
  print_row_header();
  for (const fs::path& truth : truths) {
    const std::string name = truth.stem().string();
    const fs::path predicted = options.prediction / prediction_name(truth);
    const auto level = levels.find(name);
    nlohmann::json entry{
        {"name", name}, {"ground_truth", truth.string()}, {"prediction", predicted.string()}};
    if (level != levels.end()) entry["level"] = level->second;
    try {
      const EvalScores scores = evaluate_files(truth, predicted, options.params);
      print_row(name, values_of(scores), 0);
      for (const std::string& note : score_notes(scores)) fmt::print("  note: {}\n", note);
      entry["scores"] = to_json(scores);
      scored.push_back(scores);
      scored_levels.push_back(level != levels.end() ? level->second : "");
    } catch (const Error& e) {
      fmt::print("{:<32} failed\n", name);
      fmt::print(stderr, "sherd: {}\n", e.what());
      entry["error"] = e.what();
      ++failed;
    }
    fragments.push_back(std::move(entry));
  }

  const ScoreMeans mean = mean_scores(scored);
  nlohmann::json by_level = nlohmann::json::object();
  if (!scored.empty()) print_row(fmt::format("mean of {}", mean.fragments), mean.values, 1);
  for (const std::string& note : mean.notes) fmt::print("  note: {}\n", note);
  if (!levels.empty())
    for (const auto& [level, means] : mean_scores_by_group(scored, scored_levels)) {
      if (level.empty()) continue;
      print_row(fmt::format("mean of {} at level {}", means.fragments, level), means.values, 1);
      by_level[level] = to_json(means);
    }
  if (failed) fmt::print("{} of {} fragments failed\n", failed, truths.size());
  if (!options.json.empty())
    write_json(options.json, {{"ground_truth", options.ground_truth.string()},
                              {"prediction", options.prediction.string()},
                              {"edge_tolerance", options.params.edge_tolerance},
                              {"edge_tolerance_length", options.params.edge_tolerance_length},
                              {"fragments", std::move(fragments)},
                              {"failed", failed},
                              {"mean", to_json(mean)},
                              {"mean_by_level", std::move(by_level)}});
  if (failed) exit_status = 1;
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app.add_subcommand(
      "eval",
      "Scores segmentations against ground truth: GT.ply PRED.ply (or a folder of predictions), or a\n"
      "folder of labelled GT/NAME.ply against PRED/NAME.segmented.ply, with means per level.");
  command->add_option("ground_truth", options->ground_truth, "labelled PLY (gt_facet, gt_fracture) or folder")
      ->required();
  command->add_option("prediction", options->prediction, "NAME.segmented.ply from `sherd segment`, or folder")
      ->required();
  command->add_option("--json", options->json, "also write the scores to this JSON file");
  command
      ->add_option("--edge-tolerance", options->params.edge_tolerance,
                   "edge points match within this many mean edge lengths")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--edge-tolerance-length", options->params.edge_tolerance_length,
                   "edge points match within this distance in the mesh's units instead (0: use --edge-tolerance): "
                   "one physical tolerance for the same fragment at any resolution")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->callback([options] {
    std::error_code ec;
    if (fs::is_directory(options->ground_truth, ec))
      run_folders(*options);
    else
      run_pair(*options);
  });
}

}  // namespace sherd::cli
