#include "sherd/edge_points.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sherd {

std::vector<std::uint8_t> edge_points(const FaceLabels& labels, const Csr& neighbours) {
  std::vector<std::uint8_t> edge(labels.face_of_vertex.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edge.size(), 16384), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v)
      for (std::uint32_t u : neighbours[v])
        if (labels.face_of_vertex[u] != labels.face_of_vertex[v]) {
          edge[v] = 1;
          break;
        }
  });
  return edge;
}

}  // namespace sherd
