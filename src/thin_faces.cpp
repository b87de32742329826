#include "sherd/thin_faces.h"

namespace sherd {

std::size_t dissolve_thin_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                const ThinFaceParams& params) {
  if (params.min_width <= 0 || labels.count == 0) return 0;
  return dissolve_faces(labels, vertex_normals, neighbours, wide_faces(labels, neighbours, params.min_width));
}

}  // namespace sherd
