#include "picture_mesh.h"

#include "sherd/face_types.h"

#include <algorithm>

namespace sherd {

PictureMesh picture_mesh(const Mesh& input, const SegmentResult& r, const SegmentParams* given) {
  PictureMesh p;
  const std::size_t n = input.vertex_count(), m = input.triangle_count();
  p.order = spatial_order(input);
  p.mesh = reorder(input, p.order);
  p.views = principal_views(p.mesh);
  p.offset = p.views.front().centre;
  for (Vec3& v : p.mesh.positions) v = (v.cast<double>() - p.offset).cast<float>();
  std::vector<std::uint32_t> internal(n);
  for (std::size_t i = 0; i < n; ++i) internal[p.order.input_vertex[i]] = static_cast<std::uint32_t>(i);
  const bool labelled = r.labels.face_of_vertex.size() == n;
  p.labels.count = labelled ? r.labels.count : 0;
  p.labels.face_of_vertex.assign(n, -1);
  if (labelled)
    for (std::size_t i = 0; i < n; ++i) p.labels.face_of_vertex[i] = r.labels.face_of_vertex[p.order.input_vertex[i]];
  p.triangle_face.assign(m, -1);
  if (r.triangle_face.size() == m)
    for (std::size_t t = 0; t < m; ++t) p.triangle_face[t] = r.triangle_face[p.order.input_triangle[t]];
  p.lines.reserve(r.lines.size());
  for (const EdgeLine& line : r.lines) {
    std::vector<std::uint32_t> vertices;
    vertices.reserve(line.vertices.size());
    for (const std::uint32_t v : line.vertices)
      if (v < n) vertices.push_back(internal[v]);
    p.lines.push_back(std::move(vertices));
  }

  if (!given) return p;
  const SegmentParams& params = *given;
  const bool fit = r.fit_threshold.has_value() && !r.fit_residual.empty();
  p.measure = fit ? "fit residual" : "e_k,r";
  p.symbol = fit ? "ϖ_fit" : "ϖ";
  p.threshold = fit ? *r.fit_threshold : r.threshold;
  p.floor = fit ? params.fit_threshold.log_floor : params.threshold.log_floor;
  p.patch_factor = fit && params.patches.min_share > 0 ? params.patches.factor : 0;
  const std::vector<float>& judged = fit ? r.fit_residual : r.roughness;
  const auto faces = static_cast<std::size_t>(std::max(0, p.labels.count));
  if (judged.size() != n || !labelled) {
    p.face_median.assign(faces, 0.0f);
    p.face_vertices.assign(faces, 0.0f);
    return p;
  }
  p.judged.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.judged[i] = judged[p.order.input_vertex[i]];
  p.interior = face_interior(p.labels, vertex_neighbours(p.mesh), params.face_types.seam_rings);
  FaceRoughness per_face = face_roughness(p.labels, p.interior, p.judged);
  p.face_median = std::move(per_face.median);
  p.face_vertices = std::move(per_face.vertices);
  return p;
}

}  // namespace sherd
