// The whole method: stages 1–8 of SPEC, each a public function of its own
// header, called in order.
//
// `prepare` computes everything that depends only on the mesh, the smoothing
// and the ball radius (adjacency, smoothed positions, normals, seed order,
// roughness). `segment` runs the parameter-dependent rest on a prepared mesh,
// so parameter sweeps and calibration prepare once and segment many times.
#pragma once

#include "sherd/descriptors.h"
#include "sherd/edge_lines.h"
#include "sherd/face_types.h"
#include "sherd/faces.h"
#include "sherd/merging.h"
#include "sherd/noise_faces.h"
#include "sherd/region_growing.h"
#include "sherd/rough_threshold.h"
#include "sherd/rough_patches.h"
#include "sherd/roughness.h"
#include "sherd/seam_refinement.h"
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
  FaceTypeParams face_types;
  RoughPatchParams patches;
  MergingParams merging;
  SeamRefinementParams seams;
};

/// Wall-clock seconds per stage, in the order they ran.
using StageTimings = std::vector<std::pair<std::string, double>>;

/// The mesh with everything the parameter-dependent stages read, in the
/// internal (Morton) vertex order; segment() returns results in input order.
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
  StageTimings timings;
};

/// Everything per vertex or per triangle is in input order; face ids are
/// numbered by their smallest input vertex.
struct SegmentResult {
  FaceLabels labels;                       ///< final faces per vertex
  std::vector<std::uint8_t> fracture;      ///< per face
  std::vector<float> roughness;            ///< per vertex: e_{k,r}
  std::vector<float> fit_residual;         ///< per vertex, when judged by it
  std::vector<std::uint8_t> rough;         ///< per vertex: e_{k,r} > ϖ
  std::vector<std::uint8_t> edge;          ///< per vertex: edge point
  std::vector<std::int32_t> triangle_face; ///< per triangle: majority face
  std::vector<EdgeLine> lines;
  std::vector<FaceDescriptor> faces;
  RoughThreshold threshold;                ///< ϖ
  std::optional<RoughThreshold> fit_threshold;  ///< ϖ_fit, when judged by it
  std::int32_t grown_faces = 0;            ///< after region growing
  std::size_t noise_faces_merged = 0;
  std::size_t thin_faces_dissolved = 0;
  std::size_t rough_patches_split = 0;
  std::size_t edge_strips_dissolved = 0;
  std::int32_t faces_before_merging = 0;
  std::size_t similar_merges = 0, enclosed_merges = 0, cylinder_merges = 0, splinter_merges = 0;
  std::size_t seam_vertices_moved = 0;     ///< by seam refinement
  std::vector<std::string> warnings;
  StageTimings timings;
};

/// Stages 0–3 and 6 (adjacency, smoothing, normals, seed order, roughness),
/// on a copy of `mesh` in internal order.
[[nodiscard]] PreparedMesh prepare(const Mesh& mesh, const SmoothingParams& smoothing = {},
                                   const RoughnessParams& roughness = {});

/// Whether `prepared` was made with `params.smoothing` and `params.roughness`.
[[nodiscard]] bool prepared_with(const PreparedMesh& prepared, const SegmentParams& params);

/// Stages 4–8 on a prepared mesh. `params.smoothing` and `params.roughness`
/// must be those `prepared` was made with.
/// \throw InvalidParams when they are not, or a parameter is out of range.
[[nodiscard]] SegmentResult segment(const PreparedMesh& prepared, const SegmentParams& params = {});

/// prepare + segment.
[[nodiscard]] SegmentResult segment(const Mesh& mesh, const SegmentParams& params = {});

/// Checks every parameter's range.
/// \throw InvalidParams naming the first parameter out of range.
void validate(const SegmentParams& params);

}  // namespace sherd
