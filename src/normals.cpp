#include "sherd/normals.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sherd {

std::vector<Vec3> vertex_normals(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                 const Csr& triangles_of_vertex) {
  // Sum per vertex from its own triangle list: no atomics, no scatter.
  std::vector<Vec3> normals(positions.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 2048), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      Vec3 sum = Vec3::Zero();
      for (std::uint32_t t : triangles_of_vertex[v]) {
        const Triangle& tri = triangles[t];
        sum += (positions[tri[1]] - positions[tri[0]]).cross(positions[tri[2]] - positions[tri[0]]);
      }
      const float length = sum.norm();
      normals[v] = length > 0 ? Vec3(sum / length) : Vec3::Zero();
    }
  });
  return normals;
}

}  // namespace sherd
