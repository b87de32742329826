// The whole method (docs/method.md): stages 0–8, each a public function of
// its own header, called in order.
//
// A scan is split into its connected pieces, each a fragment of its own, and
// each piece is analysed at the resolution taken from its own surface
// (resampling.h): stages 1–7 run on that analysis mesh, the faces found are
// carried back to every vertex of the scan, and the edge points, lines and
// descriptors (stage 8) are found on the scan itself.
//
// `prepare` computes everything that depends only on the mesh and the
// prepare-time parameters (resampling, smoothing, ball radius): adjacency,
// pieces, analysis meshes, smoothed positions, normals, seed order,
// roughness; and, beside the roughness, the faces grown for its growing
// parameters. `segment` runs the rest (growing the faces again when its
// growing parameters differ), so parameter sweeps and calibration prepare
// once and segment many times.
#pragma once

#include "sherd/descriptors.h"
#include "sherd/edge_lines.h"
#include "sherd/face_types.h"
#include "sherd/faces.h"
#include "sherd/input_repair.h"
#include "sherd/merging.h"
#include "sherd/noise_faces.h"
#include "sherd/region_growing.h"
#include "sherd/resampling.h"
#include "sherd/rough_threshold.h"
#include "sherd/rough_patches.h"
#include "sherd/roughness.h"
#include "sherd/roughness_scale.h"
#include "sherd/seams.h"
#include "sherd/smoothing.h"
#include "sherd/thin_faces.h"
#include "sherd/vertex_order.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sherd {

/// Every parameter of the method, grouped by stage.
struct SegmentParams {
  ResamplingParams resampling;
  SmoothingParams smoothing;
  RegionGrowingParams growing;
  NoiseFaceParams noise;
  ThinFaceParams thin;
  RoughnessParams roughness;
  /// ϖ, on e_{k,r}: rough points for the cylinder rule and the output, and
  /// the face types when `roughness.fit_residual` is off.
  RoughThresholdParams threshold;
  /// ϖ_fit, on the normal-fit residual: the face types when
  /// `roughness.fit_residual` is on. Bounds chosen by the quality sweep
  /// (bench/README.md); flat noisy scans sit below 1e-4, breaks near 1e-3.
  RoughThresholdParams fit_threshold{.fixed = {}, .log_floor = 1e-5, .minimum = 1.5e-4, .maximum = 0.01};
  /// The check of the ball radius against larger ones, per analysis.
  RoughnessScaleParams roughness_scale;
  FaceTypeParams face_types;
  RoughPatchParams patches;
  MergingParams merging;
  SeamParams seams;
};

/// Wall-clock seconds per stage, in the order they ran.
using StageTimings = std::vector<std::pair<std::string, double>>;

/// Stages 4–5 of one analysis mesh: the faces region growing found, with
/// noise and thin faces dissolved, and the parameters they were found with.
struct GrownFaces {
  RegionGrowingParams growing;
  NoiseFaceParams noise;
  ThinFaceParams thin;
  FaceLabels labels;
  std::int32_t grown_faces = 0;  ///< before noise and thin faces
  std::size_t noise_faces_merged = 0;
  std::size_t thin_faces_dissolved = 0;
  StageTimings timings;
  /// Whether these faces were grown with these parameters.
  [[nodiscard]] bool grown_with(const RegionGrowingParams& g, const NoiseFaceParams& n,
                                const ThinFaceParams& t) const {
    return growing == g && noise == n && thin == t;
  }
};

/// Stages 4–5 on `normals` from `seeds` (region_growing.h, noise_faces.h,
/// thin_faces.h).
[[nodiscard]] GrownFaces grow_faces(std::span<const Vec3> normals, const Csr& neighbours,
                                    std::span<const std::uint32_t> seeds,
                                    const RegionGrowingParams& growing = {},
                                    const NoiseFaceParams& noise = {}, const ThinFaceParams& thin = {});

