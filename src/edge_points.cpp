#include "sherd/edge_points.h"

namespace sherd {

std::vector<std::uint8_t> edge_points(const FaceLabels& labels, const Csr& neighbours) {
  std::vector<std::uint8_t> edge(labels.face_of_vertex.size(), 0);
  for (std::size_t v = 0; v < edge.size(); ++v)
    for (std::uint32_t u : neighbours[v])
      if (labels.face_of_vertex[u] != labels.face_of_vertex[v]) {
        edge[v] = 1;
        break;
      }
  return edge;
}

}  // namespace sherd
