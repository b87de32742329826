// Quality benchmark: sherd's segmentation scored against ground truth on a
// fixed set of labelled synthetic fragments (`sherd synth`), per difficulty
// level, with the ablations of issue 3 and one-at-a-time parameter sweeps.
//
//   sherd synth -o SET --count 2 --seed 7
//   sherd_bench_quality SET            # table of bench/README.md
//   sherd_bench_quality SET --sweep    # objective per value of each parameter
//   sherd_bench_quality SET --sweep beta=8,12,16   # one axis
#include "sherd/eval/calibrate.h"

#include <fmt/core.h>

#include <cmath>
#include <cstring>
#include <map>

namespace {

using namespace sherd;

struct Config {
  std::string name;
  SegmentParams params;
};

std::vector<Config> configurations() {
  std::vector<Config> c;
  const SegmentParams base;
  const auto with = [&](std::string name, auto change) {
    SegmentParams p = base;
    change(p);
    c.push_back({std::move(name), p});
  };
  with("sherd (defaults)", [](SegmentParams&) {});
  with("no thin faces, seams counted", [](SegmentParams& p) {
    p.thin.min_width = 0;
    p.face_types.seam_rings = 0;
  });
  with("no smoothing", [](SegmentParams& p) { p.smoothing.iterations = 0; });
  with("no cylinder rule", [](SegmentParams& p) { p.merging.cylinder_rule = false; });
  with("no splinter merging", [](SegmentParams& p) { p.merging.splinter_share = 0; });
  with("no break-plane merging (rule e)", [](SegmentParams& p) { p.merging.plane_ratio = 0; });
  with("no noise-face merging (K=1)", [](SegmentParams& p) { p.noise.min_vertices = 1; });
  with("Euclidean ball", [](SegmentParams& p) { p.roughness.connected_ball = false; });
  with("fixed varpi = 0.02, by e_kr", [](SegmentParams& p) {
    p.roughness.fit_residual = false;
    p.threshold.fixed = 0.02;
  });
  with("fixed varpi_fit = 0.001", [](SegmentParams& p) { p.fit_threshold.fixed = 0.001; });
  with("no thin-face dissolution", [](SegmentParams& p) { p.thin.min_width = 0; });
  with("no edge-strip dissolution", [](SegmentParams& p) { p.seams.strip_width = 0; });
  with("faces judged by e_kr (paper), not fit residual", [](SegmentParams& p) {
    p.roughness.fit_residual = false;
    p.threshold.minimum = 0.0015;  // the floor the sweep chose when e_kr judged faces (session 1)
  });
  with("seams counted (seam_rings=0)", [](SegmentParams& p) { p.face_types.seam_rings = 0; });
  with("no seam refinement", [](SegmentParams& p) { p.seams.rings = -1; });
  with("no rough patches", [](SegmentParams& p) { p.patches.min_share = 0; });
  return c;
}

struct Row {
  double ba = 0, iou = 0, ri = 0, ari = 0, faces_within_1 = 0, face_error = 0, best_iou = 0, ep = 0, er = 0, ef = 0,
         outline = 0;
  int n = 0;
  void add(const EvalScores& s) {
    ba += s.fracture_balanced_accuracy, iou += s.fracture_iou, ri += s.rand_index, ari += s.adjusted_rand_index;
    const double error = double(s.faces_found) - double(s.faces_true);
    faces_within_1 += std::abs(error) <= 1, face_error += error, best_iou += s.mean_best_match_iou;
    ep += s.edge_precision, er += s.edge_recall, ef += s.edge_f1, outline += s.outline_recall;
    ++n;
  }
  std::string markdown(const std::string& name) const {
    const double k = n ? 1.0 / static_cast<double>(n) : 0;
    return fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.0f}% | {:+.1f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |",
                       name, ba * k, iou * k, ri * k, ari * k, 100 * faces_within_1 * k, face_error * k, best_iou * k,
                       ep * k, er * k, ef * k, outline * k);
  }
};

