#include "sherd/scan_seams.h"

#include <algorithm>
#include <array>
#include <limits>

namespace sherd {
namespace {

/// A face's local surface near one analysis vertex.
struct LocalPlane {
  std::int32_t face = -1;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
};

/// Faces kept per analysis vertex: a seam vertex rarely sees more than
/// three (a junction), never more than this.
constexpr std::size_t kMaxFaces = 4;

}  // namespace

std::size_t place_seams_on_scan(std::span<const Vec3> positions, std::span<const std::uint32_t> cluster,
                                const PreparedMesh& analysis, std::span<const std::int32_t> analysis_face,
                                std::span<std::int32_t> face) {
  const Csr& rings = analysis.neighbours;
  const std::size_t m = rings.rows();
  // Internal analysis vertex → its face, and input → internal numbering.
  std::vector<std::int32_t> face_of(m);
  std::vector<std::uint32_t> internal(m);
  for (std::uint32_t i = 0; i < m; ++i) {
    face_of[i] = analysis_face[analysis.order.input_vertex[i]];
    internal[analysis.order.input_vertex[i]] = i;
  }
  // Local planes of every analysis vertex on a seam (empty elsewhere).
  std::vector<std::array<LocalPlane, kMaxFaces>> planes(m);
  std::vector<std::uint8_t> on_seam(m, 0);
  std::vector<std::uint32_t> near;
  for (std::uint32_t s = 0; s < m; ++s) {
    if (face_of[s] < 0) continue;
    for (std::uint32_t u : rings[s]) on_seam[s] |= face_of[u] != face_of[s];
    if (!on_seam[s]) continue;
    // Two rings around s (with repeats: they only weigh the mean).
    near.assign(1, s);
    for (std::uint32_t u : rings[s]) {
      near.push_back(u);
      for (std::uint32_t w : rings[u]) near.push_back(w);
    }
    std::array<LocalPlane, kMaxFaces>& mine = planes[s];
    std::array<float, kMaxFaces> weight{};
    for (std::uint32_t u : near) {
      if (face_of[u] < 0) continue;
      std::size_t k = 0;
      while (k < kMaxFaces && mine[k].face >= 0 && mine[k].face != face_of[u]) ++k;
      if (k == kMaxFaces) continue;
      mine[k].face = face_of[u];
      mine[k].point += analysis.mesh.positions[u];
      mine[k].normal += analysis.normals[u];
      weight[k] += 1;
    }
    for (std::size_t k = 0; k < kMaxFaces && mine[k].face >= 0; ++k) {
      mine[k].point /= weight[k];
      mine[k].normal.normalize();
    }
  }
  std::size_t moved = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (cluster[v] == no_cluster) continue;
    const std::uint32_t s = internal[cluster[v]];
    if (!on_seam[s]) continue;
    float best = std::numeric_limits<float>::max();
    std::int32_t chosen = face[v];
    for (const LocalPlane& plane : planes[s]) {
      if (plane.face < 0) break;
      const float distance = std::abs(plane.normal.dot(positions[v] - plane.point));
      if (distance < best) best = distance, chosen = plane.face;
    }
    moved += chosen != face[v];
    face[v] = chosen;
  }
  return moved;
}

}  // namespace sherd
