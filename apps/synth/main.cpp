// sherd-synth: the synthetic fragment generator as its own executable.
// Users call it as `sherd synth ...`, which runs this program beside the
// sherd binary (see apps/main.cpp): only the generator links OpenVDB, whose
// libraries take about 60 ms to load and initialise — longer than sherd
// needs to segment a 35k-vertex fragment.
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"sherd synth: labelled synthetic fragments for evaluation and calibration.", "sherd"};
  app.require_subcommand(1);
  sherd::cli::add_synth_command(app);
  return sherd::cli::run(app, argc, argv);
}
