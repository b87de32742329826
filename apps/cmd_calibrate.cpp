// `sherd calibrate LABELLED... -o PARAMS.json`: the paper's training step.
// Reads labelled fragments (PLY with gt_facet and gt_fracture, e.g. from
// `sherd synth`), searches ϖ, τ, β, γ, ρ and ω for the best mean fracture
// balanced accuracy + adjusted Rand index, and writes a params file that
// `sherd segment --params` reads.
#include "commands.h"

#include "sherd/errors.h"
#include "sherd/eval/calibrate.h"
#include "sherd/io/write_mesh.h"
#include "sherd/report/params_json.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

namespace sherd::cli {
namespace {

struct CalibrateOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string start;
  int rounds = 3;
};

void run(const CalibrateOptions& o) {
  prefault_heap(std::size_t{32} << 20);  // for the pipeline's many runs (huge_pages.cpp)
  std::vector<LabelledFragment> fragments;
  for (const std::string& input : o.inputs)
    for (LabelledFragment& f : read_labelled_fragments(input)) fragments.push_back(std::move(f));
  if (fragments.empty()) throw InvalidParams("calibrate: no labelled fragment given");
  const SegmentParams start = o.start.empty() ? SegmentParams{} : read_params_file(o.start);
  FragmentSet set(std::move(fragments));
  const auto axes = default_calibration_axes();
  std::size_t per_round = 0;
  for (const auto& axis : axes) per_round += axis.candidates.size();
  fmt::print(stderr, "calibrating on {} fragments: up to {} rounds of {} evaluations\n", set.fragments().size(),
             o.rounds, per_round);
  // One line per axis searched, as it finishes, so that a log shows how far a long search has come.
  std::size_t tried = 0;
  std::optional<CalibrationStep> best;
  const auto progress = [&](const CalibrationStep& step) {
    if (!best || step.objective > best->objective) best = step;
    const std::size_t done = ++tried, in_round = (done - 1) % per_round + 1;
    std::size_t axis_end = 0;
    for (const auto& axis : axes)
      if ((axis_end += axis.candidates.size()) == in_round) {
        fmt::print(stderr, "round {}, {}: best {:.4g} of {} tried (objective {:.4f}); {} evaluations done\n",
                   (done - 1) / per_round + 1, step.axis, best->value, axis.candidates.size(), best->objective,
                   done);
        best.reset();
      }
  };
  const CalibrationResult result = calibrate(set, start, axes, o.rounds, progress);
  nlohmann::json json = params_to_json(result.params);
  const std::string text = json.dump(1);
  write_file_atomically(o.output, [&](std::ostream& out) { out << text << '\n'; });
  fmt::print("objective (fracture balanced accuracy + ARI, mean): {:.4f} with the start parameters, {:.4f} "
             "calibrated\n",
             result.start_objective, result.objective);
  for (const auto& axis : axes) {
    nlohmann::json value = json[axis.name];
    fmt::print("  {} = {}\n", axis.name, value.dump());
  }
  fmt::print("written to {} (use: sherd segment --params {} ...)\n", o.output, o.output);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the roughness threshold, tau and the angle thresholds to labelled fragments (PLY with gt_facet,\n"
      "gt_fracture, as sherd synth writes) and write a params file for sherd segment --params.");
  cmd->add_option("inputs", options->inputs, "labelled PLY files or folders of them")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", options->output, "params file to write")->required();
  cmd->add_option("--start", options->start, "params file to start the search from (default: the defaults)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rounds", options->rounds, "rounds of coordinate descent")->capture_default_str();
  cmd->callback([options] { run(*options); });
}

}  // namespace sherd::cli
