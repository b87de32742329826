// Stage 7 — merging faces (Xun et al. 2015, §5 and the cylinder rule of §6).
//
// Union–find with union by rank and path compression; passes repeat until
// one merges nothing:
//  a. adjacent faces of the same type whose normals differ by less than γ;
//  b. a fracture face whose only neighbouring face is one fracture face;
//  c. cylinder rule: adjacent original faces A, B whose seam (vertices of A
//     with a neighbour in B, plus those of B with a neighbour in A) is
//     smooth — its share of non-rough points exceeds ρ — are one curved
//     surface. A natural break never forms a cylinder, so only original
//     faces merge this way;
//  d. beyond the paper: a splinter (a face under `splinter_share` of the
//     vertices) joins the neighbour it shares the longest seam with;
//  e. beyond the paper: two adjacent narrow fracture faces whose union
//     lies on one plane about as closely as its parts do are one break.
//     Where a break is a strip a few rings wide (across a pot's wall, at
//     the analysis scale) with rounded edges on both sides, its normals
//     sweep from one wall's to the other's, and region growing cuts it
//     into pieces 20–80° apart in mean normal, so rule a cannot join them;
//     their positions still lie on the break's plane. Two breaks meeting
//     at the strip's corner do not: the union of an L is far off any one
//     plane. Positions, not normals, and a ratio, not a length, so the
//     rule reads the same at any relief and scale. After rule f, once more
//     with the wide faces too: a narrow fracture face joins an adjacent
//     wide one when their union lies on one plane about as closely as the
//     wide face alone — the strips along a break's edge (a piece region
//     growing cut off, a rounding typed fracture) join the break they lie
//     on. Not before rule f: joined to a face that still holds two breaks,
//     a strip lies on neither plane and keeps the face from splitting.
//  f. beyond the paper, after the rest: a wide fracture face (not narrow
//     in rule e's sense) that two planes fit far better than one is two
//     breaks, and splits in two. Region growing crosses a ridge of 10–40°
//     between two breaks where smoothing has made the turn gradual, and no
//     rule above can take the faces apart again. Rule e's converse, in the
//     same terms: the face's RMS distance from its least-squares plane
//     against the larger of the two parts'. The parts come from two-plane
//     k-means (started from four cuts through the centre, the best fit
//     kept), each side kept to one connected region; a split that rule a
//     or b would undo (normals under γ apart, a part touching no face but
//     the other) is not made. Parts are split again until none splits.
// Candidates are taken best first (smallest normal angle, for rule e the
// smallest ratio, then ids), and rule f walks faces by id, so the result
// is deterministic.
#pragma once

#include "sherd/faces.h"

#include <vector>

namespace sherd {

struct MergingParams {
  /// γ, largest normal angle in degrees for rule a (no value in the paper).
  /// Default chosen by the quality sweep (bench/README.md).
  double gamma = 20.0;
  /// ρ, share of non-rough seam points above which rule c merges (no value
  /// in the paper). Default chosen by the quality sweep (bench/README.md).
  double rho = 0.3;
  /// Beyond the paper: after rules a–c, a face smaller than this share of
  /// the mesh's vertices joins the neighbour of its own type it shares the
  /// longest seam with, or, with none of its type, the longest-seam
  /// neighbour, taking its type (0 = off). Default chosen by the quality
  /// sweep (bench/README.md).
  double splinter_share = 0.005;
  /// Rule e (ours): two adjacent fracture faces, both narrow, merge when
  /// the RMS distance of their union's positions from its least-squares
  /// plane is at most this many times the larger of the parts'; after rule
  /// f, a narrow one and a wide one when it is at most this many times the
  /// wide one's (0 = off).
  /// Default chosen on the benchmark sets (bench/README.md: 1.3–1.5 score
  /// alike, 2 joins true breaks).
  double plane_ratio = 1.5;
  /// Rules e and f: a face is narrow when none of its vertices is this
  /// many rings from another face. Default chosen on the benchmark sets (4–6 score
  /// alike; every fracture face costs ARI).
  int strip_rings = 5;
  /// Rule f (ours): a wide fracture face (one reaching `strip_rings`)
  /// splits in two when the RMS distance of its positions from its
  /// least-squares plane is at least this many times the larger of the two
  /// parts' from theirs (0 = off). Any value over `plane_ratio` keeps rule
  /// e's and f's verdicts apart; chosen on the benchmark sets
  /// (bench/README.md: 2 and 2.5 score alike, 2 with the higher ARI; one
  /// plane with relief reads 1.5–1.8).
  double split_ratio = 2.0;
  /// Rule f: each part at least this share of the mesh's vertices (twice
  /// `splinter_share`: a part must be a face, not a splinter; the facets
  /// lost to a neighbouring break are 1–18 % of the vertices).
  double split_share = 0.01;
  bool similar_normals = true;  ///< rule a on/off (for ablations)
  bool enclosed_fracture = true;///< rule b on/off
  bool cylinder_rule = true;    ///< rule c on/off
};

struct MergeResult {
  FaceLabels labels;                   ///< compacted
  std::vector<std::uint8_t> fracture;  ///< per merged face
  std::size_t similar_merges = 0, enclosed_merges = 0, cylinder_merges = 0, splinter_merges = 0, plane_merges = 0;
  std::size_t plane_splits = 0;  ///< rule f
};

/// Merges `labels` (with `fracture` per face) by rules a–f; `positions`
/// are those the normals were computed from (the smoothed ones).
[[nodiscard]] MergeResult merge_faces(const FaceLabels& labels, std::span<const std::uint8_t> fracture,
                                      std::span<const Vec3> positions, std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                      std::span<const std::uint8_t> rough, const MergingParams& params = {});

}  // namespace sherd
