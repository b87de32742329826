// The sherd subcommands. Each registers itself on the CLI11 app and runs
// from its callback; main() turns a sherd::Error into one line and exit 1.
#pragma once

#include "sherd/errors.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <exception>

namespace sherd::cli {

/// Exit status a subcommand asks for (0 only when every input succeeded).
inline int exit_status = 0;

void add_segment_command(CLI::App& app);
void add_synth_command(CLI::App& app);
/// `sherd synth ...` runs `sherd-synth synth ...` from sherd's own folder.
void add_synth_forwarding(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

/// Faults `bytes` of heap in on huge pages and frees them for later
/// allocations to reuse (apps/huge_pages.cpp).
void prefault_heap(std::size_t bytes);

/// Parses and runs `app`; a sherd::Error becomes one line on stderr and
/// exit 1, anything else an internal error and exit 2.
inline int run(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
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
