// sherd: segmentation of scanned relic fragments into original and fracture
// faces, with their edge feature lines (Xun et al. 2015, extended).
#include "commands.h"

#include "sherd/version.h"

int main(int argc, char** argv) {
  // How freed memory is kept, and where `segment` faults in the heap it
  // will need ahead: huge_pages.cpp.
  sherd::cli::set_heap_policy();
  CLI::App app{
      "sherd: segments a scanned fragment into faces, tells original surface from fracture\n"
      "surface, and extracts the edge feature lines between faces."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sherd ") + sherd::version);
  sherd::cli::add_segment_command(app);
  sherd::cli::add_synth_forwarding(app);
  sherd::cli::add_eval_command(app);
  sherd::cli::add_calibrate_command(app);
  return sherd::cli::run(app, argc, argv);
}
