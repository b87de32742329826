// Ground truth for sherd (issue 3): synthetic broken fragments whose every
// vertex knows the surface it came from.
//
// An object is an implicit solid built from named surfaces, each a signed
// distance (negative inside) combined by max (intersection) and min (union),
// so the term that is active at a surface point names its original facet.
// It is broken by a Voronoi-style fracture: the fragment is the object cut by
// the cell of one site, and the bisector between that site and each other
// site j is displaced by fractal noise, so that each break surface is rough
// and is one fracture facet. Abrasion rounds every convex crease (a smooth
// max of radius r between the terms); scanner noise displaces vertices along
// their normals; an irregular triangulation splits and jitters triangles.
// The solid is sampled into an OpenVDB grid and iso-surfaced with
// openvdb::tools::volumeToMesh, so the mesh is closed and manifold.
//
// Lengths of the objects are in object units: each object is about 1 across
// its largest dimension. Abrasion and noise are given in multiples of the
// mean edge length the fragment has when meshed at `reference_vertices`
// (20k by default), so that one seed is one physical fragment at any
// `target_vertices`: a finer mesh samples the same rounding and the same
// noise more densely, as a finer scan of the same sherd would.
#pragma once

#include "sherd/mesh.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sherd {

/// The solids fragments are cut from.
enum class SynthObject {
  brick,    ///< box 1 × 0.625 × 0.375 (4 : 2.5 : 1.5): six planar facets, sharp creases
  pot,      ///< cup 1 high, radius 0.4, wall 0.045, base 0.06: curved outer and inner walls
  bowl,     ///< spherical shell cap, radius 0.5, wall 0.04, cut by a rim plane
  slab,     ///< thin box 1 × 0.8 × 0.1 with shallow smooth relief on its top face
  organic,  ///< smooth union of a few spheres: one smooth original facet
};

/// "brick", "pot", "bowl", "slab", "organic".
[[nodiscard]] std::string_view to_string(SynthObject object);
/// The object of that name, or nothing.
[[nodiscard]] std::optional<SynthObject> parse_synth_object(std::string_view name);
/// Every object, in enum order.
[[nodiscard]] std::vector<SynthObject> all_synth_objects();

/// What make_fragment() builds. Same parameters, same fragment, bit for bit.
struct SynthParams {
  /// The solid to break. Default brick.
  SynthObject object = SynthObject::brick;
  /// Vertices of the output mesh, at least 2000 (so that the thinnest wall
  /// spans a few voxels); the voxel size is fitted to reach it within about
  /// ±10%. Default 20000.
  std::size_t target_vertices = 20000;
  /// Seed of every random choice (sites, relief, noise). Default 1.
  std::uint64_t seed = 1;
  /// Resolution the lengths below refer to: ℓ_ref, the mean edge length of
  /// this fragment meshed at this many vertices (ℓ·√(n/reference), n the
  /// output's vertex count). Equal to target_vertices, the lengths follow
  /// the output mesh. Default 20000, the resolution sherd was tuned at.
  std::size_t reference_vertices = 20000;
  /// Radius of the rounding of convex creases, in multiples of ℓ_ref; 0
  /// keeps creases sharp. Capped at half the object's
  /// thinnest wall (a rim rounds to a half-round, no further); the radius
  /// used is SynthFragment::abrasion_length. Default 0 (the CLI's abraded
  /// level uses 2.5).
  double abrasion_radius = 0.0;
  /// Standard deviation of the Gaussian scanner noise, displacement along the
  /// vertex normal, in multiples of ℓ_ref; 0 is clean. Default 0 (the CLI's noisy
  /// level uses 0.15).
  double noise_amplitude = 0.0;
  /// Irregular triangulation: each vertex jitters tangentially by up to a
  /// quarter of ℓ (back onto the surface) and 30% of the triangles are split
  /// 1→3 at a random interior point, so valences and sizes vary.
  /// Default false (the CLI's noisy levels turn it on).
  bool irregular = false;
  /// Voronoi sites placed at random in the solid; the fragment is the cell of
  /// one of them, drawn again until a coarse survey sees 2–5 break surfaces
  /// and an original one. Default 8.
  int sites = 8;
  /// Largest fractal displacement of the break surfaces along their normal,
  /// in object units (about 4% of a fragment's size). Default 0.02: at 20000
  /// vertices the clean break surfaces then have a median 1-ring normal
  /// spread (the flatness of docs/method.md, stage 3) of 10–14°, original ones under 2°.
  double fracture_roughness = 0.02;
  /// Wavelength of the coarsest noise octave, in object units. Default 0.2.
  double fracture_wavelength = 0.2;
  /// Octaves of the fractal noise, each of half the wavelength and 0.71
  /// (2^−1/2) times the amplitude of the previous. Default 6: the finest is
  /// about ℓ at 20000 vertices; more octaves for finer meshes.
  int fracture_octaves = 6;
  /// Connected label regions with fewer vertices than this join the
  /// neighbouring facet they share most edges with: slivers where a
  /// labelling boundary meets a crease, too small for any segmenter (the
  /// paper's noise-face size K = 10). Counted at `reference_vertices`, like
  /// the abrasion and the noise: a fragment meshed at 50 times the
  /// reference vertices keeps regions of at least 50 times this many, so
  /// the same fragment has the same facets at any resolution; never fewer
  /// than this many vertices of the mesh itself. Default 10.
  std::size_t min_facet_vertices = 10;
};

