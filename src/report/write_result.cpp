#include "sherd/report/write_result.h"

#include "sherd/errors.h"
#include "sherd/io/write_mesh.h"
#include "sherd/report/params_json.h"
#include "sherd/version.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <set>

namespace sherd {
namespace {

/// HSV (h in turns, s, v in [0,1]) to 8-bit RGB.
std::array<std::uint8_t, 3> hsv(double h, double s, double v) {
  h = (h - std::floor(h)) * 6;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
  }
  const auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * std::clamp(x, 0.0, 1.0))); };
  return {byte(r), byte(g), byte(b)};
}

constexpr std::string_view kPlySuffix = ".segmented.ply", kObjSuffix = ".edges.obj", kJsonSuffix = ".json";

/// `base` with `suffix` appended to its file name.
std::filesystem::path with_suffix(const std::filesystem::path& base, std::string_view suffix) {
  std::filesystem::path file = base;
  file += suffix;
  return file;
}

/// The base of a result set's PLY or OBJ ("out/frag.edges.obj" → "out/frag"),
/// empty for any other file.
std::filesystem::path result_base(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  for (const std::string_view suffix : {kPlySuffix, kObjSuffix})
    if (name.size() > suffix.size() && name.ends_with(suffix))
      return file.parent_path() / name.substr(0, name.size() - suffix.size());
  return {};
}

}  // namespace

std::array<std::filesystem::path, 3> result_paths(const std::filesystem::path& base) {
  return {with_suffix(base, kPlySuffix), with_suffix(base, kObjSuffix), with_suffix(base, kJsonSuffix)};
}

bool is_result_file(const std::filesystem::path& file) { return !result_base(file).empty(); }

std::vector<std::filesystem::path> incomplete_result_sets(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  std::set<fs::path> incomplete;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    const fs::path base = result_base(it->path());
    std::error_code unknown;
    if (!base.empty() && !fs::exists(with_suffix(base, kJsonSuffix), unknown) && !unknown) incomplete.insert(base);
  }
  return {incomplete.begin(), incomplete.end()};
}

std::array<std::uint8_t, 3> face_colour(std::int32_t face, bool fracture) {
  if (face < 0) return {40, 40, 40};
  constexpr double golden = 0.6180339887498949;
  const double step = std::fmod(face * golden, 1.0);
  if (fracture) return hsv(-0.02 + 0.13 * step, 0.85, 0.95 - 0.15 * std::fmod(face * 0.37, 1.0));
  return hsv(0.25 + 0.45 * step, 0.35 + 0.3 * std::fmod(face * 0.71, 1.0), 0.85);
}

