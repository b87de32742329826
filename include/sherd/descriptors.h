// Per-face descriptors for reassembly (beyond the paper): what a matching
// step needs to know about each face without reading the mesh again.
#pragma once

#include "sherd/edge_lines.h"

#include <vector>

namespace sherd {

struct FaceDescriptor {
  std::int32_t id = 0;
  bool fracture = false;
  std::size_t vertex_count = 0;
  double area = 0;                      ///< of the triangles assigned to the face
  Vec3 mean_normal = Vec3::Zero();      ///< unit, area-weighted over its triangles
  double mean_roughness = 0;            ///< mean e_{k,r} of its vertices
  std::vector<std::int32_t> neighbours; ///< faces it shares an edge line with, ascending
  double boundary_length = 0;           ///< total length of its edge lines
};

[[nodiscard]] std::vector<FaceDescriptor> describe_faces(const Mesh& mesh, const FaceLabels& labels,
                                                         std::span<const std::uint8_t> fracture,
                                                         std::span<const std::int32_t> triangle_face,
                                                         std::span<const float> roughness,
                                                         std::span<const EdgeLine> lines);

}  // namespace sherd
