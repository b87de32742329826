#include "sherd/pipeline.h"

#include "concurrent_sets.h"

#include "sherd/edge_points.h"
#include "sherd/errors.h"
#include "sherd/normals.h"
#include "sherd/seed_order.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <numeric>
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

/// Maps a scan result from internal to input order and numbers its faces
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

/// Adds each stage's time to the stage of that name in `total` (appended
/// when new): the pieces of a scan run the same stages.
void add_timings(StageTimings& total, const StageTimings& more) {
  for (const auto& [name, seconds] : more) {
    auto it = std::find_if(total.begin(), total.end(), [&](const auto& t) { return t.first == name; });
    if (it == total.end()) total.emplace_back(name, seconds);
    else it->second += seconds;
  }
}

/// Connected piece of every vertex over the mesh edges (-1: no neighbour,
/// a vertex no triangle uses), numbered by smallest vertex; returns the
/// number of pieces. Joined over the edges in parallel.
std::int32_t connected_pieces(const Csr& neighbours, std::vector<std::int32_t>& piece) {
  const std::size_t n = neighbours.rows();
  ConcurrentSets sets(n);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(n), 16384), [&](const auto& range) {
    for (std::uint32_t v = range.begin(); v != range.end(); ++v)
      for (std::uint32_t u : neighbours[v])
        if (u > v) sets.unite(v, u);
  });
  return sets.number(piece, -1, [&](std::uint32_t v) { return neighbours.degree(v) > 0; });
}

void require(bool ok, const char* what) {
  if (!ok) throw InvalidParams(what);
}

/// Vertices of every face.
std::vector<std::size_t> face_sizes(const FaceLabels& labels) {
  std::vector<std::size_t> size(labels.count, 0);
  for (std::int32_t f : labels.face_of_vertex)
    if (f >= 0) ++size[f];
  return size;
}

/// Little fracture: under this share of the vertices typed fracture. Where
/// a break reads as smooth as the surface, what stays rough is the rounding
/// of edges and noise spots, or one small piece of the break. Of 455
/// synthetic fragments typed correctly, the least fracture was a thin
/// bowl's 7.7 %, of the real scans cake_part04's 8.3 %; of the breaks
/// missed, the most fracture left was 4.9 % (bench/README.md, "Smooth
/// breaks" and "Session 11: the breaks missed").
constexpr double little_fracture = 0.05;

/// Maps a result computed on the repaired mesh back to the mesh it was
/// repaired from: every vertex gets the labels, roughness and edge flag of
/// its analysis vertex, a line runs over the first vertex of each of its
/// analysis vertices, face vertex counts count input
/// vertices, and the repair counts are recorded. Triangles and face ids are
/// unchanged (analysis vertices are numbered in input order).
void map_to_input(SegmentResult& r, const RepairedMesh& repaired) {
  r.welded_vertices = repaired.welded_vertices;
  r.flipped_triangles = repaired.flipped_triangles;
  if (repaired.welded_vertices == 0) return;  // then analysis vertex v is input vertex v
  const std::vector<std::uint32_t>& analysis = repaired.analysis_vertex;
  const auto per_input_vertex = [&](auto& values) {
    std::remove_reference_t<decltype(values)> mapped(analysis.size());
    for (std::size_t v = 0; v < analysis.size(); ++v) mapped[v] = values[analysis[v]];
    values = std::move(mapped);
  };
  per_input_vertex(r.labels.face_of_vertex);
  per_input_vertex(r.roughness);
  if (!r.fit_residual.empty()) per_input_vertex(r.fit_residual);
  per_input_vertex(r.rough);
  per_input_vertex(r.edge);
  std::vector<std::uint32_t> first_input(analysis.size() - repaired.welded_vertices);
  for (std::size_t v = analysis.size(); v-- > 0;) first_input[analysis[v]] = static_cast<std::uint32_t>(v);
  for (EdgeLine& line : r.lines)
    for (std::uint32_t& v : line.vertices) v = first_input[v];
  for (FaceDescriptor& face : r.faces) face.vertex_count = 0;
  for (const std::int32_t f : r.labels.face_of_vertex)
    if (f >= 0) ++r.faces[f].vertex_count;
}

}  // namespace

