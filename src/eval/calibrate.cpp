#include "sherd/eval/calibrate.h"

#include "sherd/errors.h"
#include "sherd/io/read_mesh.h"
#include "sherd/report/params_json.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <system_error>

namespace sherd {

LabelledFragment read_labelled_fragment(const std::filesystem::path& path) {
  LoadedMesh in = read_mesh(path);
  const auto facet = in.vertex_properties.find("gt_facet");
  const auto fracture = in.vertex_properties.find("gt_fracture");
  if (facet == in.vertex_properties.end() || fracture == in.vertex_properties.end())
    throw InvalidInput(path, "not a labelled fragment: needs vertex properties gt_facet and gt_fracture");
  const std::string stem = path.stem().string();
  const auto first = stem.find('_'), last = stem.rfind('_');
  LabelledFragment f{path.filename().string(),
                     first != std::string::npos && last > first ? stem.substr(first + 1, last - first - 1) : "",
                     std::move(in.mesh), {}, {}};
  f.gt_facet.assign(facet->second.begin(), facet->second.end());
  for (double x : fracture->second) f.gt_fracture.push_back(x != 0);
  return f;
}

std::vector<LabelledFragment> read_labelled_fragments(const std::filesystem::path& path) {
  std::vector<LabelledFragment> fragments;
  // Error codes, so that a path the file system cannot follow (a link loop)
  // is read_mesh's IoError, or the folder's, not a std::filesystem_error.
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) {
    fragments.push_back(read_labelled_fragment(path));
    return fragments;
  }
  std::vector<std::filesystem::path> found;
  for (std::filesystem::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".ply" && it->path().string().find(".segmented.") == std::string::npos)
      found.push_back(it->path());
  if (ec) throw IoError(path, "cannot list the folder: " + ec.message());
  std::sort(found.begin(), found.end());
  for (const auto& p : found) fragments.push_back(read_labelled_fragment(p));
  return fragments;
}

double calibration_objective(std::span<const EvalScores> scores) {
  if (scores.empty()) return 0;
  double sum = 0;
  for (const EvalScores& s : scores) sum += s.fracture_balanced_accuracy + s.adjusted_rand_index;
  return sum / static_cast<double>(scores.size());
}

FragmentSet::FragmentSet(std::vector<LabelledFragment> fragments) : fragments_(std::move(fragments)) {}

std::vector<EvalScores> FragmentSet::score(const SegmentParams& params) {
  validate(params);
  if (prepared_.size() != fragments_.size() || (!prepared_.empty() && !prepared_with(prepared_[0], params))) {
    prepared_.resize(fragments_.size());
    tbb::parallel_for(std::size_t{0}, fragments_.size(), [&](std::size_t i) {
      prepared_[i] = prepare(fragments_[i].mesh, params);
    });
  }
  std::vector<EvalScores> scores(fragments_.size());
  tbb::parallel_for(std::size_t{0}, fragments_.size(), [&](std::size_t i) {
    const LabelledFragment& f = fragments_[i];
    const SegmentResult r = segment(prepared_[i], params);
    std::vector<std::uint8_t> fracture(f.mesh.vertex_count(), 0);
    for (std::size_t v = 0; v < fracture.size(); ++v)
      if (r.labels.face_of_vertex[v] >= 0) fracture[v] = r.fracture[r.labels.face_of_vertex[v]];
    scores[i] = evaluate(f.mesh, f.gt_facet, f.gt_fracture, r.labels.face_of_vertex, fracture, r.edge);
  });
  return scores;
}

std::vector<CalibrationAxis> default_calibration_axes() {
  std::vector<double> thresholds, fit_thresholds;
  for (int i = 0; i <= 16; ++i) {
    thresholds.push_back(0.002 * std::pow(10.0, i / 8.0));        // 0.002 … 0.2
    fit_thresholds.push_back(0.0001 * std::pow(10.0, i / 8.0));   // 0.0001 … 0.01
  }
  return {
      {"fit_threshold", fit_thresholds},
      {"roughness_threshold", thresholds},
      {"tau", {0.3, 0.4, 0.5, 0.6, 0.7}},
      {"beta", {6, 8, 10, 12, 14, 16, 20}},
      {"gamma", {10, 15, 20, 25, 30, 40}},
      {"rho", {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}},
      {"omega", {0.2, 0.35, 0.5, 0.65, 0.8}},
  };
}

void set_param(SegmentParams& params, const std::string& name, double value) {
  bool found = false;
  for_each_threshold(params, [&](const char* key, RoughThresholdParams& t, const char*) {
    if (name == key) t.fixed = value, found = true;
  });
  for_each_param(params, [&](const char* key, auto& field, const char*) {
    if (name != key) return;
    found = true;
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) field = value != 0;
    else if constexpr (std::is_integral_v<T>) field = static_cast<T>(std::lround(value));
    else field = static_cast<T>(value);
  });
  if (!found) throw InvalidParams("unknown parameter " + name);
}

CalibrationResult calibrate(FragmentSet& set, const SegmentParams& start, std::span<const CalibrationAxis> axes,
                            int rounds, const std::function<void(const CalibrationStep&)>& progress) {
  const double start_objective = calibration_objective(set.score(start));
  CalibrationResult best{start, start_objective, start_objective, {}};
  for (int round = 0; round < rounds; ++round) {
    bool improved = false;
    for (const CalibrationAxis& axis : axes) {
      for (double value : axis.candidates) {
        SegmentParams trial = best.params;
        set_param(trial, axis.name, value);
        const double objective = calibration_objective(set.score(trial));
        const CalibrationStep step{axis.name, value, objective};
        best.tried.push_back(step);
        if (progress) progress(step);
        // Strictly better only: ties keep the earlier (current) value.
        if (objective > best.objective + 1e-9) {
          best.params = trial;
          best.objective = objective;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return best;
}

}  // namespace sherd
