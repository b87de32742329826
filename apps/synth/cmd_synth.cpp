// `sherd synth -o OUTDIR`: writes labelled synthetic fragments (the
// labelled PLY that `sherd eval` reads, vertex properties `int gt_facet`, `uchar gt_fracture`) and a
// manifest.json describing each file and its true facets (issue 3).
//
// Each object × level × index is one file, OUTDIR/<object>_<level>_<k>.ply.
// The fragment's seed depends on the base seed, the object and k but not on
// the level, so the levels of one k are the same break, degraded
// differently:
//   clean          sharp creases, no noise, regular iso-surface triangulation
//   abraded        creases rounded to --abrasion mean edge lengths (at --reference-vertices)
//   noisy          --noise scanner noise and an irregular triangulation (the
//                  two come together in scans)
//   abraded+noisy  both
// --irregular makes the triangulation irregular on every level. Files are
// generated in parallel; the same options give byte-identical files.
#include "commands.h"

#include "sherd/errors.h"
#include "sherd/io/write_mesh.h"
#include "sherd/synth.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace sherd::cli {

namespace {

struct Level {
  std::string name;
  bool abraded;
  bool noisy;
};

const std::vector<Level>& known_levels() {
  static const std::vector<Level> levels{{"clean", false, false},
                                         {"abraded", true, false},
                                         {"noisy", false, true},
                                         {"abraded+noisy", true, true}};
  return levels;
}

struct Options {
  std::filesystem::path output;
  std::vector<std::string> objects{"brick", "pot", "bowl", "slab", "organic"};
  std::vector<std::string> levels{"clean", "abraded", "noisy", "abraded+noisy"};
  int count = 1;
  std::size_t vertices = 20000;
  std::size_t reference_vertices = SynthParams{}.reference_vertices;
  std::uint64_t seed = 1;
  double abrasion = 2.5;
  double noise = 0.15;
  bool irregular = false;
  int sites = SynthParams{}.sites;
  double roughness = SynthParams{}.fracture_roughness;
};

struct Job {
  SynthObject object;
  Level level;
  int index;
  SynthParams params;
  std::string file;
};

nlohmann::json params_json(const SynthParams& p) {
  return {{"target_vertices", p.target_vertices},
          {"reference_vertices", p.reference_vertices},
          {"abrasion_radius", p.abrasion_radius},
          {"noise_amplitude", p.noise_amplitude},
          {"irregular", p.irregular},
          {"sites", p.sites},
          {"fracture_roughness", p.fracture_roughness},
          {"fracture_wavelength", p.fracture_wavelength},
          {"fracture_octaves", p.fracture_octaves},
          {"min_facet_vertices", p.min_facet_vertices}};
}

nlohmann::json fragment_json(const Job& job, const SynthFragment& f) {
  nlohmann::json facets = nlohmann::json::array();
  int fractures = 0;
  for (std::size_t id = 0; id < f.facets.size(); ++id) {
    const SynthFacet& facet = f.facets[id];
    fractures += facet.fracture;
    facets.push_back({{"id", id},
                      {"name", facet.name},
                      {"kind", facet.fracture ? "fracture" : "original"},
                      {"vertices", facet.vertex_count}});
  }
  return {{"file", job.file},
          {"object", to_string(job.object)},
          {"level", job.level.name},
          {"index", job.index},
          {"seed", job.params.seed},
          {"params", params_json(job.params)},
          {"vertices", f.mesh.vertex_count()},
          {"triangles", f.mesh.triangle_count()},
          {"mean_edge_length", f.mean_edge_length},
          {"voxel_size", f.voxel_size},
          {"abrasion_length", f.abrasion_length},
          {"facet_count", f.facets.size()},
          {"original_facets", static_cast<int>(f.facets.size()) - fractures},
          {"fracture_facets", fractures},
          {"facets", facets}};
}

std::vector<Job> plan(const Options& o) {
  std::vector<Job> jobs;
  for (std::size_t oi = 0; oi < o.objects.size(); ++oi) {
    const auto object = parse_synth_object(o.objects[oi]);
    if (!object) throw InvalidParams(fmt::format("synth: unknown object '{}'", o.objects[oi]));
    for (const std::string& level_name : o.levels) {
      const Level* level = nullptr;
      for (const Level& l : known_levels())
        if (l.name == level_name) level = &l;
      if (!level) throw InvalidParams(fmt::format("synth: unknown level '{}'", level_name));
      for (int k = 0; k < o.count; ++k) {
        SynthParams p;
        p.object = *object;
        p.target_vertices = o.vertices;
        p.reference_vertices = o.reference_vertices;
        // Distinct per (seed, object, k); the same for every level.
        p.seed =
            (o.seed * 8 + static_cast<std::uint64_t>(*object)) * 1'000'003 + static_cast<std::uint64_t>(k);
        p.abrasion_radius = level->abraded ? o.abrasion : 0.0;
        p.noise_amplitude = level->noisy ? o.noise : 0.0;
        p.irregular = level->noisy || o.irregular;
        p.sites = o.sites;
        p.fracture_roughness = o.roughness;
        jobs.push_back(
            {*object, *level, k, p, fmt::format("{}_{}_{}.ply", to_string(*object), level->name, k)});
      }
    }
  }
  return jobs;
}

void run(const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Job> jobs = plan(o);
  std::error_code error;
  std::filesystem::create_directories(o.output, error);
  if (error) throw IoError(o.output, "cannot create the folder: " + error.message());

  std::vector<nlohmann::json> entries(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
    const Job& job = jobs[i];
    const SynthFragment f = make_fragment(job.params);
    const std::vector<PlyVertexProperty> properties{
        {"gt_facet", std::span<const std::int32_t>(f.gt_facet)},
        {"gt_fracture", std::span<const std::uint8_t>(f.gt_fracture)}};
    write_ply(o.output / job.file, f.mesh, properties);
    entries[i] = fragment_json(job, f);
  });