void validate(const SegmentParams& p) {
  require(p.resampling.analysis_vertices >= 1000 && p.resampling.analysis_vertices <= 10'000'000,
          "analysis vertices must be in 1000..10000000");
  require(p.resampling.resample_above >= 1 && p.resampling.resample_above <= 100,
          "resample above must be in [1, 100]");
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
  require(p.roughness_scale.max_factor >= 1 && p.roughness_scale.max_factor <= 4,
          "the ball radius max factor must be in [1, 4]");
  require(p.roughness_scale.switch_share > 0 && p.roughness_scale.switch_share <= 1,
          "the scale switch share must be in (0, 1]");
  require(p.roughness_scale.sample_every >= 1 && p.roughness_scale.converse_sample_every >= 1,
          "the scale check's sample spacing must be at least 1");
  require(p.face_types.tau >= 0 && p.face_types.tau <= 1, "tau must be in [0, 1]");
  require(p.thin.min_width >= 0 && p.thin.min_width <= 255, "thin face width must be in 0..255");
  require(p.seams.strip_width >= 0 && p.seams.strip_width <= 255, "edge strip width must be in 0..255");
  require(p.face_types.seam_rings >= 0 && p.face_types.seam_rings <= 255, "seam rings must be in 0..255");
  require(p.merging.gamma >= 0 && p.merging.gamma <= 180, "gamma must be in [0, 180] degrees");
  require(p.merging.rho >= 0 && p.merging.rho <= 1, "rho must be in [0, 1]");
  require(p.merging.split_ratio >= 0, "split ratio must be at least 0");
  require(p.merging.split_share > 0 && p.merging.split_share <= 0.5, "split share must be in (0, 0.5]");
  require(p.patches.factor >= 1, "rough patch factor must be at least 1");
  require(p.patches.min_share >= 0 && p.patches.min_share <= 1, "rough patch share must be in [0, 1]");
  require(p.seams.rings >= -1 && p.seams.rings <= 255, "seam refinement rings must be in -1..255");
}

StageCounts& StageCounts::operator+=(const StageCounts& o) {
  grown_faces += o.grown_faces;
  noise_faces_merged += o.noise_faces_merged;
  thin_faces_dissolved += o.thin_faces_dissolved;
  rough_patches_split += o.rough_patches_split;
  edge_strips_dissolved += o.edge_strips_dissolved;
  faces_before_merging += o.faces_before_merging;
  similar_merges += o.similar_merges;
  enclosed_merges += o.enclosed_merges;
  cylinder_merges += o.cylinder_merges;
  splinter_merges += o.splinter_merges;
  plane_merges += o.plane_merges;
  plane_splits += o.plane_splits;
  seam_vertices_moved += o.seam_vertices_moved;
  return *this;
}

namespace {

/// Stages 1–3 and 6 on `p`, whose mesh, order and adjacency are set, and
/// with `faces` stages 4–5 for its parameters: the seed order and stages
/// 4–5 (one thread) run beside the roughness (parallel), which reads
/// neither. Their timings overlap.
void prepare_surface(PreparedMesh& p, std::span<const std::uint8_t> boundary_edge,
                     const SmoothingParams& smoothing, const RoughnessParams& roughness,
                     const SegmentParams* faces) {
  p.smoothing = smoothing;
  p.roughness_params = roughness;
  auto& t = p.timings;
  p.smoothed = timed(t, "smoothing", [&] { return laplace_smooth(p.mesh.positions, p.neighbours, boundary_edge, smoothing); });
  p.normals = timed(t, "normals", [&] { return vertex_normals(p.smoothed, p.mesh.triangles, p.triangles_of_vertex); });
  StageTimings growing_timings, roughness_timings;
  tbb::parallel_invoke(
      [&] {
        p.seeds = timed(growing_timings, "seed_order",
                        [&] { return seed_order(flatness(p.normals, p.neighbours), p.neighbours); });
        if (!faces) return;
        p.grown = grow_faces(p.normals, p.neighbours, p.seeds, faces->growing, faces->noise, faces->thin);
        add_timings(growing_timings, p.grown->timings);
      },
      [&] {
        timed(roughness_timings, "roughness", [&] {
          p.bending = bending_energy(p.smoothed, p.normals, p.neighbours, p.mean_edge);
          p.roughness = integrate_over_ball(p.smoothed, p.bending, p.neighbours, p.mean_edge, roughness,
                                            p.normals, roughness.fit_residual ? &p.fit_residual : nullptr);
        });
      });
  add_timings(t, growing_timings);
  add_timings(t, roughness_timings);
}

}  // namespace