nlohmann::json result_report(const Mesh& mesh, const SegmentResult& r, const ResultContext& c) {
  using nlohmann::json;
  json report;
  report["sherd_version"] = version;
  report["input"] = c.input.string();
  json params = params_to_json(c.params);
  params["roughness_threshold_used"] = r.threshold.value;
  if (r.fit_threshold) params["fit_threshold_used"] = r.fit_threshold->value;
  report["parameters"] = params;
  const auto threshold_report = [](const RoughThreshold& t, const char* measure) {
    return json{{"value", t.value},
                {"automatic", t.automatic},
                {"method", t.automatic ? fmt::format("otsu on log10 {} of the faces, clamped", measure) : "given"},
                {"otsu", t.otsu},
                {"separability", t.separability},
                {"weak", t.weak}};
  };
  report["roughness_threshold"] = threshold_report(r.threshold, "e_kr");
  if (r.fit_threshold) report["fit_threshold"] = threshold_report(*r.fit_threshold, "fit residual");
  report["mesh"] = {{"vertices", mesh.vertex_count()},
                    {"triangles", mesh.triangle_count()},
                    {"mean_edge_length", c.mean_edge},
                    {"pieces", r.pieces.size() + r.small_pieces},
                    {"small_pieces", r.small_pieces}};
  // The scale the faces were judged at, in the mesh's own units.
  json pieces = json::array();
  for (const PieceReport& piece : r.pieces) {
    json entry{{"vertices", piece.vertices},
               {"analysis_vertices", piece.analysis_vertices},
               {"analysis_edge_length", piece.analysis_edge},
               {"resampled", piece.resampled},
               {"faces", piece.faces},
               {"fracture_faces", piece.fracture_faces},
               {"roughness_threshold", piece.threshold.value},
               {"ball_radius", piece.ball_radius},
               {"ball_radius_length", piece.ball_radius_length},
               {"larger_ball_turns_original", piece.larger_ball_turns_original}};
    if (piece.fit_threshold) entry["fit_threshold"] = piece.fit_threshold->value;
    pieces.push_back(std::move(entry));
  }
  report["scale"] = {{"analysis_edge_length", r.analysis_edge},
                     {"analysis_vertices", r.pieces.empty() ? 0 : r.pieces.front().analysis_vertices},
                     {"resampled", !r.pieces.empty() && r.pieces.front().resampled},
                     {"ball_radius", r.pieces.empty() ? 0.0 : r.pieces.front().ball_radius},
                     {"ball_radius_length", r.pieces.empty() ? 0.0 : r.pieces.front().ball_radius_length},
                     {"pieces", std::move(pieces)}};
  report["cleaning"] = {{"format", c.cleaning.format},
                        {"file_vertices", c.cleaning.file_vertices},
                        {"file_faces", c.cleaning.file_faces},
                        {"welded_vertices", c.cleaning.welded_vertices + r.welded_vertices},
                        {"flipped_triangles", r.flipped_triangles},
                        {"dropped_repeated_corner", c.cleaning.dropped_repeated_corner},
                        {"dropped_zero_area", c.cleaning.dropped_zero_area},
                        {"unreferenced_vertices", c.cleaning.unreferenced_vertices}};
  std::size_t fracture_faces = 0;
  for (auto f : r.fracture) fracture_faces += f;
  std::array<std::size_t, 3> kinds{};
  for (const auto& line : r.lines) ++kinds[static_cast<int>(line.kind)];
  report["summary"] = {{"faces", r.labels.count},
                       {"fracture_faces", fracture_faces},
                       {"original_faces", static_cast<std::size_t>(r.labels.count) - fracture_faces},
                       {"edge_lines", r.lines.size()},
                       {"outline_lines", kinds[0]},
                       {"fracture_ridge_lines", kinds[1]},
                       {"crease_lines", kinds[2]},
                       {"grown_faces", r.counts.grown_faces},
                       {"noise_faces_merged", r.counts.noise_faces_merged},
                       {"thin_faces_dissolved", r.counts.thin_faces_dissolved},
                       {"rough_patches_split", r.counts.rough_patches_split},
                       {"edge_strips_dissolved", r.counts.edge_strips_dissolved},
                       {"faces_before_merging", r.counts.faces_before_merging},
                       {"similar_merges", r.counts.similar_merges},
                       {"enclosed_merges", r.counts.enclosed_merges},
                       {"cylinder_merges", r.counts.cylinder_merges},
                       {"splinter_merges", r.counts.splinter_merges},
                       {"plane_merges", r.counts.plane_merges},
                       {"plane_splits", r.counts.plane_splits},
                       {"seam_vertices_moved", r.counts.seam_vertices_moved}};
  json faces = json::array();
  for (const auto& f : r.faces)
    faces.push_back({{"id", f.id},
                     {"type", f.fracture ? "fracture" : "original"},
                     {"vertices", f.vertex_count},
                     {"area", f.area},
                     {"normal", {f.mean_normal.x(), f.mean_normal.y(), f.mean_normal.z()}},
                     {"mean_roughness", f.mean_roughness},
                     {"neighbours", f.neighbours},
                     {"boundary_length", f.boundary_length}});
  report["faces"] = std::move(faces);
  json lines = json::array();
  for (std::size_t i = 0; i < r.lines.size(); ++i) {
    const auto& line = r.lines[i];
    lines.push_back({{"id", i},
                     {"faces", {line.face_a, line.face_b}},
                     {"kind", to_string(line.kind)},
                     {"closed", line.closed},
                     {"length", line.length},
                     {"vertices", line.vertices}});
  }
  report["lines"] = std::move(lines);
  json timings = json::object();
  for (const auto& [stage, seconds] : r.timings) timings[stage] = seconds;
  timings["total"] = c.total_seconds;
  report["timings_s"] = std::move(timings);
  report["warnings"] = r.warnings;
  return report;
}

std::array<std::filesystem::path, 3> write_result(const std::filesystem::path& base, const Mesh& mesh,
                                                  const SegmentResult& r, const ResultContext& c) {
  const std::array<std::filesystem::path, 3> paths = result_paths(base);
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint8_t> fracture(n, 0), red(n), green(n), blue(n);
  // Colours per face once (index 0: no face), then looked up per vertex.
  std::vector<std::array<std::uint8_t, 3>> colours{face_colour(-1, false)};
  for (std::int32_t f = 0; f < r.labels.count; ++f) colours.push_back(face_colour(f, r.fracture[f] != 0));
  for (std::size_t v = 0; v < n; ++v) {
    const std::int32_t f = r.labels.face_of_vertex[v];
    fracture[v] = f >= 0 ? r.fracture[f] : 0;
    const auto& rgb = colours[f + 1];
    red[v] = rgb[0], green[v] = rgb[1], blue[v] = rgb[2];
  }
  std::vector<PlyVertexProperty> properties = {
      {"segment", std::span<const std::int32_t>(r.labels.face_of_vertex)},
      {"fracture", std::span<const std::uint8_t>(fracture)},
      {"edge", std::span<const std::uint8_t>(r.edge)},
      {"roughness", std::span<const float>(r.roughness)},
      {"red", std::span<const std::uint8_t>(red)},
      {"green", std::span<const std::uint8_t>(green)},
      {"blue", std::span<const std::uint8_t>(blue)},
  };
  if (!r.fit_residual.empty()) properties.push_back({"fit_residual", std::span<const float>(r.fit_residual)});
  std::error_code ec;
  std::filesystem::remove(paths[2], ec);
  if (ec) throw IoError(paths[2], "cannot remove the earlier result: " + ec.message());
  try {
    const auto start = std::chrono::steady_clock::now();
    write_ply(paths[0], mesh, properties, c.input_positions);
    std::vector<std::vector<std::uint32_t>> polylines;
    polylines.reserve(r.lines.size());
    for (const auto& line : r.lines) polylines.push_back(line.vertices);
    write_obj_polylines(paths[1], mesh, polylines, c.input_positions);
    nlohmann::json report = result_report(mesh, r, c);
    report["timings_s"]["write"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string json = report.dump(1, ' ', false, nlohmann::json::error_handler_t::replace);
    write_file_atomically(paths[2], [&](std::ostream& out) { out << json << '\n'; });
  } catch (...) {
    for (const auto& path : paths) std::filesystem::remove(path, ec);
    throw;
  }
  return paths;
}

}  // namespace sherd
