#include "sherd/descriptors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace sherd {

std::vector<FaceDescriptor> describe_faces(const Mesh& mesh, const FaceLabels& labels,
                                           std::span<const std::uint8_t> fracture,
                                           std::span<const std::int32_t> triangle_face,
                                           std::span<const float> roughness, std::span<const EdgeLine> lines) {
  std::vector<FaceDescriptor> faces(labels.count);
  std::vector<Vec3> weighted_normal(labels.count, Vec3::Zero());
  for (std::int32_t f = 0; f < labels.count; ++f) {
    faces[f].id = f;
    faces[f].fracture = fracture[f] != 0;
  }
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0) {
      faces[f].vertex_count += 1;
      faces[f].mean_roughness += roughness[v];
    }
  // The cross products in parallel, a chunk of triangles at a time; the
  // sums in triangle order, so that they do not depend on the threads.
  constexpr std::size_t chunk = 65536;
  struct Cross {
    Vec3 vector;
    float norm;
  };
  std::vector<Cross> cross(std::min(chunk, mesh.triangle_count()));
  for (std::size_t first = 0; first < mesh.triangle_count(); first += chunk) {
    const std::size_t last = std::min(mesh.triangle_count(), first + chunk);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last, 4096), [&](const auto& range) {
      for (std::size_t t = range.begin(); t != range.end(); ++t) {
        const Triangle& tri = mesh.triangles[t];
        const Vec3 c =
            (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
        cross[t - first] = {c, c.norm()};
      }
    });
    for (std::size_t t = first; t < last; ++t) {
      const std::int32_t f = triangle_face[t];
      if (f < 0) continue;
      faces[f].area += 0.5 * cross[t - first].norm;
      weighted_normal[f] += cross[t - first].vector;
    }
  }
  for (const EdgeLine& line : lines) {
    for (auto [f, g] : {std::pair{line.face_a, line.face_b}, std::pair{line.face_b, line.face_a}}) {
      faces[f].boundary_length += line.length;
      faces[f].neighbours.push_back(g);
    }
  }
  for (std::int32_t f = 0; f < labels.count; ++f) {
    FaceDescriptor& d = faces[f];
    if (d.vertex_count) d.mean_roughness /= static_cast<double>(d.vertex_count);
    d.mean_normal = weighted_normal[f].normalized();
    std::sort(d.neighbours.begin(), d.neighbours.end());
    d.neighbours.erase(std::unique(d.neighbours.begin(), d.neighbours.end()), d.neighbours.end());
  }
  return faces;
}

}  // namespace sherd
