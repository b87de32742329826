// What the pictures (the sheet, the thumbnail, the page) draw: the mesh and
// its result renumbered along the Morton curve of vertex_order.h, as the
// pipeline works. Scans, and the benchmark's meshes, can arrive in any
// vertex order, and a renderer that walks triangles in file order then
// misses the cache at nearly every corner: at 1M vertices in random order
// the sheet took several times longer than in Morton order.
//
// Also the roughness the face types were judged by: the normal-fit
// residual with ϖ_fit when the result was judged by it, else e_{k,r} with
// ϖ; and per face its interior median (the value face_types.h compares
// with the threshold).
#pragma once

#include "sherd/report/render_png.h"
#include "sherd/report/write_result.h"
#include "sherd/vertex_order.h"

#include <string>
#include <vector>

namespace sherd {

struct PictureMesh {
  VertexOrder order;                          ///< internal ↔ input numbering
  /// In `order`, and its positions relative to `offset` (the centroid of
  /// the surface), so that float arithmetic keeps the detail of a scan far
  /// from the origin.
  Mesh mesh;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<SheetView> views;               ///< principal_views, unscaled, in world coordinates
  FaceLabels labels;                          ///< in `order`
  std::vector<std::int32_t> triangle_face;    ///< in `order`
  std::vector<std::vector<std::uint32_t>> lines;  ///< vertices of result.lines, renumbered

  std::string measure;                        ///< "fit residual" or "e_k,r"
  std::string symbol;                         ///< "ϖ_fit" or "ϖ"
  std::vector<float> judged;                  ///< per vertex, in `order` (empty when the result has none)
  RoughThreshold threshold;
  double floor = 0;                           ///< the log floor under the judged values
  double patch_factor = 0;                    ///< rough patches split above patch_factor × threshold (0: off)
  std::vector<std::uint8_t> interior;         ///< per vertex, in `order`
  std::vector<float> face_median;             ///< per face, over its interior
  std::vector<float> face_vertices;           ///< per face
};

/// The renumbered mesh and result; the judged roughness too when `params`
/// (those of the result) are given.
[[nodiscard]] PictureMesh picture_mesh(const Mesh& mesh, const SegmentResult& result,
                                       const SegmentParams* params = nullptr);

// The pictures drawn from a picture mesh (made with the result's params),
// so that several pictures of one result prepare it once (write_pictures.h).
[[nodiscard]] RenderedSheet render_sheet(const PictureMesh& picture, const Mesh& mesh, const SegmentResult& result,
                                         const ResultContext& context, const RenderOptions& options);
[[nodiscard]] Image render_thumbnail(const PictureMesh& picture, const SegmentResult& result, int size);
[[nodiscard]] std::string result_page(const PictureMesh& picture, const Mesh& mesh, const SegmentResult& result,
                                      const ResultContext& context);

}  // namespace sherd
