// `sherd segment IN... -o OUTDIR`: the main job. Plans the batch first
// (batch.h: files as given, folders walked and mirrored under OUTDIR, result
// names that would clash settled, bad paths set aside), then runs the
// pipeline on every input, writes its result set, and prints its line as it
// finishes. Inputs run in parallel (-j); a failed input is reported in one
// line and does not stop the others; the summary comes last, in input
// order; the exit status is 0 only when every input succeeded.
#include "batch.h"
#include "commands.h"

#include "sherd/errors.h"
#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"
#include "sherd/report/params_json.h"
#include "sherd/report/write_html.h"
#include "sherd/report/write_pictures.h"
#include "sherd/report/write_result.h"

#include <fmt/core.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <functional>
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

/// Each input's line as it finishes, flushed at once so that a log file or
/// a scheduler's job output follows the batch; on a terminal, a progress
/// count on stderr below the lines.
class Lines {
 public:
  Lines(std::size_t total, bool progress) : total_(total), progress_(progress && ::isatty(2) && total > 1) {}
  /// A finished input: `line` on stdout, or on stderr after "sherd: " when it failed.
  void finished(const std::string& line, bool failed) {
    std::lock_guard lock(mutex_);
    ++done_;
    if (progress_) fmt::print(stderr, "\r\033[K");
    std::FILE* stream = failed ? stderr : stdout;
    fmt::print(stream, "{}{}\n", failed ? "sherd: " : "", line);
    std::fflush(stream);
    if (progress_ && done_ < total_) {
      fmt::print(stderr, "[{}/{}]", done_, total_);
      std::fflush(stderr);
    }
  }

 private:
  std::size_t total_;
  bool progress_;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

/// Creates `folder` and the folders above it.
/// \throw IoError when it cannot.
void make_folder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  std::error_code is_folder;
  if (!fs::is_directory(folder, is_folder))
    throw IoError(folder, "cannot create output folder: " + (ec ? ec : is_folder).message());
}

