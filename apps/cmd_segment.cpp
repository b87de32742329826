// `sherd segment IN... -o OUTDIR`: the main job. Reads every input (files,
// or every mesh file in a folder), runs the pipeline, writes the three result
// files per input, and prints one summary line per fragment. Inputs run in
// parallel (-j); a failed input is reported in one line and does not stop
// the others; the exit status is 0 only when every input succeeded.
#include "commands.h"

#include "sherd/errors.h"
#include "sherd/io/params_json.h"
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_html.h"
#include "sherd/io/write_pictures.h"
#include "sherd/io/write_result.h"
#include "sherd/pipeline.h"

#include <fmt/core.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <unistd.h>

namespace sherd::cli {
namespace {

namespace fs = std::filesystem;

struct SegmentOptions {
  std::vector<std::string> inputs;
  std::string outdir;
  std::string params_file;
  std::map<std::string, std::string> thresholds;  ///< flag values: a number or "auto"
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool quiet = false;
  bool render = false;          ///< also NAME.png
  int render_size = 1600;
  bool html = false;            ///< also NAME.html
  SegmentParams flags;          ///< values of the per-parameter flags
  CLI::App* command = nullptr;  ///< to ask which flags were given
};

/// "ball_radius" → "--ball-radius".
std::string flag_name(const char* name) {
  std::string flag = std::string("--") + name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

bool is_mesh_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const auto& known = mesh_extensions();
  return std::find(known.begin(), known.end(), ext) != known.end();
}

/// The files to process: files as given, folders expanded to their mesh
/// files (not recursive), in sorted order.
std::vector<fs::path> expand_inputs(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::directory_iterator(input, ec))
        if (entry.is_regular_file() && is_mesh_file(entry.path())) found.push_back(entry.path());
      if (found.empty()) throw InvalidInput(input, "folder holds no .ply, .obj, .off or .stl file");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.emplace_back(input);
    }
  }
  return files;
}

/// Progress on stderr: a line rewritten in place on a terminal, nothing
/// otherwise (the summary lines on stdout already tell a log what happened).
class Progress {
 public:
  Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled && ::isatty(2) && total > 1) {}
  void finished(const std::string& name) {
    const std::size_t done = ++done_;
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    fmt::print(stderr, "\r\033[K[{}/{}] {}", done, total_, name);
    if (done == total_) fmt::print(stderr, "\r\033[K");
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
};

