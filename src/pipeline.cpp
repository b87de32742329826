#include "sherd/pipeline.h"

#include "sherd/edge_points.h"
#include "sherd/errors.h"
#include "sherd/normals.h"
#include "sherd/seed_order.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <tuple>

namespace sherd {
namespace {

/// Runs `stage`, appending its wall time to `timings` under `name`.
template <class Stage>
auto timed(StageTimings& timings, const char* name, Stage&& stage) {
  const auto start = std::chrono::steady_clock::now();
  auto finish = [&] {
    timings.emplace_back(name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  if constexpr (std::is_void_v<decltype(stage())>) {
    stage();
    finish();
  } else {
    auto result = stage();
    finish();
    return result;
  }
}

/// Maps an internal-order result back to input order and numbers its faces
/// by their smallest input vertex.
void restore_input_order(SegmentResult& r, const VertexOrder& order) {
  r.labels.face_of_vertex = to_input_order(r.labels.face_of_vertex, order.input_vertex);
  r.roughness = to_input_order(r.roughness, order.input_vertex);
  if (!r.fit_residual.empty()) r.fit_residual = to_input_order(r.fit_residual, order.input_vertex);
  r.rough = to_input_order(r.rough, order.input_vertex);
  r.edge = to_input_order(r.edge, order.input_vertex);
  r.triangle_face = to_input_order(r.triangle_face, order.input_triangle);
  std::vector<std::int32_t> renumber(r.labels.count, -1);
  std::int32_t next = 0;
  for (std::int32_t& f : r.labels.face_of_vertex) {
    if (f < 0) continue;
    if (renumber[f] < 0) renumber[f] = next++;
    f = renumber[f];
  }
  for (std::int32_t& f : r.triangle_face)
    if (f >= 0) f = renumber[f];
  std::vector<std::uint8_t> fracture(r.fracture.size());
  std::vector<FaceDescriptor> faces(r.faces.size());
  for (std::size_t f = 0; f < r.faces.size(); ++f) {
    fracture[renumber[f]] = r.fracture[f];
    FaceDescriptor& d = faces[renumber[f]];
    d = std::move(r.faces[f]);
    d.id = renumber[f];
    for (std::int32_t& g : d.neighbours) g = renumber[g];
    std::sort(d.neighbours.begin(), d.neighbours.end());
  }
  r.fracture = std::move(fracture);
  r.faces = std::move(faces);
  for (EdgeLine& line : r.lines) {
    line.face_a = renumber[line.face_a];
    line.face_b = renumber[line.face_b];
    if (line.face_a > line.face_b) std::swap(line.face_a, line.face_b);
    for (std::uint32_t& v : line.vertices) v = order.input_vertex[v];
  }
  std::sort(r.lines.begin(), r.lines.end(), [](const EdgeLine& a, const EdgeLine& b) {
    return std::tie(a.face_a, a.face_b, a.vertices.front()) < std::tie(b.face_a, b.face_b, b.vertices.front());
  });
}

void require(bool ok, const char* what) {
  if (!ok) throw InvalidParams(what);
}

}  // namespace

void validate(const SegmentParams& p) {
  require(p.smoothing.iterations >= 0 && p.smoothing.iterations <= 1000, "smoothing iterations must be in 0..1000");
  require(p.growing.omega >= 0 && p.growing.omega <= 1, "omega must be in [0, 1]");
  require(p.growing.beta > 0 && p.growing.beta <= 180, "beta must be in (0, 180] degrees");
  require(p.noise.min_vertices >= 1, "the noise face size K must be at least 1");
  require(p.roughness.ball_radius > 0 && p.roughness.ball_radius <= 100,
          "the ball radius must be in (0, 100] mean edge lengths");
  const auto require_threshold = [](const RoughThresholdParams& t, const char* positive, const char* bounds) {
    require(!t.fixed || *t.fixed > 0, positive);
    require(t.log_floor > 0 && t.minimum > 0 && t.maximum >= t.minimum, bounds);
  };
  require_threshold(p.threshold, "the roughness threshold must be positive",
                    "automatic threshold bounds must satisfy 0 < floor, 0 < minimum <= maximum");
  require_threshold(p.fit_threshold, "the fit threshold must be positive",
                    "automatic fit threshold bounds must satisfy 0 < floor, 0 < minimum <= maximum");
  require(p.face_types.tau >= 0 && p.face_types.tau <= 1, "tau must be in [0, 1]");
  require(p.thin.min_width >= 0 && p.thin.min_width <= 255, "thin face width must be in 0..255");
  require(p.thin.edge_strip_width >= 0 && p.thin.edge_strip_width <= 255, "edge strip width must be in 0..255");
  require(p.face_types.seam_rings >= 0 && p.face_types.seam_rings <= 255, "seam rings must be in 0..255");
  require(p.merging.gamma >= 0 && p.merging.gamma <= 180, "gamma must be in [0, 180] degrees");
  require(p.merging.rho >= 0 && p.merging.rho <= 1, "rho must be in [0, 1]");
  require(p.patches.factor >= 1, "rough patch factor must be at least 1");
  require(p.patches.min_share >= 0 && p.patches.min_share <= 1, "rough patch share must be in [0, 1]");
  require(p.seams.rings >= -1 && p.seams.rings <= 255, "seam refinement rings must be in -1..255");
}

PreparedMesh prepare(const Mesh& mesh, const SmoothingParams& smoothing, const RoughnessParams& roughness) {
  PreparedMesh p;
  p.smoothing = smoothing;
  p.roughness_params = roughness;
  auto& t = p.timings;
  timed(t, "vertex_order", [&] {
    p.order = spatial_order(mesh);
    p.mesh = reorder(mesh, p.order);
  });
  std::vector<std::uint8_t> boundary_edge;
  timed(t, "adjacency", [&] {
    p.neighbours = vertex_neighbours(p.mesh, &boundary_edge);
    p.triangles_of_vertex = vertex_triangles(p.mesh);
    p.mean_edge = mean_edge_length(p.mesh, p.neighbours);
  });
  p.smoothed = timed(t, "smoothing", [&] { return laplace_smooth(p.mesh.positions, p.neighbours, boundary_edge, smoothing); });
  p.normals = timed(t, "normals", [&] { return vertex_normals(p.smoothed, p.mesh.triangles, p.triangles_of_vertex); });
  p.seeds = timed(t, "seed_order", [&] { return seed_order(flatness(p.normals, p.neighbours), p.neighbours); });
  timed(t, "roughness", [&] {
    p.bending = bending_energy(p.smoothed, p.normals, p.neighbours, p.mean_edge);
    p.roughness = integrate_over_ball(p.smoothed, p.bending, p.neighbours, p.mean_edge, roughness, p.normals,
                                      roughness.fit_residual ? &p.fit_residual : nullptr);
  });
  return p;
}

bool prepared_with(const PreparedMesh& p, const SegmentParams& params) {
  return params.smoothing.iterations == p.smoothing.iterations &&
         params.roughness.ball_radius == p.roughness_params.ball_radius &&
         params.roughness.connected_ball == p.roughness_params.connected_ball &&
         params.roughness.fit_residual == p.roughness_params.fit_residual;
}

SegmentResult segment(const PreparedMesh& p, const SegmentParams& params) {
  validate(params);
  if (!prepared_with(p, params))
    throw InvalidParams("segment: smoothing and roughness differ from those the mesh was prepared with");
  SegmentResult r;
  auto& t = r.timings;
  FaceLabels grown = timed(t, "region_growing", [&] { return grow_regions(p.normals, p.neighbours, p.seeds, params.growing); });
  r.grown_faces = grown.count;
  r.noise_faces_merged = timed(t, "noise_faces", [&] { return merge_noise_faces(grown, p.normals, p.neighbours, params.noise); });
  r.thin_faces_dissolved = timed(t, "thin_faces", [&] { return dissolve_thin_faces(grown, p.normals, p.neighbours, params.thin); });
  // ϖ always comes from e_{k,r}: the cylinder rule needs rough points that
  // see creases. The faces are judged by the fit residual when there is one.
  const auto interior = face_interior(grown, p.neighbours, params.face_types.seam_rings);
  const auto threshold_of = [&](std::span<const float> roughness, const RoughThresholdParams& bounds) {
    const FaceRoughness faces = face_roughness(grown, interior, roughness);
    return choose_rough_threshold(faces.median, bounds, faces.vertices);
  };
  r.threshold = timed(t, "threshold", [&] {
    if (params.roughness.fit_residual) r.fit_threshold = threshold_of(p.fit_residual, params.fit_threshold);
    return threshold_of(p.roughness, params.threshold);
  });
  r.roughness = p.roughness;
  r.fit_residual = p.fit_residual;
  r.rough = rough_points(p.roughness, r.threshold.value);
  // What the faces are judged by: the fit residual and ϖ_fit when there is one.
  const RoughThreshold& judged = r.fit_threshold ? *r.fit_threshold : r.threshold;
  const std::span<const float> judged_roughness = r.fit_threshold ? p.fit_residual : p.roughness;
  auto types = timed(t, "face_types", [&] {
    return classify_faces(grown, interior, rough_points(judged_roughness, judged.value), params.face_types.tau);
  });
  // Skipped when the split is weak: the patches would be as uncertain.
  r.rough_patches_split = timed(t, "rough_patches", [&] {
    if (judged.weak) return std::size_t{0};
    return split_rough_patches(grown, types, interior, judged_roughness, judged.value, p.neighbours,
                               params.face_types.seam_rings, params.patches);
  });
  r.edge_strips_dissolved =
      timed(t, "edge_strips", [&] { return dissolve_edge_strips(grown, types, p.normals, p.neighbours, params.thin); });
  r.faces_before_merging = grown.count;
  MergeResult merged = timed(t, "merging", [&] {
    return merge_faces(grown, types, p.normals, p.neighbours, r.rough, params.merging);
  });
  r.seam_vertices_moved = timed(t, "seams", [&] {
    return refine_seams(merged.labels, merged.fracture, p.normals, p.neighbours, params.seams);
  });
  r.labels = std::move(merged.labels);
  r.fracture = std::move(merged.fracture);
  r.similar_merges = merged.similar_merges;
  r.enclosed_merges = merged.enclosed_merges;
  r.cylinder_merges = merged.cylinder_merges;
  r.splinter_merges = merged.splinter_merges;
  timed(t, "edges", [&] {
    r.edge = edge_points(r.labels, p.neighbours);
    r.triangle_face = triangle_faces(p.mesh.triangles, r.labels);
    r.lines = edge_lines(p.mesh, p.neighbours, p.triangles_of_vertex, r.triangle_face, r.fracture);
    r.faces = describe_faces(p.mesh, r.labels, r.fracture, r.triangle_face, p.roughness, r.lines);
    restore_input_order(r, p.order);
  });

  std::size_t fracture_faces = 0;
  for (auto f : r.fracture) fracture_faces += f;
  if (p.mesh.vertex_count() < 100)
    r.warnings.push_back(fmt::format("tiny mesh ({} vertices): faces and roughness are unreliable", p.mesh.vertex_count()));
  if (r.labels.count == 1) r.warnings.push_back("the whole mesh is one face");
  if (judged.weak)
    r.warnings.push_back(fmt::format(
        "weak roughness split (separability {:.2f} < {:.2f}): face types may be unreliable; "
        "fit the threshold on labelled fragments with sherd calibrate",
        judged.separability, weak_separability));
  if (fracture_faces == 0) r.warnings.push_back("no fracture face found: is this an unbroken surface?");
  else if (fracture_faces == r.fracture.size()) r.warnings.push_back("every face is a fracture face: no original surface found");
  return r;
}

SegmentResult segment(const Mesh& mesh, const SegmentParams& params) {
  validate(params);
  const PreparedMesh prepared = prepare(mesh, params.smoothing, params.roughness);
  SegmentResult result = segment(prepared, params);
  result.timings.insert(result.timings.begin(), prepared.timings.begin(), prepared.timings.end());
  return result;
}

}  // namespace sherd