/// One analysis mesh (a piece of a scan, resampled or as it is) with
/// everything stages 4–7 read, in the internal (Morton) vertex order.
struct PreparedMesh {
  VertexOrder order;                 ///< internal ↔ input numbering
  Mesh mesh;                         ///< renumbered into `order`
  Csr neighbours;
  Csr triangles_of_vertex;
  double mean_edge = 0;              ///< ℓ
  SmoothingParams smoothing;         ///< what `smoothed` was made with
  RoughnessParams roughness_params;  ///< what `roughness` was made with
  std::vector<Vec3> smoothed;        ///< stage 1
  std::vector<Vec3> normals;         ///< stage 2, of the smoothed mesh
  std::vector<std::uint32_t> seeds;  ///< stage 3
  std::vector<float> bending;        ///< e_k·ℓ²
  std::vector<float> roughness;      ///< e_{k,r}
  std::vector<float> fit_residual;   ///< when roughness_params.fit_residual
  /// Stages 4–5, when `prepare` was asked for them. They read only the
  /// normals and seeds, so they run beside the roughness: region growing
  /// holds one thread, and the roughness's parallel loop has the others
  /// meanwhile (35k vertices on 2 cores: whole process 0.94× as long).
  /// analyse_faces grows the faces again when its parameters differ.
  std::optional<GrownFaces> grown;
  StageTimings timings;
};

/// What stages 4–7 did, counted (summed over the pieces of a scan).
struct StageCounts {
  std::int32_t grown_faces = 0;            ///< after region growing
  std::size_t noise_faces_merged = 0;
  std::size_t thin_faces_dissolved = 0;
  std::size_t rough_patches_split = 0;
  std::size_t edge_strips_dissolved = 0;
  std::int32_t faces_before_merging = 0;
  std::size_t similar_merges = 0, enclosed_merges = 0, cylinder_merges = 0, splinter_merges = 0, plane_merges = 0, plane_splits = 0;
  std::size_t seam_vertices_moved = 0;     ///< by seam placement, step 2
  StageCounts& operator+=(const StageCounts& other);
};

/// Stages 4–7 on one analysis mesh: its faces and their types, per vertex
/// in the analysis mesh's own (input) order.
struct FaceAnalysis {
  FaceLabels labels;
  std::vector<std::uint8_t> fracture;      ///< per face
  std::vector<std::uint8_t> rough;         ///< per vertex: e_{k,r} > ϖ
  std::vector<float> roughness;            ///< per vertex: e_{k,r}
  std::vector<float> fit_residual;         ///< per vertex, when judged by it
  RoughThreshold threshold;                ///< ϖ
  std::optional<RoughThreshold> fit_threshold;  ///< ϖ_fit, when judged by it
  RoughnessScale scale;                    ///< the ball the roughness was judged at
  TypesAtLargerBall larger_ball;           ///< the converse scale check, where the break was found
  StageCounts counts;
  std::vector<std::string> warnings;
  StageTimings timings;
};

/// The connected pieces of a scan (each a fragment) with their analysis
/// meshes, and the scan's own adjacency for stage 8; the scan in the
/// internal (Morton) vertex order.
struct PreparedScan {
  struct Piece {
    std::vector<std::uint32_t> vertices;  ///< its scan vertices (internal ids), ascending
    /// Per vertex of the piece (in `vertices` order): its analysis vertex.
    /// Empty when the piece is analysed as it is.
    std::vector<std::uint32_t> cluster;
    double analysis_edge = 0;             ///< h: mean edge length of the analysis mesh, mesh units
    PreparedMesh analysis;
  };
  /// Internal vertex → analysis vertex and the repair counts
  /// (input_repair.h), the repair run on the input renumbered into `order`;
  /// its mesh is moved into `mesh`.
  RepairedMesh repair;
  VertexOrder order;
  Mesh mesh;                              ///< the input in `order`, repaired
  Csr neighbours;
  Csr triangles_of_vertex;
  double mean_edge = 0;                   ///< ℓ of the scan
  ResamplingParams resampling;            ///< what the pieces were made with
  std::vector<Piece> pieces;              ///< largest first
  /// Vertices of each piece too small to analyse (one face each).
  std::vector<std::vector<std::uint32_t>> small_pieces;
  StageTimings timings;
};