/// One true facet of a fragment.
struct SynthFacet {
  /// Surface it lies on, e.g. "box +x", "cylinder outer wall"; "… (part 2)"
  /// when a surface survives in several pieces; break surfaces are
  /// "fracture 1", "fracture 2"… in id order.
  std::string name;
  bool fracture = false;         ///< a break surface (else an original surface)
  std::size_t vertex_count = 0;  ///< vertices labelled with it
};

/// A labelled fragment: the labelled PLY of `sherd eval` (gt_facet, gt_fracture) in memory.
struct SynthFragment {
  Mesh mesh;                              ///< closed, manifold, one connected component
  std::vector<std::int32_t> gt_facet;     ///< per vertex: facet id 0…F−1, every id used
  std::vector<std::uint8_t> gt_fracture;  ///< per vertex: 1 when its facet is a fracture facet
  std::vector<SynthFacet> facets;         ///< facet id → facet; original facets first
  double mean_edge_length = 0;            ///< ℓ of the mesh before noise, object units
  double voxel_size = 0;                  ///< sampling step of the iso-surface, object units
  double abrasion_length = 0;             ///< abrasion radius used, object units
  int attempts = 0;                       ///< site draws until a usable fragment came out
};

/// Builds one labelled fragment. A pure function of `params`: the same
/// parameters give the same arrays on any number of threads.
/// \throw InvalidParams when a parameter is out of range, or when no usable
/// cell turns up in 200 draws of sites or the fragment vanishes at the
/// voxel size the target allows (neither is seen with the defaults).
[[nodiscard]] SynthFragment make_fragment(const SynthParams& params);

/// A regular sampling grid: sample (i, j, k) sits at origin + voxel_size·(i, j, k),
/// 0 ≤ i < dims[0] and so on (rounded up to whole blocks of 8).
struct SampleGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double voxel_size = 1;
  std::array<int, 3> dims{0, 0, 0};
};

/// The zero set of `f` (negative inside) sampled on `grid`, as a closed
/// triangle mesh with outward orientation (OpenVDB's volumeToMesh, quads
/// split along their shorter diagonal). Space beyond the grid counts as
/// outside. f must satisfy |f(x) − f(y)| ≤ lipschitz·|x − y| + slack: 8³
/// blocks whose centre value proves them far from the surface are then not
/// sampled. `f` is called from several threads.
[[nodiscard]] Mesh iso_surface(const std::function<double(const Eigen::Vector3d&)>& f, const SampleGrid& grid,
                               double lipschitz, double slack);

}  // namespace sherd
