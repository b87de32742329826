// What a mistyped command line gets told: the unknown subcommand or flag by
// name, with the nearest known one, instead of CLI11's "A subcommand is
// required" or "argument was not expected".
#include "commands.h"

#include <fmt/ranges.h>

#include <algorithm>
#include <numeric>
#include <string_view>

namespace sherd::cli {
namespace {

/// Levenshtein distance: insertions, deletions and substitutions.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// " (did you mean X?)" for the known name nearest `word`, when it is at
/// most two edits away and those are at most a third of its letters (a
/// one-letter flag is near every other); else nothing.
std::string suggestion(std::string_view word, const std::vector<std::string>& known) {
  const std::string* best = nullptr;
  std::size_t best_distance = 3;
  for (const std::string& name : known)
    if (const std::size_t d = edit_distance(word, name); d < best_distance && 3 * d <= word.size())
      best = &name, best_distance = d;
  return best ? " (did you mean " + *best + "?)" : "";
}

std::vector<std::string> flags_of(const CLI::App& app) {
  std::vector<std::string> flags;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) flags.push_back("--" + name);
    for (const std::string& name : option->get_snames()) flags.push_back("-" + name);
  }
  return flags;
}

}  // namespace

std::optional<std::string> explain_unknown_argument(const CLI::App& app) {
  const std::vector<std::string> extra = app.remaining(true);
  const std::vector<CLI::App*> parsed = app.get_subcommands();
  const CLI::App& command = parsed.empty() ? app : *parsed.front();
  const std::string help = parsed.empty() ? "sherd --help" : "sherd " + command.get_name() + " --help";
  for (const std::string& arg : extra) {
    if (arg.starts_with('-')) {
      const std::string flag = arg.substr(0, arg.find('='));
      return fmt::format("unknown flag {}{}; {} lists the flags", flag, suggestion(flag, flags_of(command)),
                         help);
    }
    if (parsed.empty()) {
      std::vector<std::string> names;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        names.push_back(sub->get_name());
      return fmt::format("unknown subcommand '{}'{}; the subcommands are {}", arg, suggestion(arg, names),
                         fmt::join(names, ", "));
    }
  }
  return std::nullopt;
}

}  // namespace sherd::cli