/// What the report says about one analysed piece.
struct PieceReport {
  std::size_t vertices = 0;
  std::size_t analysis_vertices = 0;
  double analysis_edge = 0;               ///< h, mesh units
  bool resampled = false;
  std::int32_t faces = 0;
  std::size_t fracture_faces = 0;
  RoughThreshold threshold;
  std::optional<RoughThreshold> fit_threshold;
  double ball_radius = 0;                 ///< r used (scale check), in mean edge lengths h
  double ball_radius_length = 0;          ///< r used, mesh units
  /// Share of the vertices the scale check's largest ball turns from
  /// fracture to original (roughness_scale.h; 0 where not measured).
  double larger_ball_turns_original = 0;
};

/// Everything per vertex or per triangle is in input order; face ids are
/// numbered by their smallest input vertex.
struct SegmentResult {
  FaceLabels labels;                       ///< final faces per vertex
  std::vector<std::uint8_t> fracture;      ///< per face
  std::vector<float> roughness;            ///< per vertex: e_{k,r} (of its analysis vertex)
  std::vector<float> fit_residual;         ///< per vertex, when judged by it
  std::vector<std::uint8_t> rough;         ///< per vertex: e_{k,r} > ϖ
  std::vector<std::uint8_t> edge;          ///< per vertex: edge point
  std::vector<std::int32_t> triangle_face; ///< per triangle: majority face
  std::vector<EdgeLine> lines;
  std::vector<FaceDescriptor> faces;
  RoughThreshold threshold;                ///< ϖ of the largest piece
  std::optional<RoughThreshold> fit_threshold;  ///< ϖ_fit of the largest piece, when judged by it
  double analysis_edge = 0;                ///< h of the largest piece, mesh units
  std::vector<PieceReport> pieces;         ///< the analysed pieces, largest first
  std::size_t small_pieces = 0;            ///< pieces too small to analyse
  StageCounts counts;
  std::size_t welded_vertices = 0;         ///< input vertices the analysis merged (map_to_input)
  std::size_t flipped_triangles = 0;       ///< triangles the analysis turned (map_to_input)
  std::vector<std::string> warnings;
  StageTimings timings;
};

/// Pieces with fewer vertices than this (when a scan has several) are not
/// analysed: each becomes one original face (loose scanner debris).
inline constexpr std::size_t min_piece_vertices = 100;

/// Stages 1–3 and 6 (adjacency, smoothing, normals, seed order, roughness)
/// of one analysis mesh, on a copy of `mesh` in internal order; with
/// `faces`, stages 4–5 for its parameters too, beside the roughness.
[[nodiscard]] PreparedMesh prepare_analysis(const Mesh& mesh, const SmoothingParams& smoothing = {},
                                            const RoughnessParams& roughness = {},
                                            const SegmentParams* faces = nullptr);

/// Stages 4–7 on one analysis mesh.
/// \throw InvalidParams when a parameter is out of range.
[[nodiscard]] FaceAnalysis analyse_faces(const PreparedMesh& prepared, const SegmentParams& params = {});

/// Repairs `mesh` for the analysis (welds, orients), splits it into pieces
/// and prepares each (stages 0–3 and 6).
/// \throw InvalidParams when a parameter is out of range.
[[nodiscard]] PreparedScan prepare(const Mesh& mesh, const SegmentParams& params = {});

/// Whether `prepared` was made with the prepare-time parameters of `params`.
[[nodiscard]] bool prepared_with(const PreparedScan& prepared, const SegmentParams& params);

/// Stages 4–8 on a prepared scan; the result is on the vertices of the
/// mesh it was prepared from.
/// \throw InvalidParams when the prepare-time parameters differ from those
/// `prepared` was made with, or a parameter is out of range.
[[nodiscard]] SegmentResult segment(const PreparedScan& prepared, const SegmentParams& params = {});

/// prepare + segment: the result is on the vertices of `mesh`.
[[nodiscard]] SegmentResult segment(const Mesh& mesh, const SegmentParams& params = {});

/// Checks every parameter's range.
/// \throw InvalidParams naming the first parameter out of range.
void validate(const SegmentParams& params);

}  // namespace sherd
