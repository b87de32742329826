// Stage 0b — the analysis resolution (beyond the paper: scale; see
// docs/method.md, "Scale").
//
// Every length of the method is a multiple of the analysed mesh's mean edge
// length ℓ, and so are its rings (smoothing, the noise-face size K, the seam
// widths): what reads as rough depends on how densely the surface was
// sampled. sherd therefore analyses every fragment at one resolution taken
// from its own surface: the edge length h that a uniform mesh of
// `analysis_vertices` vertices over the fragment's area would have. A mesh
// finer than that is resampled to it; the labels found on the resampled
// mesh are carried back to every input vertex.
//
// The resampling clusters vertices by a grid of cells of edge c (fitted so
// that about the wanted number of seeds come out), split by connectivity:
// a cell cluster is the vertices of one cell joined by mesh edges inside
// that cell, so the two sides of a thin wall that share a cell stay apart.
// Each cell cluster of at least a quarter of the typical size gives one
// seed, its member nearest to the cluster's mean — a vertex of the input,
// so the resampled surface keeps the input's relief and noise as a coarser
// scan of the same surface would. Every vertex then joins its nearest seed
// (rings first, then the spatially nearest among its neighbours' seeds),
// and every input triangle whose corners lie in three regions becomes a
// triangle between their seeds. The regions are contiguous patches of the
// input, so carrying a label back is a lookup.
//
// Our own code rather than a library simplifier: meshoptimizer's and CGAL's
// edge-collapse simplifiers are adaptive by design (few large triangles on
// flat parts, many on rough ones), while the stages after this one read
// rings and assume a roughly uniform sampling. Clustering is uniform and
// linear in the mesh (two cell-cluster passes, one breadth-first pass and
// three passes to the nearest seed, each over the edges once). The passes
// to the nearest seed, the cell keys, the area and the dual triangles run
// in parallel with exactly the sequential result, whatever the threads.
#pragma once

#include "sherd/mesh.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace sherd {

struct ResamplingParams {
  /// Vertices of the mesh a fragment is analysed at: the analysis edge
  /// length h is that of a uniform mesh of this many vertices over the
  /// fragment's surface. Meshes with up to `resample_above` times as many
  /// vertices are analysed as they are. Default chosen by the resolution
  /// sweep (bench/README.md).
  std::size_t analysis_vertices = 30000;
  /// Resample only meshes with more than this many times
  /// `analysis_vertices` (a mesh barely finer gains nothing from it).
  double resample_above = 1.5;
};

/// No cluster: a vertex no triangle uses.
inline constexpr std::uint32_t no_cluster = std::numeric_limits<std::uint32_t>::max();

struct ResampledMesh {
  Mesh mesh;                                  ///< the clusters' representatives and their triangles
  std::vector<std::uint32_t> cluster;         ///< per input vertex: its vertex of `mesh`, or no_cluster
  std::vector<std::uint32_t> representative;  ///< per vertex of `mesh`: the input vertex it is
  double cell_size = 0;                       ///< c, in the mesh's units
};

/// Total area of the triangles.
[[nodiscard]] double surface_area(const Mesh& mesh);

/// The edge length h of a uniform triangle mesh with `vertices` vertices
/// over `area` (2 triangles per vertex, each equilateral).
[[nodiscard]] double uniform_edge_length(double area, std::size_t vertices);

/// Resamples `mesh`, whose 1-rings are `neighbours`, to about
/// `target_vertices` vertices (see the header).
[[nodiscard]] ResampledMesh resample(const Mesh& mesh, const Csr& neighbours, std::size_t target_vertices);

}  // namespace sherd
