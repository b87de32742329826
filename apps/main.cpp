// sherd: segmentation of scanned relic fragments into original and fracture
// faces, with their edge feature lines (Xun et al. 2015, extended).
#include "commands.h"

#include "sherd/version.h"

#include <malloc.h>

int main(int argc, char** argv) {
  // Freed memory stays in the process for the next stage instead of going
  // back to the kernel: every fresh page costs a fault (~8 µs here), and
  // the stages allocate and free their temporaries in turn. Blocks of 4 MiB
  // and more are mapped on their own, and `segment` faults in the heap it
  // will need ahead (prefault_heap in huge_pages.cpp). Measured: see
  // bench/README.md.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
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
