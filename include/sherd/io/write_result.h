// The files `sherd segment` writes for an input NAME.ext (SPEC, file
// contract): NAME.segmented.ply, NAME.edges.obj and NAME.json.
#pragma once

#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>

namespace sherd {

/// What the report says about where the result came from.
struct ResultContext {
  std::filesystem::path input;
  CleaningReport cleaning;
  SegmentParams params;
  double mean_edge = 0;
  double total_seconds = 0;
};

/// One colour per face: warm, saturated reds and oranges for fracture faces,
/// cool blues, greens and greys for original ones, so the two read apart at
/// a glance; neighbouring ids get distant hues.
[[nodiscard]] std::array<std::uint8_t, 3> face_colour(std::int32_t face, bool fracture);

/// The JSON report: parameters (with the automatic ones), mesh statistics,
/// cleaning, per-face descriptors, per-line faces/kind/length/vertices,
/// per-stage timings and warnings.
[[nodiscard]] nlohmann::json result_report(const Mesh& mesh, const SegmentResult& result, const ResultContext& context);

/// Writes the three files into `outdir` (which must exist), each atomically;
/// the report's timings gain "write", the time of the PLY and OBJ.
/// Returns their paths.
std::array<std::filesystem::path, 3> write_result(const std::filesystem::path& outdir, const Mesh& mesh,
                                                  const SegmentResult& result, const ResultContext& context);

}  // namespace sherd
