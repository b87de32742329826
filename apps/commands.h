// The sherd subcommands. Each registers itself on the CLI11 app and runs
// from its callback; main() turns a sherd::Error into one line and exit 1.
#pragma once

#include <CLI/CLI.hpp>

namespace sherd::cli {

/// Exit status a subcommand asks for (0 only when every input succeeded).
inline int exit_status = 0;

void add_segment_command(CLI::App& app);
void add_synth_command(CLI::App& app);
/// `sherd synth ...` runs `sherd-synth synth ...` from sherd's own folder.
void add_synth_forwarding(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

}  // namespace sherd::cli
