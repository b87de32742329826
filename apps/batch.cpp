#include "batch.h"

#include "sherd/io/read_mesh.h"
#include "sherd/report/write_result.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <system_error>

namespace sherd::cli {
namespace {

namespace fs = std::filesystem;

bool is_mesh_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const auto& known = mesh_extensions();
  return std::find(known.begin(), known.end(), ext) != known.end();
}

/// The item for the file `path`, or why there is none.
BatchItem file_item(const fs::path& path, fs::path results) {
  std::error_code ec;
  if (fs::exists(path, ec)) return {path, std::move(results), {}};
  if (ec) return {path, {}, "cannot reach: " + ec.message()};
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path target = fs::read_symlink(path, ec);
    return {path, {}, fmt::format("dangling link (to {}): no such file", target.string())};
  }
  return {path, {}, "no such file or folder"};
}

/// Appends the mesh files under `folder` to `items`, their results under
/// `results`; `walked` holds the folders already walked (canonical paths),
/// so that a link back up does not loop.
void walk(const fs::path& folder, const fs::path& results, std::set<fs::path>& walked,
          std::vector<BatchItem>& items) {
  std::error_code ec;
  if (!walked.insert(fs::canonical(folder, ec)).second) return;
  std::vector<fs::directory_entry> entries;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(*it);
  if (ec) {
    items.push_back({folder, {}, "cannot read folder: " + ec.message()});
    return;
  }
  std::sort(entries.begin(), entries.end());
  for (const fs::directory_entry& entry : entries) {
    const fs::path& path = entry.path();
    const std::string name = path.filename().string();
    if (name.starts_with('.')) continue;  // hidden, a macOS "._" fork, or a temporary file being written
    if (entry.is_directory(ec))
      walk(path, results / name, walked, items);
    else if (is_mesh_file(path) && !is_result_file(path))
      items.push_back(file_item(path, results / path.stem()));
  }
}

/// The runnable items by the result set they would write.
std::map<fs::path, std::vector<std::size_t>> by_results(const std::vector<BatchItem>& items) {
  std::map<fs::path, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].problem.empty()) groups[items[i].results].push_back(i);
  return groups;
}

/// One file named twice for the same results (given, and found in a folder
/// given too) runs once.
void drop_repeats(std::vector<BatchItem>& items) {
  std::set<std::pair<fs::path, fs::path>> seen;
  std::erase_if(items, [&](const BatchItem& item) {
    if (!item.problem.empty()) return false;
    std::error_code ec;
    const fs::path file = fs::canonical(item.input, ec);
    return !seen.emplace(ec ? item.input : file, item.results).second;
  });
}

/// Inputs whose result sets clash keep their extension in NAME; those that
/// clash even so are refused.
void settle_names(std::vector<BatchItem>& items) {
  for (bool renamed = true; renamed;) {
    renamed = false;
    for (const auto& [results, group] : by_results(items))
      for (const std::size_t i : group)
        if (group.size() > 1 && results.filename() != items[i].input.filename()) {
          items[i].results.replace_filename(items[i].input.filename());
          renamed = true;
        }
  }
  for (const auto& [results, group] : by_results(items)) {
    if (group.size() < 2) continue;
    for (const std::size_t i : group) {
      std::string others;
      for (const std::size_t j : group)
        if (j != i) others += (others.empty() ? "" : ", ") + items[j].input.string();
      items[i].problem = fmt::format(
          "not segmented: its results {}.* would overwrite those of {}; segment the folder that holds them "
          "(its subfolders are mirrored under -o), or each into its own -o",
          (results.parent_path() / items[i].input.stem()).string(), others);
    }
  }
}

}  // namespace

std::vector<BatchItem> plan_batch(const std::vector<std::string>& inputs, const fs::path& outdir) {
  std::vector<BatchItem> items;
  std::set<fs::path> walked;
  for (const std::string& input : inputs) {
    const fs::path path(input);
    std::error_code ec;
    if (!fs::is_directory(path, ec)) {
      items.push_back(file_item(path, outdir / path.stem()));
      continue;
    }
    if (walked.contains(fs::canonical(path, ec))) continue;  // given twice, or inside a folder given before
    const std::size_t before = items.size();
    walk(path, outdir, walked, items);
    if (items.size() == before) items.push_back({path, {}, "folder holds no .ply, .obj, .off or .stl file"});
  }
  drop_repeats(items);
  settle_names(items);
  return items;
}

}  // namespace sherd::cli
