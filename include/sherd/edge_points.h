// Stage 8 — edge points (Xun et al. 2015, §5, steps 1–4).
//
// v is an edge point of its face when some neighbour belongs to another face
// (the paper's "∀" in step 2b is a typo for "∃": with "∀" no vertex of a
// face with two or more vertices could ever qualify).
#pragma once

#include "sherd/faces.h"

#include <vector>

namespace sherd {

/// 1 for every edge point.
[[nodiscard]] std::vector<std::uint8_t> edge_points(const FaceLabels& labels, const Csr& neighbours);

}  // namespace sherd