GrownFaces grow_faces(std::span<const Vec3> normals, const Csr& neighbours,
                      std::span<const std::uint32_t> seeds, const RegionGrowingParams& growing,
                      const NoiseFaceParams& noise, const ThinFaceParams& thin) {
  GrownFaces g;
  g.growing = growing, g.noise = noise, g.thin = thin;
  auto& t = g.timings;
  g.labels = timed(t, "region_growing", [&] { return grow_regions(normals, neighbours, seeds, growing); });
  g.grown_faces = g.labels.count;
  g.noise_faces_merged =
      timed(t, "noise_faces", [&] { return merge_noise_faces(g.labels, normals, neighbours, noise); });
  g.thin_faces_dissolved =
      timed(t, "thin_faces", [&] { return dissolve_thin_faces(g.labels, normals, neighbours, thin); });
  return g;
}

PreparedMesh prepare_analysis(const Mesh& mesh, const SmoothingParams& smoothing,
                              const RoughnessParams& roughness, const SegmentParams* faces) {
  PreparedMesh p;
  timed(p.timings, "vertex_order", [&] {
    p.order = spatial_order(mesh);
    p.mesh = reorder(mesh, p.order);
  });
  std::vector<std::uint8_t> boundary_edge;
  timed(p.timings, "adjacency", [&] {
    p.triangles_of_vertex = vertex_triangles(p.mesh);
    p.neighbours = vertex_neighbours(p.mesh, p.triangles_of_vertex, &boundary_edge);
    p.mean_edge = mean_edge_length(p.mesh, p.neighbours);
  });
  prepare_surface(p, boundary_edge, smoothing, roughness, faces);
  return p;
}

