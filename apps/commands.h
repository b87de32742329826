// The sherd subcommands. Each registers itself on the CLI11 app and runs
// from its callback; main() turns a sherd::Error into one line and exit 1.
#pragma once

#include "sherd/errors.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <exception>
#include <optional>
#include <string>

namespace sherd::cli {

/// Exit status a subcommand asks for (0 only when every input succeeded).
inline int exit_status = 0;

void add_segment_command(CLI::App& app);
void add_synth_command(CLI::App& app);
/// `sherd synth ...` runs `sherd-synth synth ...` from sherd's own folder.
void add_synth_forwarding(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

/// Keeps freed memory in the process and maps large blocks on their own
/// (apps/huge_pages.cpp); called first in main.
void set_heap_policy();

/// Faults `bytes` of heap in on huge pages, and the heap's head below its
/// first 2 MiB boundary on small ones, and frees them for later allocations
/// to reuse (apps/huge_pages.cpp).
void prefault_heap(std::size_t bytes);

/// After a failed parse of `app`: the line that names the first unknown
/// flag or subcommand left over, with the nearest known one; nothing when
/// no argument is left over.
[[nodiscard]] std::optional<std::string> explain_unknown_argument(const CLI::App& app);

/// Parses and runs `app`; a sherd::Error becomes one line on stderr and
/// exit 1, anything else an internal error and exit 2.
inline int run(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0)
      if (const auto line = explain_unknown_argument(app)) {
        fmt::print(stderr, "sherd: {}\n", *line);
        return e.get_exit_code();
      }
    return app.exit(e);
  } catch (const Error& e) {
    fmt::print(stderr, "sherd: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sherd: internal error: {}\n", e.what());
    return 2;
  }
  return exit_status;
}

}  // namespace sherd::cli