/// Processes one input; returns its summary line. Throws sherd::Error.
/// With `entry`, also writes the thumbnail of the batch index and fills
/// the entry.
std::string run_one(const fs::path& input, const fs::path& outdir, const SegmentParams& params,
                    const SegmentOptions& o, IndexEntry* entry) {
  const auto start = std::chrono::steady_clock::now();
  LoadedMesh loaded = read_mesh(input);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const PreparedScan prepared = prepare(loaded.mesh, params);
  SegmentResult result = segment(prepared, params);
  result.timings.insert(result.timings.begin(), prepared.timings.begin(), prepared.timings.end());
  result.timings.insert(result.timings.begin(), {"read", read_seconds});
  ResultContext context{input, loaded.cleaning, params, prepared.mean_edge, 0};
  context.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_result(outdir, loaded.mesh, result, context);
  if (o.render || o.html) {
    IndexEntry pictures = write_pictures(outdir, loaded.mesh, result, context,
                                         {.png = o.render, .render = {.width = o.render_size}, .html = o.html,
                                          .thumbnail = entry != nullptr});
    if (entry) *entry = std::move(pictures);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t fracture = 0;
  for (auto f : result.fracture) fracture += f;
  std::string line = fmt::format("{}: {} faces ({} fracture), {} edge lines, {:.2f} s", input.filename().string(),
                                 result.labels.count, fracture, result.lines.size(), seconds);
  for (const auto& warning : result.warnings) line += fmt::format("; warning: {}", warning);
  return line;
}

void run(SegmentOptions& o) {
  SegmentParams params = o.params_file.empty() ? SegmentParams{} : read_params_file(o.params_file);
  // Defaults < params file < flags given on the command line.
  for_each_param(params, [&](const char* name, auto& field, const char*) {
    if (o.command->count(flag_name(name)) == 0) return;
    for_each_param(o.flags, [&](const char* flag, auto& value, const char*) {
      if constexpr (std::is_same_v<decltype(field), decltype(value)>)
        if (std::string_view(name) == flag) field = value;
    });
  });
  for_each_threshold(params, [&](const char* name, RoughThresholdParams& t, const char*) {
    if (o.command->count(flag_name(name)) == 0) return;
    const std::string& text = o.thresholds.at(name);
    if (text == "auto") {
      t.fixed.reset();
      return;
    }
    try {
      std::size_t used = 0;
      t.fixed = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      throw InvalidParams(fmt::format("{} must be a number or auto, not {}", flag_name(name), text));
    }
  });
  validate(params);
  if (o.html) require_html_viewer();
  const auto files = expand_inputs(o.inputs);
  // Pictures of several fragments get an index page.
  const bool index = (o.render || o.html) && (files.size() > 1 || std::any_of(o.inputs.begin(), o.inputs.end(),
                                                                               [](const auto& in) { return fs::is_directory(in); }));
  std::vector<IndexEntry> entries(index ? files.size() : 0);
  std::error_code ec;
  fs::create_directories(o.outdir, ec);
  if (ec || !fs::is_directory(o.outdir)) throw IoError(o.outdir, "cannot create output folder: " + ec.message());

  std::vector<std::string> lines(files.size());
  std::vector<char> failed(files.size(), 0);
  Progress progress(files.size(), !o.quiet);
  std::mutex print;
  tbb::task_arena arena(static_cast<int>(std::max(1u, o.jobs)));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
      try {
        lines[i] = run_one(files[i], o.outdir, params, o, index ? &entries[i] : nullptr);
      } catch (const Error& e) {
        lines[i] = e.what();
        failed[i] = 1;
      } catch (const std::exception& e) {
        lines[i] = fmt::format("{}: internal error: {}", files[i].string(), e.what());
        failed[i] = 1;
      }
      progress.finished(files[i].filename().string());
    });
  });
  std::size_t failures = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (failed[i]) {
      ++failures;
      fmt::print(stderr, "sherd: {}\n", lines[i]);
      if (index) entries[i] = failed_entry(files[i], lines[i]);
    } else {
      fmt::print("{}\n", lines[i]);
    }
  }
  if (index) write_index(o.outdir, entries);
  if (files.size() > 1)
    fmt::print("{} of {} fragments segmented, results in {}\n", files.size() - failures, files.size(), o.outdir);
  if (failures) exit_status = 1;
}

}  // namespace

void add_segment_command(CLI::App& app) {
  auto options = std::make_shared<SegmentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "segment",
      "Segment fragments into faces, label each face original or fracture, extract the edge lines.\n"
      "Writes OUTDIR/NAME.segmented.ply, OUTDIR/NAME.edges.obj and OUTDIR/NAME.json per input.");
  cmd->add_option("inputs", options->inputs, "mesh files (.ply .obj .off .stl) or folders of them")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", options->outdir, "output folder (created if missing)")->required();
  cmd->add_option("-j,--jobs", options->jobs, "fragments processed at once")->capture_default_str();
  cmd->add_option("--params", options->params_file,
                  "JSON file of parameters (from sherd calibrate or a previous NAME.json); flags given override it")
      ->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", options->quiet, "no progress display on stderr");
  cmd->add_flag("--render", options->render,
                "also write NAME.png: six shaded views, legend and roughness plot (several inputs: index.html too)");
  cmd->add_option("--render-size", options->render_size, "width of NAME.png in pixels")
      ->capture_default_str()
      ->check(CLI::Range(400, 8000));
  cmd->add_flag("--html", options->html,
                "also write NAME.html: the fragment in 3D, one file that opens offline (several inputs: index.html too)");
  for_each_threshold(options->flags, [&](const char* name, const RoughThresholdParams&, const char* help) {
    options->thresholds[name] = "auto";
    cmd->add_option(flag_name(name), options->thresholds[name], help)->capture_default_str();
  });
  for_each_param(options->flags, [&](const char* name, auto& field, const char* help) {
    CLI::Option* opt = cmd->add_option(flag_name(name), field, help)->capture_default_str();
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, bool>) opt->type_name("BOOL");
  });
  options->command = cmd;
  cmd->callback([options] { run(*options); });
}

}  // namespace sherd::cli
