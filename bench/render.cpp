// Speed of the pictures: segments one mesh, then times the sheet
// (render_sheet + PNG), the thumbnail and the page (result_page + write),
// each the median of `runs` runs, in one process, so that reading and
// segmenting are not counted.
//   sherd_bench_render MESH [RUNS]
#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"
#include "sherd/report/render_png.h"
#include "sherd/report/write_html.h"
#include "sherd/report/write_pictures.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <malloc.h>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace {

struct Timing {
  double wall = 0, cpu = 0;
};

Timing median_of(int runs, const std::function<void()>& work) {
  std::vector<Timing> times;
  for (int k = 0; k < runs; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    work();
    times.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                     static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC});
  }
  std::sort(times.begin(), times.end(), [](const Timing& a, const Timing& b) { return a.wall < b.wall; });
  return times[times.size() / 2];
}

}  // namespace

namespace sherd::cli {
void prefault_heap(std::size_t bytes);  // apps/huge_pages.cpp
}

int main(int argc, char** argv) {
  // As apps/main.cpp: freed memory stays for the next step.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  sherd::cli::prefault_heap(std::size_t{32} << 20);
  if (argc < 2) {
    fmt::print(stderr, "usage: sherd_bench_render MESH [RUNS]\n");
    return 2;
  }
  const int runs = argc > 2 ? std::max(1, std::stoi(argv[2])) : 3;
  const std::filesystem::path input = argv[1];
  const sherd::LoadedMesh loaded = sherd::read_mesh(input);
  const sherd::SegmentParams params;
  const sherd::SegmentResult result = sherd::segment(loaded.mesh, params);
  sherd::ResultContext context{input, loaded.input_positions, loaded.cleaning, params, 0, 0};
  const auto out = std::filesystem::temp_directory_path() / "sherd_bench_render";
  std::filesystem::create_directories(out);
  const Timing sheet = median_of(runs, [&] { sherd::write_render(out, loaded.mesh, result, context); });
  const Timing thumb = median_of(runs, [&] { (void)sherd::render_thumbnail(loaded.mesh, result); });
  Timing both;
  if (sherd::html_viewer_available())
    both = median_of(runs, [&] {
      sherd::write_pictures(out / input.stem(), out, loaded.mesh, result, context, {.png = true, .render = {}, .html = true, .thumbnail = true});
    });
  Timing page;
  if (sherd::html_viewer_available())
    page = median_of(runs, [&] { sherd::write_html(out, loaded.mesh, result, context); });
  const auto size = [&](const char* ext) {
    const auto p = out / (input.stem().string() + ext);
    return std::filesystem::exists(p) ? static_cast<double>(std::filesystem::file_size(p)) / 1048576.0 : 0.0;
  };
  fmt::print("{}: {} vertices, {} triangles; median of {} runs, wall (cpu)\n", input.filename().string(),
             loaded.mesh.vertex_count(), loaded.mesh.triangle_count(), runs);
  fmt::print("  --render sheet + PNG: {:.2f} s ({:.2f} s cpu), {:.1f} MiB\n", sheet.wall, sheet.cpu, size(".png"));
  fmt::print("  thumbnail:            {:.2f} s ({:.2f} s cpu)\n", thumb.wall, thumb.cpu);
  fmt::print("  --html page:          {:.2f} s ({:.2f} s cpu), {:.1f} MiB\n", page.wall, page.cpu, size(".html"));
  fmt::print("  all three (batch):    {:.2f} s ({:.2f} s cpu)\n", both.wall, both.cpu);
  std::filesystem::remove_all(out);
  return 0;
}