FaceAnalysis analyse_faces(const PreparedMesh& p, const SegmentParams& params) {
  validate(params);
  FaceAnalysis r;
  StageCounts& counts = r.counts;
  auto& t = r.timings;
  // Stages 4–5 as prepared, unless they were prepared for other parameters.
  const bool prepared = p.grown && p.grown->grown_with(params.growing, params.noise, params.thin);
  GrownFaces g =
      prepared ? *p.grown : grow_faces(p.normals, p.neighbours, p.seeds, params.growing, params.noise, params.thin);
  if (!prepared) add_timings(t, g.timings);
  FaceLabels grown = std::move(g.labels);
  counts.grown_faces = g.grown_faces;
  counts.noise_faces_merged = g.noise_faces_merged;
  counts.thin_faces_dissolved = g.thin_faces_dissolved;
  // ϖ always comes from e_{k,r}: the cylinder rule needs rough points that
  // see creases. The faces are judged by the fit residual when there is one.
  const auto interior = face_interior(grown, p.neighbours, params.face_types.seam_rings);
  const auto threshold_of = [&](std::span<const float> roughness, const RoughThresholdParams& bounds) {
    const FaceRoughness faces = face_roughness(grown, interior, roughness);
    return choose_rough_threshold(faces.median, bounds, faces.vertices);
  };
  // The roughness at the prepared ball, or at the larger one the scale
  // check chooses (then computed here, for this analysis only).
  std::vector<float> rescaled_roughness, rescaled_fit_residual;
  const std::vector<float>* roughness = &p.roughness;
  const std::vector<float>* fit_residual = &p.fit_residual;
  // ϖ (and ϖ_fit), then the face types judged by the fit residual and
  // ϖ_fit when there is one.
  const auto judge_faces = [&] {
    r.threshold = timed(t, "threshold", [&] {
      if (params.roughness.fit_residual) r.fit_threshold = threshold_of(*fit_residual, params.fit_threshold);
      return threshold_of(*roughness, params.threshold);
    });
    const RoughThreshold& judged = r.fit_threshold ? *r.fit_threshold : r.threshold;
    return timed(t, "face_types", [&] {
      return classify_faces(grown, interior, rough_points(r.fit_threshold ? *fit_residual : *roughness, judged.value),
                            params.face_types.tau);
    });
  };
  auto types = judge_faces();
  const auto scale_check_input = [&](const FaceLabels& faces, std::span<const std::uint8_t> fracture) {
    return ScaleCheckInput{
        .positions = p.smoothed,
        .normals = p.normals,
        .bending = p.bending,
        .neighbours = p.neighbours,
        .mean_edge = p.mean_edge,
        .faces = faces,
        .interior = interior,
        .fracture = fracture,
        .roughness = p.roughness_params,
        .threshold = params.roughness.fit_residual ? params.fit_threshold : params.threshold,
        .tau = params.face_types.tau};
  };
  r.scale = timed(t, "roughness_scale", [&] {
    return choose_roughness_scale(scale_check_input(grown, types), params.roughness_scale);
  });
  if (r.scale.ball_radius != p.roughness_params.ball_radius) {
    timed(t, "roughness", [&] {
      RoughnessParams larger = p.roughness_params;
      larger.ball_radius = r.scale.ball_radius;
      rescaled_roughness = integrate_over_ball(p.smoothed, p.bending, p.neighbours, p.mean_edge, larger, p.normals,
                                               larger.fit_residual ? &rescaled_fit_residual : nullptr);
    });
    roughness = &rescaled_roughness;
    fit_residual = &rescaled_fit_residual;
    types = judge_faces();
  }
  std::vector<std::uint8_t> rough = rough_points(*roughness, r.threshold.value);
  const RoughThreshold& judged = r.fit_threshold ? *r.fit_threshold : r.threshold;
  const std::span<const float> judged_roughness = r.fit_threshold ? *fit_residual : *roughness;
  // Where the break was found, the converse scale check (the types at the
  // largest ball against these) only reports, so it runs beside the stages
  // below, mostly on one thread, on a copy of the faces they change.
  const FaceLabels typed_faces = r.scale.break_found ? grown : FaceLabels{};
  const std::vector<std::uint8_t> typed = r.scale.break_found ? types : std::vector<std::uint8_t>{};
  StageTimings check_timings;
  MergeResult merged;
  tbb::parallel_invoke(
      [&] {
        if (!r.scale.break_found) return;
        r.larger_ball = timed(check_timings, "roughness_scale", [&] {
          return types_at_larger_ball(scale_check_input(typed_faces, typed), params.roughness_scale);
        });
      },
      [&] {
        // Skipped when the split is weak: the patches would be as uncertain.
        counts.rough_patches_split = timed(t, "rough_patches", [&] {
          if (judged.weak) return std::size_t{0};
          return split_rough_patches(grown, types, interior, judged_roughness, judged.value, p.neighbours,
                                     params.face_types.seam_rings, params.patches);
        });
        const SeamCounts seams = timed(
            t, "seams", [&] { return place_seams(grown, types, p.normals, p.neighbours, params.seams); });
        counts.edge_strips_dissolved = seams.strips_dissolved;
        counts.seam_vertices_moved = seams.vertices_moved;
        counts.faces_before_merging = grown.count;
        merged = timed(t, "merging", [&] {
          return merge_faces(grown, types, p.smoothed, p.normals, p.neighbours, rough, params.merging);
        });
      });
  add_timings(t, check_timings);
  counts.similar_merges = merged.similar_merges;
  counts.enclosed_merges = merged.enclosed_merges;
  counts.cylinder_merges = merged.cylinder_merges;
  counts.splinter_merges = merged.splinter_merges;
  counts.plane_merges = merged.plane_merges;
  counts.plane_splits = merged.plane_splits;
  const auto& input = p.order.input_vertex;
  r.labels.face_of_vertex = to_input_order(merged.labels.face_of_vertex, input);
  r.labels.count = merged.labels.count;
  r.fracture = std::move(merged.fracture);
  r.rough = to_input_order(rough, input);
  r.roughness = to_input_order(*roughness, input);
  if (!fit_residual->empty()) r.fit_residual = to_input_order(*fit_residual, input);

  std::size_t fracture_faces = 0;
  for (auto f : r.fracture) fracture_faces += f;
  if (p.mesh.vertex_count() < 100)
    r.warnings.push_back(fmt::format("tiny mesh ({} vertices): faces and roughness are unreliable", p.mesh.vertex_count()));
  if (r.labels.count == 1) r.warnings.push_back("the whole mesh is one face");
  if (judged.weak)
    r.warnings.push_back(fmt::format(
        "weak roughness split (separability {:.2f} < {:.2f}): face types may be unreliable, or the break "
        "too smooth to tell from the surface at this mesh resolution; look at the histogram of {} in the "
        ".segmented.ply (CloudCompare: scalar fields) and, if it has two humps, give {} between them "
        "(automatic: {:.3g}); with labelled fragments, sherd calibrate fits it",
        judged.separability, weak_separability, r.fit_threshold ? "fit_residual" : "roughness",
        r.fit_threshold ? "--fit-threshold" : "--roughness-threshold", judged.value));
  if (r.scale.ball_radius != p.roughness_params.ball_radius)
    r.warnings.push_back(fmt::format(
        "smooth break: with the roughness ball of radius {:g} edge lengths the faces read smooth, and one of {:g} "
        "({:.3g} in mesh units) turns {:.0f}% of the surface rough, so the faces are typed at {:g}; check the "
        "fracture labels (--ball-radius-max-factor 1 keeps {:g})",
        p.roughness_params.ball_radius, r.scale.ball_radius, r.scale.ball_radius * p.mean_edge,
        100 * r.scale.turned_share, r.scale.ball_radius, p.roughness_params.ball_radius));
  if (r.larger_ball.turned_original >= unstable_types_share)
    r.warnings.push_back(fmt::format(
        "face types depend on the scale: a roughness ball of {:g} edge lengths instead of {:g} turns {:.0f}% "
        "of the surface from fracture to original, where a break reads rougher at a larger ball, not "
        "smoother; the faces called fracture may be original surface with bumps or noise at the ball's "
        "scale, rougher there than a gentle break, and the types the wrong way round; look at the picture "
        "(--render), and with labelled fragments of this kind, sherd calibrate fits the thresholds",
        r.larger_ball.ball_radius, p.roughness_params.ball_radius, 100 * r.larger_ball.turned_original));
  if (fracture_faces == 0) r.warnings.push_back("no fracture face found: is this an unbroken surface?");
  else if (fracture_faces == r.fracture.size()) r.warnings.push_back("every face is a fracture face: no original surface found");
  const std::vector<std::size_t> sizes = face_sizes(merged.labels);
  const std::size_t labelled = std::accumulate(sizes.begin(), sizes.end(), std::size_t{0});
  std::size_t tiny = 0, fracture_vertices = 0;
  for (std::int32_t f = 0; f < r.labels.count; ++f) {
    tiny += 100 * sizes[f] < labelled;
    if (r.fracture[f]) fracture_vertices += sizes[f];
  }
  const auto share = [&](std::size_t count) { return static_cast<double>(count) / static_cast<double>(labelled); };
  if (fracture_faces > 0 && share(fracture_vertices) < little_fracture)
    r.warnings.push_back(fmt::format(
        "little fracture found ({} small face{}, {:.1f}% of the surface): the break may read as smooth as the "
        "surface, leaving only rounded edges, noise or a small piece of the break rough; look at the picture "
        "(--render), and with labelled fragments of this kind, sherd calibrate fits the thresholds",
        fracture_faces, fracture_faces == 1 ? "" : "s", 100 * share(fracture_vertices)));
  if (r.labels.count >= 10 && 2 * tiny > static_cast<std::size_t>(r.labels.count))
    r.warnings.push_back(fmt::format(
        "{} of {} faces hold under 1% of the vertices each: over-segmented, the scan may be noisier than "
        "the analysis scale handles; try --analysis-vertices {} or --smoothing-iterations {}",
        tiny, r.labels.count, std::max<std::size_t>(p.mesh.vertex_count() / 2, 1000), params.smoothing.iterations + 2));
  return r;
}

