// sherd: segmentation of scanned relic fragments into original and fracture
// faces, with their edge feature lines (Xun et al. 2015, extended).
#include "commands.h"

#include "sherd/version.h"

#include <malloc.h>

int main(int argc, char** argv) {
  // Freed memory stays in the process for the next stage instead of going
  // back to the kernel: every fresh page costs a fault (~10 µs here), and
  // the stages allocate and free their temporaries in turn (see also
  // huge_pages.cpp). Measured on a 35k-vertex fragment: see bench/README.md.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // 32 MiB: more than a 35k-vertex fragment touches in all (about 14 MiB);
  // faulting it in on 2 MiB pages costs about 13 ms and saves about 30 ms of
  // 4 KiB faults there (35k: 53 -> 36 ms in the pipeline).
  sherd::cli::prefault_heap(std::size_t{32} << 20);
  // Blocks of 4 MiB and more (the per-vertex arrays of a large scan) are
  // mapped each on its own and handed back when freed. Kept in the heap,
  // they left it full of holes too small for the next stage's arrays: the
  // 3.94M-vertex brick peaked at 1,132 MiB with them there and at 886 MiB
  // mapped, and the 985k brick spent half the time in the kernel (0.19 s
  // against 0.36 s; their 2 MiB pages are faulted in whole, see
  // huge_pages.cpp). Set after prefault_heap, which needs its block in the
  // heap.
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