  nlohmann::json levels = nlohmann::json::object();
  for (const Level& l : known_levels())
    levels[l.name] = {{"abrasion_radius", l.abraded ? o.abrasion : 0.0},
                      {"noise_amplitude", l.noisy ? o.noise : 0.0},
                      {"irregular", l.noisy || o.irregular}};
  const nlohmann::json manifest{
      {"generator", "sherd synth"},
      {"units",
       "object units (each object about 1 across); abrasion_radius and noise_amplitude in mean "
       "edge lengths of the fragment meshed at reference_vertices (before noise)"},
      {"seed", o.seed},
      {"levels", levels},
      {"fragments", entries}};
  write_file_atomically(o.output / "manifest.json",
                        [&](std::ostream& out) { out << manifest.dump(2) << '\n'; });

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("synth: {} fragments and manifest.json written to {} in {:.1f} s\n", jobs.size(),
             o.output.string(), seconds);
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "synth", "Writes labelled synthetic fragments (gt_facet, gt_fracture per vertex) and a manifest.");
  sub->add_option("-o,--output", options->output, "Output folder")->required();
  sub->add_option("--objects", options->objects, "Objects, from brick,pot,bowl,slab,organic")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--levels", options->levels, "Levels, from clean,abraded,noisy,abraded+noisy")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--count", options->count, "Fragments per object and level")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--vertices", options->vertices, "Target vertices per fragment (within about 10%)")
      ->check(CLI::Range(2000, 20'000'000))
      ->capture_default_str();
  sub->add_option("--reference-vertices", options->reference_vertices,
                  "--abrasion and --noise are in mean edge lengths of the fragment meshed at this many "
                  "vertices, so a seed is the same physical fragment at any --vertices (give the same "
                  "value as --vertices for lengths that follow the mesh)")
      ->check(CLI::Range(100, 20'000'000))
      ->capture_default_str();
  sub->add_option("--seed", options->seed, "Base seed; same seed, same files")->capture_default_str();
  sub->add_option("--abrasion", options->abrasion,
                  "Abrasion radius of the abraded levels, in mean edge lengths at --reference-vertices")
      ->check(CLI::Range(0.0, 20.0))
      ->capture_default_str();
  sub->add_option("--noise", options->noise,
                  "Scanner noise of the noisy levels (std. dev. along the normal), "
                  "in mean edge lengths at --reference-vertices")
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  sub->add_flag("--irregular", options->irregular,
                "Irregular triangulation on every level (the noisy levels always have it)");
  sub->add_option("--sites", options->sites, "Voronoi sites per object; the fragment is one cell")
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  sub->add_option(
         "--roughness", options->roughness,
         "Amplitude of the break surfaces' fractal relief, in object units (objects are about 1 across)")
      ->check(CLI::Range(0.0, 0.1))
      ->capture_default_str();
  sub->callback([options] { run(*options); });
}

}  // namespace sherd::cli