/// Processes one input; returns its summary line. Throws sherd::Error.
/// With `entry`, also writes the thumbnail of the batch index and fills
/// the entry.
std::string run_one(const fs::path& input, const fs::path& results, const SegmentParams& params,
                    const SegmentOptions& o, IndexEntry* entry) {
  const auto start = std::chrono::steady_clock::now();
  LoadedMesh loaded = read_mesh(input);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PreparedScan prepared;
  SegmentResult result;
  try {
    prepared = prepare(loaded.mesh, params);
    result = segment(prepared, params);
  } catch (const InvalidInput& e) {
    throw InvalidInput(input, e.what());  // the mesh in memory is this file's
  }
  result.timings.insert(result.timings.begin(), prepared.timings.begin(), prepared.timings.end());
  result.timings.insert(result.timings.begin(), {"read", read_seconds});
  ResultContext context{input, loaded.input_positions, loaded.cleaning, params, prepared.mean_edge, 0};
  context.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  make_folder(results.parent_path());
  write_result(results, loaded.mesh, result, context);
  if (o.render || o.html) {
    IndexEntry pictures = write_pictures(results, o.outdir, loaded.mesh, result, context,
                                         {.png = o.render, .render = {.width = o.render_size}, .html = o.html,
                                          .thumbnail = entry != nullptr});
    if (entry) *entry = std::move(pictures);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t fracture = 0;
  for (auto f : result.fracture) fracture += f;
  std::string line = fmt::format("{}: {} faces ({} fracture), {} edge lines, {:.2f} s", input.string(),
                                 result.labels.count, fracture, result.lines.size(), seconds);
  if (result.welded_vertices) line += fmt::format("; welded {} coincident vertices", result.welded_vertices);
  if (result.flipped_triangles) line += fmt::format("; re-oriented {} triangles", result.flipped_triangles);
  for (const auto& warning : result.warnings) line += fmt::format("; warning: {}", warning);
  return line;
}

/// Heap worth faulting in ahead (prefault_heap) for `items` run `jobs` at
/// a time: ten times the file sizes of the `jobs` largest inputs, from 2 to
/// 32 MiB. A binary PLY of a 35k-vertex fragment, 1.3 MB, touches about
/// 13 MiB of heap; larger scans' per-vertex arrays get huge pages of their
/// own, so more would only be cleared and not used (bench/README.md).
std::size_t heap_to_prefault(const std::vector<BatchItem>& items, unsigned jobs) {
  std::vector<std::uintmax_t> sizes;
  for (const BatchItem& item : items) {
    std::error_code ec;
    const std::uintmax_t size = item.problem.empty() ? fs::file_size(item.input, ec) : 0;
    sizes.push_back(ec ? 0 : size);
  }
  const std::size_t largest = std::min<std::size_t>(std::max(1u, jobs), sizes.size());
  std::partial_sort(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(largest), sizes.end(),
                    std::greater<>());
  std::uintmax_t bytes = 0;
  for (std::size_t i = 0; i < largest; ++i) bytes += 10 * sizes[i];
  constexpr std::uintmax_t mib = std::uintmax_t{1} << 20;
  return static_cast<std::size_t>(
      std::clamp<std::uintmax_t>((bytes + 2 * mib - 1) / (2 * mib) * 2 * mib, 2 * mib, 32 * mib));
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
  make_folder(o.outdir);
  std::vector<BatchItem> items = plan_batch(o.inputs, o.outdir);
  prefault_heap(heap_to_prefault(items, o.jobs));
  for (const fs::path& set : incomplete_result_sets(o.outdir))
    if (std::none_of(items.begin(), items.end(), [&](const BatchItem& item) { return item.results == set; }))
      fmt::print(stderr,
                 "sherd: warning: {}.*: incomplete result set from an earlier run (its .json is missing); "
                 "segment its input again, or delete it\n",
                 set.string());
  // Pictures of several fragments get an index page.
  const auto is_folder = [](const std::string& in) {
    std::error_code ec;
    return fs::is_directory(in, ec);
  };
  const bool index = (o.render || o.html) &&
                     (items.size() > 1 || std::any_of(o.inputs.begin(), o.inputs.end(), is_folder));
  std::vector<IndexEntry> entries(index ? items.size() : 0);

  Lines lines(items.size(), !o.quiet);
  std::vector<char> failed(items.size(), 0);
  for (std::size_t i = 0; i < items.size(); ++i)
    if (!items[i].problem.empty()) {
      failed[i] = 1;
      const std::string line = fmt::format("{}: {}", items[i].input.string(), items[i].problem);
      if (index) entries[i] = failed_entry(items[i].input, line);
      lines.finished(line, true);
    }
  tbb::task_arena arena(static_cast<int>(std::max(1u, o.jobs)));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, items.size(), [&](std::size_t i) {
      const BatchItem& item = items[i];
      if (!item.problem.empty()) return;
      std::string line;
      try {
        line = run_one(item.input, item.results, params, o, index ? &entries[i] : nullptr);
      } catch (const Error& e) {
        line = e.what();
        failed[i] = 1;
      } catch (const std::exception& e) {
        line = fmt::format("{}: internal error: {}", item.input.string(), e.what());
        failed[i] = 1;
      }
      if (index && failed[i]) entries[i] = failed_entry(item.input, line);
      lines.finished(line, failed[i] != 0);
    });
  });
  // The summary, in input order whatever order the inputs finished in.
  std::string not_segmented;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (failed[i]) not_segmented += (not_segmented.empty() ? "" : ", ") + items[i].input.string();
  const std::size_t failures = static_cast<std::size_t>(std::count(failed.begin(), failed.end(), 1));
  if (items.size() > 1)
    fmt::print("{} of {} fragments segmented, results in {}{}\n", items.size() - failures, items.size(), o.outdir,
               failures ? "; not segmented: " + not_segmented : "");
  if (index) write_index(o.outdir, entries);
  if (failures) exit_status = 1;
}

}  // namespace

void add_segment_command(CLI::App& app) {
  auto options = std::make_shared<SegmentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "segment",
      "Segment fragments into faces, label each face original or fracture, extract the edge lines.\n"
      "Writes OUTDIR/NAME.segmented.ply, OUTDIR/NAME.edges.obj and OUTDIR/NAME.json (last) per input NAME.ext.\n"
      "A folder is walked with its subfolders, mirrored under OUTDIR (SUB/NAME.ext: OUTDIR/SUB/NAME.*), leaving\n"
      "out hidden files, ._ forks and sherd's own results. Inputs that would write the same NAME keep their\n"
      "extension in it (frag.obj, frag.ply: frag.obj.*, frag.ply.*); those that still clash are not run.\n"
      "A bad input is one line on stderr and the others go on; the exit status is 1 if any input failed.");
  cmd->add_option("inputs", options->inputs, "mesh files (.ply .obj .off .stl) or folders of them")->required();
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
