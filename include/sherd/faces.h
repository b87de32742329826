// A segmentation of the mesh vertices into faces (facets), and the small
// per-face quantities several stages share.
#pragma once

#include "sherd/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace sherd {

/// Face id per vertex, 0..count-1, or -1 for a vertex no triangle uses.
struct FaceLabels {
  std::vector<std::int32_t> face_of_vertex;
  std::int32_t count = 0;
};

/// Renumbers face ids to 0..count-1 in order of their smallest vertex, so
/// that results do not depend on the history of merges.
void compact_labels(FaceLabels& labels);

/// compact_labels, with a per-face value (a face's type) following its face.
void compact_labels(FaceLabels& labels, std::vector<std::uint8_t>& per_face);

/// The vertices of every face, as CSR rows in ascending vertex order.
[[nodiscard]] Csr face_vertices(const FaceLabels& labels);

/// Unit mean normal of every face: the normalised sum of its vertex normals
/// (the paper's n_S).
[[nodiscard]] std::vector<Vec3> face_normals(const FaceLabels& labels, std::span<const Vec3> vertex_normals);

/// Ring distance of every vertex from the nearest vertex of another face,
/// walking inside its own face, capped at `cap` (0 for a vertex with a
/// neighbour in another face).
[[nodiscard]] std::vector<std::uint8_t> seam_distance(const FaceLabels& labels, const Csr& neighbours, int cap);

/// Per face, 1 where its vertices form more than one connected region
/// (faces are meant to be one region each). Only faces marked in `only`
/// are walked when it is given (others read 0).
[[nodiscard]] std::vector<std::uint8_t> split_faces(const FaceLabels& labels, const Csr& neighbours,
                                                    std::span<const std::uint8_t> only = {});

/// Majority votes along the seams, up to `passes` times: a vertex with a
/// neighbour in another face takes the face that holds more than half of
/// its labelled neighbours, every vote judged on the labels of the pass
/// before (the result does not depend on the order or the threads). A
/// face of a vertex or two can lose them all: compact_labels after.
/// Returns how many vertices changed face.
std::size_t vote_seams(FaceLabels& labels, const Csr& neighbours, int passes);

/// Per face: whether one of its vertices is `width` rings or more from
/// another face.
[[nodiscard]] std::vector<std::uint8_t> wide_faces(const FaceLabels& labels, const Csr& neighbours, int width);

/// Dissolves every face not marked in `keeps`: its vertices go, ring by ring
/// from the kept faces around them, to the adjacent face whose mean normal
/// is closest to the vertex's own, which puts the new seam where the normal
/// has turned half-way. A component made only of dissolved faces keeps one
/// face of its own. Ids are compacted after. Returns how many faces were
/// dissolved, or 0 without change when none or all would go.
std::size_t dissolve_faces(FaceLabels& labels, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                           std::span<const std::uint8_t> keeps);

}  // namespace sherd