PreparedScan prepare(const Mesh& input, const SegmentParams& params) {
  validate(params);
  PreparedScan p;
  p.resampling = params.resampling;
  auto& t = p.timings;
  // Renumbered first, so that the repair, like every stage after it, walks
  // the mesh in Morton order (in a shuffled 1M-vertex file's own order it
  // took half the run, nearly every access a cache miss). Welding keeps
  // each position's first vertex, so the repaired mesh stays in that order.
  timed(t, "vertex_order", [&] {
    p.order = spatial_order(input);
    p.mesh = reorder(input, p.order);
  });
  // Welding in place (a scan with no coincident vertices is not copied),
  // then the adjacency, then orienting with the triangles across each edge
  // that the adjacency found (orienting changes neither the vertex–triangle
  // rows nor the neighbours nor which edges are open).
  timed(t, "welding", [&] {
    p.repair = weld_coincident_vertices(std::move(p.mesh), p.order);
    p.mesh = std::move(p.repair.mesh);
    p.repair.mesh = Mesh{};
  });
  std::vector<std::uint8_t> boundary_edge;
  std::vector<std::uint32_t> across;
  timed(t, "adjacency", [&] {
    p.triangles_of_vertex = vertex_triangles(p.mesh);
    p.neighbours = vertex_neighbours(p.mesh, p.triangles_of_vertex, &boundary_edge, &across);
    p.mean_edge = mean_edge_length(p.mesh, p.neighbours);
  });
  timed(t, "orienting", [&] { p.repair.flipped_triangles = orient_consistently(p.mesh, across); });
  across = {};
  std::vector<std::int32_t> piece_of_vertex;
  const std::int32_t piece_count = connected_pieces(p.neighbours, piece_of_vertex);
  // The only piece is analysed on the scan itself, unused vertices
  // included; several are gathered vertex by vertex.
  std::vector<std::vector<std::uint32_t>> members(piece_count);
  if (piece_count == 1) {
    members.front().resize(p.mesh.vertex_count());
    std::iota(members.front().begin(), members.front().end(), 0u);
  } else {
    for (std::uint32_t v = 0; v < piece_of_vertex.size(); ++v)
      if (piece_of_vertex[v] >= 0) members[piece_of_vertex[v]].push_back(v);
  }
  std::stable_sort(members.begin(), members.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  for (auto& vertices : members) {
    if (piece_count > 1 && vertices.size() < min_piece_vertices) {
      p.small_pieces.push_back(std::move(vertices));
      continue;
    }
    PreparedScan::Piece piece;
    piece.vertices = std::move(vertices);
    // The piece as a mesh of its own (the scan itself when it is the only one).
    Mesh own;
    if (piece_count > 1) {
      const std::int32_t id = piece_of_vertex[piece.vertices.front()];
      std::vector<std::uint32_t> local(p.mesh.vertex_count(), 0);
      for (std::uint32_t i = 0; i < piece.vertices.size(); ++i) local[piece.vertices[i]] = i;
      own.positions.reserve(piece.vertices.size());
      for (std::uint32_t v : piece.vertices) own.positions.push_back(p.mesh.positions[v]);
      for (const Triangle& tri : p.mesh.triangles)
        if (piece_of_vertex[tri[0]] == id) own.triangles.push_back({local[tri[0]], local[tri[1]], local[tri[2]]});
    }
    const Mesh& whole = piece_count > 1 ? own : p.mesh;
    const bool resample_it = static_cast<double>(piece.vertices.size()) >
                             params.resampling.resample_above * static_cast<double>(params.resampling.analysis_vertices);
    if (resample_it) {
      ResampledMesh coarse = timed(t, "resampling", [&] {
        const Csr own_neighbours = piece_count > 1 ? vertex_neighbours(whole) : Csr{};
        return resample(whole, piece_count > 1 ? own_neighbours : p.neighbours, params.resampling.analysis_vertices);
      });
      piece.cluster = std::move(coarse.cluster);
      piece.analysis = prepare_analysis(coarse.mesh, params.smoothing, params.roughness, &params);
    } else if (piece_count > 1) {
      piece.analysis = prepare_analysis(own, params.smoothing, params.roughness, &params);
    } else {
      // The scan itself, already in internal order with its adjacency.
      PreparedMesh& a = piece.analysis;
      a.order.input_vertex.resize(p.mesh.vertex_count());
      std::iota(a.order.input_vertex.begin(), a.order.input_vertex.end(), 0u);
      a.order.input_triangle.resize(p.mesh.triangle_count());
      std::iota(a.order.input_triangle.begin(), a.order.input_triangle.end(), 0u);
      a.mesh = p.mesh;
      a.neighbours = p.neighbours;
      a.triangles_of_vertex = p.triangles_of_vertex;
      a.mean_edge = p.mean_edge;
      prepare_surface(a, boundary_edge, params.smoothing, params.roughness, &params);
    }
    piece.analysis_edge = piece.analysis.mean_edge;
    add_timings(t, piece.analysis.timings);
    p.pieces.push_back(std::move(piece));
  }
  return p;
}

bool prepared_with(const PreparedScan& p, const SegmentParams& params) {
  if (params.resampling.analysis_vertices != p.resampling.analysis_vertices ||
      params.resampling.resample_above != p.resampling.resample_above)
    return false;
  if (p.pieces.empty()) return true;
  const PreparedMesh& a = p.pieces.front().analysis;
  return params.smoothing.iterations == a.smoothing.iterations &&
         params.roughness.ball_radius == a.roughness_params.ball_radius &&
         params.roughness.connected_ball == a.roughness_params.connected_ball &&
         params.roughness.fit_residual == a.roughness_params.fit_residual;
}

SegmentResult segment(const PreparedScan& p, const SegmentParams& params) {
  validate(params);
  if (!prepared_with(p, params))
    throw InvalidParams("segment: resampling, smoothing and roughness differ from those the mesh was prepared with");
  SegmentResult r;
  const std::size_t n = p.mesh.vertex_count();
  r.labels.face_of_vertex.assign(n, -1);
  r.roughness.assign(n, 0.0f);
  r.rough.assign(n, 0);
  if (params.roughness.fit_residual) r.fit_residual.assign(n, 0.0f);
  for (std::size_t k = 0; k < p.pieces.size(); ++k) {
    const PreparedScan::Piece& piece = p.pieces[k];
    const FaceAnalysis a = analyse_faces(piece.analysis, params);
    add_timings(r.timings, a.timings);
    timed(r.timings, "carry_back", [&] {
      // The piece's vertices are distinct: each i writes its own vertex.
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, piece.vertices.size(), 16384),
                        [&](const auto& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                            const std::uint32_t from =
                                piece.cluster.empty() ? static_cast<std::uint32_t>(i) : piece.cluster[i];
                            const std::uint32_t v = piece.vertices[i];
                            if (from == no_cluster || a.labels.face_of_vertex[from] < 0) continue;
                            r.labels.face_of_vertex[v] = a.labels.face_of_vertex[from] + r.labels.count;
                            r.roughness[v] = a.roughness[from];
                            r.rough[v] = a.rough[from];
                            if (!a.fit_residual.empty()) r.fit_residual[v] = a.fit_residual[from];
                          }
                        });
    });
    r.labels.count += a.labels.count;
    r.fracture.insert(r.fracture.end(), a.fracture.begin(), a.fracture.end());
    r.counts += a.counts;
    PieceReport report{
        .vertices = piece.vertices.size(),
        .analysis_vertices = piece.analysis.mesh.vertex_count(),
        .analysis_edge = piece.analysis_edge,
        .resampled = !piece.cluster.empty(),
        .faces = a.labels.count,
        .fracture_faces = static_cast<std::size_t>(std::count(a.fracture.begin(), a.fracture.end(), 1)),
        .threshold = a.threshold,
        .fit_threshold = a.fit_threshold,
        .ball_radius = a.scale.ball_radius,
        .ball_radius_length = a.scale.ball_radius * piece.analysis_edge,
        .larger_ball_turns_original = a.larger_ball.turned_original};
    if (k == 0) {
      r.threshold = a.threshold;
      r.fit_threshold = a.fit_threshold;
      r.analysis_edge = piece.analysis_edge;
    }
    std::vector<std::string> warnings = a.warnings;
    // Coarser than a third of the analysis resolution: faces narrower than
    // a few edges (rims, small breaks) are out of reach.
    if (3 * piece.analysis.mesh.vertex_count() < params.resampling.analysis_vertices &&
        piece.analysis.mesh.vertex_count() >= 100)
      warnings.push_back(fmt::format(
          "coarse mesh ({} vertices; sherd analyses at {}): narrow faces may be missed or misjudged; a finer scan helps",
          piece.analysis.mesh.vertex_count(), params.resampling.analysis_vertices));
    for (const std::string& w : warnings)
      r.warnings.push_back(p.pieces.size() > 1 ? fmt::format("piece {} of {}: {}", k + 1, p.pieces.size(), w) : w);
    r.pieces.push_back(std::move(report));
  }
  // Pieces too small to analyse: one original face each.
  r.small_pieces = p.small_pieces.size();
  for (const auto& vertices : p.small_pieces) {
    for (std::uint32_t v : vertices) r.labels.face_of_vertex[v] = r.labels.count;
    ++r.labels.count;
    r.fracture.push_back(0);
  }
  // Faces carried back from an analysis mesh meet in steps of the
  // analysis edge h, with single scan vertices and triangles standing out
  // across them; each would be an edge line of its own (a 1M-vertex
  // fragment had 130 lines where the same fragment at 20k has 22). Two
  // majority votes take most of that out (18 lines; four give 17), and
  // change no face's type.
  if (std::any_of(p.pieces.begin(), p.pieces.end(), [](const auto& piece) { return !piece.cluster.empty(); }))
    timed(r.timings, "seam_votes", [&] {
      if (vote_seams(r.labels, p.neighbours, 2) > 0) compact_labels(r.labels, r.fracture);
    });
  if (r.small_pieces > 0)
    r.warnings.push_back(fmt::format("{} loose piece{} of under {} vertices left unsegmented (one face each)",
                                     r.small_pieces, r.small_pieces == 1 ? "" : "s", min_piece_vertices));
  timed(r.timings, "edges", [&] {
    r.edge = edge_points(r.labels, p.neighbours);
    r.triangle_face = triangle_faces(p.mesh.triangles, r.labels);
    // Stubs under 2 h (h of the finest piece) are left out (edge_lines.h).
    double finest = 0;
    for (const PieceReport& piece : r.pieces)
      finest = finest > 0 ? std::min(finest, piece.analysis_edge) : piece.analysis_edge;
    r.lines = edge_lines(p.mesh, p.neighbours, p.triangles_of_vertex, r.triangle_face, r.fracture, 2 * finest);
    r.faces = describe_faces(p.mesh, r.labels, r.fracture, r.triangle_face, r.roughness, r.lines);
    map_to_input(r, p.repair);
    restore_input_order(r, p.order);
  });
  return r;
}

SegmentResult segment(const Mesh& mesh, const SegmentParams& params) {
  const PreparedScan prepared = prepare(mesh, params);
  SegmentResult result = segment(prepared, params);
  result.timings.insert(result.timings.begin(), prepared.timings.begin(), prepared.timings.end());
  return result;
}

}  // namespace sherd
