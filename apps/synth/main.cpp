// sherd-synth: the synthetic fragment generator as its own executable.
// Users call it as `sherd synth ...`, which runs this program beside the
// sherd binary (see apps/main.cpp): only the generator links OpenVDB, whose
// libraries take about 60 ms to load and initialise — longer than sherd
// needs to segment a 35k-vertex fragment.
#include "commands.h"

#include "sherd/errors.h"

#include <fmt/core.h>

int main(int argc, char** argv) {
  CLI::App app{"sherd synth: labelled synthetic fragments for evaluation and calibration.", "sherd"};
  app.require_subcommand(1);
  sherd::cli::add_synth_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const sherd::Error& e) {
    fmt::print(stderr, "sherd: {}\n", e.what());
    return 1;
  }
  return sherd::cli::exit_status;
}
