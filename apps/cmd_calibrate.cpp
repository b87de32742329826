// `sherd calibrate LABELLED... -o PARAMS.json`: the paper's training step.
// Reads labelled fragments (PLY with gt_facet and gt_fracture, e.g. from
// `sherd synth`), searches ϖ, τ, β, γ, ρ and ω for the best mean fracture
// balanced accuracy + adjusted Rand index, and writes a params file that
// `sherd segment --params` reads.
#include "commands.h"

#include "sherd/calibrate.h"
#include "sherd/errors.h"
#include "sherd/io/params_json.h"
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_mesh.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <memory>

namespace sherd::cli {
namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string start;
  int rounds = 3;
};

/// A labelled PLY as a LabelledFragment.
/// \throw InvalidInput when gt_facet or gt_fracture is missing.
LabelledFragment read_labelled(const fs::path& path) {
  LoadedMesh in = read_mesh(path);
  const auto facet = in.vertex_properties.find("gt_facet");
  const auto fracture = in.vertex_properties.find("gt_fracture");
  if (facet == in.vertex_properties.end() || fracture == in.vertex_properties.end())
    throw InvalidInput(path, "not a labelled fragment: needs vertex properties gt_facet and gt_fracture");
  LabelledFragment f{path.filename().string(), "", std::move(in.mesh), {}, {}};
  f.gt_facet.assign(facet->second.begin(), facet->second.end());
  for (double x : fracture->second) f.gt_fracture.push_back(x != 0);
  return f;
}

void run(const CalibrateOptions& o) {
  std::vector<LabelledFragment> fragments;
  for (const std::string& input : o.inputs) {
    if (fs::is_directory(input)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(input))
        if (entry.path().extension() == ".ply" && entry.path().string().find(".segmented.") == std::string::npos)
          found.push_back(entry.path());
      std::sort(found.begin(), found.end());
      for (const auto& p : found) fragments.push_back(read_labelled(p));
    } else {
      fragments.push_back(read_labelled(input));
    }
  }
  if (fragments.empty()) throw InvalidParams("calibrate: no labelled fragment given");
  const SegmentParams start = o.start.empty() ? SegmentParams{} : read_params_file(o.start);
  FragmentSet set(std::move(fragments));
  const auto axes = default_calibration_axes();
  fmt::print(stderr, "calibrating on {} fragments...\n", set.fragments().size());
  const CalibrationResult result = calibrate(set, start, axes, o.rounds);
  const double before = calibration_objective(set.score(start));
  nlohmann::json json = params_to_json(result.params);
  const std::string text = json.dump(1);
  write_file_atomically(o.output, [&](std::ostream& out) { out << text << '\n'; });
  fmt::print("objective (fracture balanced accuracy + ARI, mean): {:.4f} with the start parameters, {:.4f} "
             "calibrated\n",
             before, result.objective);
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