void table(FragmentSet& set) {
  const auto configs = configurations();
  std::map<std::string, std::vector<std::string>> lines;  // level → rows
  for (const Config& config : configs) {
    const auto scores = set.score(config.params);
    std::map<std::string, Row> rows;
    for (std::size_t i = 0; i < scores.size(); ++i) {
      rows[set.fragments()[i].group].add(scores[i]);
      rows["all levels"].add(scores[i]);
    }
    for (const auto& [level, row] : rows) lines[level].push_back(row.markdown(config.name));
    fmt::print(stderr, "{}: objective {:.4f}\n", config.name, calibration_objective(scores));
  }
  for (const char* level : {"clean", "abraded", "noisy", "abraded+noisy", "all levels"}) {
    if (!lines.count(level)) continue;
    fmt::print("\n#### {}\n\n", level);
    fmt::print("| configuration | fracture BA | fracture IoU | RI | ARI | faces ±1 | faces found − true | best-match IoU | edge P | edge R | edge F1 | outline R |\n");
    fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& line : lines[level]) fmt::print("{}\n", line);
  }
}

/// The sweep of bench/README.md: every calibration axis and the parameters
/// only the benchmark varies.
std::vector<CalibrationAxis> sweep_axes() {
  auto axes = default_calibration_axes();
  axes.push_back({"ball_radius", {2, 2.5, 3, 4, 5}});
  axes.push_back({"thin_face_width", {0, 2, 3, 4}});
  axes.push_back({"seam_rings", {0, 2, 4, 6}});
  axes.push_back({"roughness_threshold_min", {0.001, 0.0015, 0.002, 0.003, 0.005, 0.01, 0.02}});
  axes.push_back({"roughness_threshold_max", {0.005, 0.01, 0.02, 0.05, 0.2}});
  axes.push_back({"roughness_floor", {1e-4, 3e-4, 1e-3}});
  axes.push_back({"fit_threshold_min", {1e-4, 2e-4, 3e-4, 4e-4, 6e-4}});
  axes.push_back({"fit_threshold_max", {0.002, 0.005, 0.01, 0.03}});
  axes.push_back({"fit_floor", {3e-6, 1e-5, 3e-5, 1e-4}});
  axes.push_back({"seam_refinement_rings", {-1, 0, 1, 2}});
  axes.push_back({"rough_patch_factor", {1.5, 2, 3, 5}});
  axes.push_back({"rough_patch_share", {0, 0.005, 0.01, 0.02}});
  return axes;
}

/// "name=v1,v2,..." as an axis.
CalibrationAxis parse_axis(const std::string& text) {
  CalibrationAxis axis{text.substr(0, text.find('=')), {}};
  std::string values = text.substr(text.find('=') + 1);
  for (std::size_t start = 0; start < values.size();) {
    const std::size_t end = std::min(values.find(',', start), values.size());
    axis.candidates.push_back(std::stod(values.substr(start, end - start)));
    start = end + 1;
  }
  return axis;
}

void sweep(FragmentSet& set, const std::vector<CalibrationAxis>& axes) {
  for (const auto& axis : axes) {
    fmt::print("\n{}:", axis.name);
    for (double value : axis.candidates) {
      SegmentParams p;
      set_param(p, axis.name, value);
      const auto scores = set.score(p);
      double ba = 0, ari = 0, within = 0;
      for (const auto& s : scores) {
        ba += s.fracture_balanced_accuracy, ari += s.adjusted_rand_index;
        within += std::abs(double(s.faces_found) - double(s.faces_true)) <= 1;
      }
      const auto n = static_cast<double>(scores.size());
      fmt::print(" {}→{:.3f} (BA {:.3f}, ARI {:.3f}, ±1 {:.0f}%)", value, calibration_objective(scores), ba / n,
                 ari / n, 100 * within / n);
      std::fflush(stdout);
    }
  }
  fmt::print("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} SETDIR [--sweep]\n", argv[0]);
    return 2;
  }
  FragmentSet set(read_labelled_fragments(argv[1]));
  fmt::print(stderr, "{} fragments\n", set.fragments().size());
  if (argc > 2 && std::strcmp(argv[2], "--sweep") == 0) {
    std::vector<CalibrationAxis> axes;
    for (int i = 3; i < argc; ++i) axes.push_back(parse_axis(argv[i]));
    sweep(set, axes.empty() ? sweep_axes() : axes);
  } else {
    table(set);
  }
  return 0;
}
