// The files `sherd segment` writes for an input NAME.ext (the file
// contract, README "What it writes"): NAME.segmented.ply, NAME.edges.obj and NAME.json, the JSON
// last, so that a result set whose JSON is there is complete.
#pragma once

#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <span>
#include <vector>

namespace sherd {

/// What the report says about where the result came from.
struct ResultContext {
  std::filesystem::path input;
  /// The input's double positions (LoadedMesh::input_positions), written
  /// back as double; empty: the mesh's own, as float.
  std::span<const Eigen::Vector3d> input_positions;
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
/// cleaning (what loading dropped, and the vertices welded — STL's on
/// reading, the others' for the analysis — and triangles the analysis
/// re-oriented), per-face descriptors, per-line faces/kind/length/vertices,
/// per-stage timings and warnings.
[[nodiscard]] nlohmann::json result_report(const Mesh& mesh, const SegmentResult& result, const ResultContext& context);

/// The files of the result set `base` (OUTDIR/NAME): NAME.segmented.ply,
/// NAME.edges.obj, NAME.json.
[[nodiscard]] std::array<std::filesystem::path, 3> result_paths(const std::filesystem::path& base);

/// Whether `file` is named like the PLY or OBJ of a result set, which a
/// folder walk must not read back as an input.
[[nodiscard]] bool is_result_file(const std::filesystem::path& file);

/// The result sets under `folder` and its subfolders that a PLY or OBJ
/// stands for without their JSON (a run that was interrupted or ran out of
/// disk while writing them), as bases OUTDIR/NAME, sorted.
[[nodiscard]] std::vector<std::filesystem::path> incomplete_result_sets(const std::filesystem::path& folder);

/// Writes the result set `base` (its folder must exist), each file
/// atomically: first the old JSON goes, then the PLY and the OBJ come, the
/// JSON last; when a write fails, the rest of the set is removed too. So a
/// set is whole when its JSON is there, and never old files mixed with new.
/// The report's timings gain "write", the time of the PLY and OBJ; file
/// names that are not UTF-8 are written into it with U+FFFD for the bytes
/// that are not. Returns the paths.
/// \throw IoError when a file cannot be written or the old JSON removed.
std::array<std::filesystem::path, 3> write_result(const std::filesystem::path& base, const Mesh& mesh,
                                                  const SegmentResult& result, const ResultContext& context);

}  // namespace sherd
