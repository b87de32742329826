#include "sherd/merging.h"

#include "sherd/normals.h"

#include <Eigen/Eigenvalues>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <tuple>

namespace sherd {
namespace {

/// Sums of positions and of their outer products over a face's vertices:
/// enough for the least-squares plane of any union of faces.
struct Moments {
  double count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  void add(const Vec3& p) {
    const Eigen::Vector3d q = p.cast<double>();
    count += 1, sum += q, outer += q * q.transpose();
  }
  Moments& operator+=(const Moments& o) {
    count += o.count, sum += o.sum, outer += o.outer;
    return *this;
  }
  /// Root-mean-square distance of the points from their least-squares
  /// plane, and along their longest axis: the square roots of the
  /// covariance's smallest and largest eigenvalues.
  [[nodiscard]] std::pair<double, double> plane_rms_and_extent() const {
    if (count < 3) return {0, 0};
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance(), Eigen::EigenvaluesOnly);
    return {std::sqrt(std::max(solver.eigenvalues()[0], 0.0)), std::sqrt(std::max(solver.eigenvalues()[2], 0.0))};
  }
  [[nodiscard]] Eigen::Vector3d mean() const { return sum / count; }
  [[nodiscard]] Eigen::Matrix3d covariance() const { return outer / count - mean() * mean().transpose(); }
};

/// A least-squares plane: centroid, unit normal, and the two in-plane axes
/// (longest first), with the RMS distance of the points from it.
struct Plane {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ(), longest = Eigen::Vector3d::UnitX(),
                  across = Eigen::Vector3d::UnitY();
  double rms = 0;
  Plane() = default;
  explicit Plane(const Moments& m) {
    if (m.count < 3) return;
    centre = m.mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.covariance());
    normal = solver.eigenvectors().col(0), across = solver.eigenvectors().col(1), longest = solver.eigenvectors().col(2);
    rms = std::sqrt(std::max(solver.eigenvalues()[0], 0.0));
  }
  [[nodiscard]] double distance(const Eigen::Vector3d& p) const { return std::abs((p - centre).dot(normal)); }
};

/// Disjoint sets over face ids, union by rank with path compression (the
/// paper's choice, after Galler & Fischer 1964). The surviving root carries
/// the merged face's normal sum and type.
class FaceForest {
 public:
  FaceForest(std::vector<Vec3> normal_sums, std::vector<float> sizes, std::vector<Moments> moments,
             std::span<const std::uint8_t> fracture)
      : parent_(normal_sums.size()), rank_(normal_sums.size(), 0), normal_sum_(std::move(normal_sums)),
        size_(std::move(sizes)), moments_(std::move(moments)), fracture_(fracture.begin(), fracture.end()) {
    std::iota(parent_.begin(), parent_.end(), 0u);
  }
  std::uint32_t find(std::uint32_t f) {
    while (parent_[f] != f) {
      parent_[f] = parent_[parent_[f]];
      f = parent_[f];
    }
    return f;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (rank_[a] < rank_[b]) std::swap(a, b);
    parent_[b] = a;
    if (rank_[a] == rank_[b]) ++rank_[a];
    normal_sum_[a] += normal_sum_[b];
    size_[a] += size_[b];
    moments_[a] += moments_[b];
  }
  [[nodiscard]] const Moments& moments(std::uint32_t root) const { return moments_[root]; }
  [[nodiscard]] Vec3 normal(std::uint32_t root) const { return normal_sum_[root].normalized(); }
  /// Whether the face has a direction at all: the mean of its unit normals
  /// is at least half a unit long. A face curving all round (a pot's whole
  /// wall, merged by the cylinder rule) averages to nearly nothing, and its
  /// "normal" would then be noise that rule a compares as if it meant
  /// something.
  [[nodiscard]] bool has_direction(std::uint32_t root) const { return normal_sum_[root].norm() >= 0.5f * size_[root]; }
  [[nodiscard]] bool fracture(std::uint32_t root) const { return fracture_[root] != 0; }
  [[nodiscard]] float size(std::uint32_t root) const { return size_[root]; }
  /// Unites `small` into `large`, the merged face taking large's type.
  void absorb(std::uint32_t large, std::uint32_t small) {
    const bool type = fracture_[large];
    unite(large, small);
    fracture_[find(large)] = type;
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> rank_;
  std::vector<Vec3> normal_sum_;
  std::vector<float> size_;  ///< vertices
  std::vector<Moments> moments_;
  std::vector<std::uint8_t> fracture_;
};

/// Two adjacent merged faces (roots a < b) and their seam.
struct Seam {
  std::uint32_t a, b;
  std::uint32_t vertices = 0;  ///< seam vertices on both sides
  std::uint32_t smooth = 0;    ///< of which not rough
};

/// The labelled vertices with a neighbour in another face, in vertex
/// order. Merging only ever removes seams, so every seam of the merged
/// faces runs through these.
std::vector<std::uint32_t> seam_vertices(const FaceLabels& labels, const Csr& neighbours) {
  std::vector<std::uint32_t> seam;
  for (std::uint32_t v = 0; v < labels.face_of_vertex.size(); ++v) {
    const std::int32_t own = labels.face_of_vertex[v];
    if (own < 0) continue;
    for (std::uint32_t u : neighbours[v])
      if (labels.face_of_vertex[u] >= 0 && labels.face_of_vertex[u] != own) {
        seam.push_back(v);
        break;
      }
  }
  return seam;
}

/// Every pair of adjacent merged faces with its seam, sorted by (a, b).
/// `seam` holds, in vertex order, every vertex that may still be on one;
/// those no longer on any are dropped from it. (Walking every vertex of
/// the mesh in each round of merging took most of the stage.)
std::vector<Seam> current_seams(const FaceLabels& labels, const Csr& neighbours,
                                std::span<const std::uint8_t> rough, FaceForest& forest,
                                std::vector<std::uint32_t>& seam) {
  // One entry per (pair, seam vertex): a vertex counts once per other face
  // it touches, however many neighbours it has there.
  std::vector<std::tuple<std::uint64_t, std::uint32_t>> entries;
  std::vector<std::uint32_t> touched;
  std::size_t kept = 0;
  for (const std::uint32_t v : seam) {
    const std::uint32_t own = forest.find(labels.face_of_vertex[v]);
    touched.clear();
    for (std::uint32_t u : neighbours[v]) {
      if (labels.face_of_vertex[u] < 0) continue;
      const std::uint32_t other = forest.find(labels.face_of_vertex[u]);
      if (other != own && std::find(touched.begin(), touched.end(), other) == touched.end())
        touched.push_back(other);
    }
    if (touched.empty()) continue;
    seam[kept++] = v;
    for (std::uint32_t other : touched) {
      const auto [a, b] = std::minmax(own, other);
      entries.emplace_back((std::uint64_t{a} << 32) | b, v);
    }
  }
  seam.resize(kept);
  std::sort(entries.begin(), entries.end());
  std::vector<Seam> seams;
  for (const auto& [key, v] : entries) {
    if (seams.empty() || ((std::uint64_t{seams.back().a} << 32) | seams.back().b) != key)
      seams.push_back({static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key), 0, 0});
    seams.back().vertices += 1;
    seams.back().smooth += rough[v] ? 0 : 1;
  }
  return seams;
}

/// Merges the pairs accepted by `accept`, smallest normal angle first,
/// re-checking each against the faces as merged so far. Returns the count.
template <class Accept>
std::size_t merge_best_first(std::span<const Seam> seams, FaceForest& forest, Accept accept) {
  std::vector<std::tuple<float, std::uint32_t, std::uint32_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < seams.size(); ++i) {
    const Seam& s = seams[i];
    if (accept(s, forest.normal(s.a), forest.normal(s.b)))
      candidates.emplace_back(angle_degrees(forest.normal(s.a), forest.normal(s.b)), s.a, s.b, i);
  }
  std::sort(candidates.begin(), candidates.end());
  std::size_t merged = 0;
  std::vector<std::uint8_t> grew;  // per root: merged with something in this pass
  for (const auto& [angle, a, b, index] : candidates) {
    const std::uint32_t ra = forest.find(a), rb = forest.find(b);
    if (ra == rb) continue;
    // A side that grew in this pass (even keeping its id) has a new normal:
    // check again, with the seam statistics of the original pair.
    if (grew.size() <= std::max(ra, rb)) grew.resize(std::max(ra, rb) + 1, 0);
    Seam now = seams[index];
    now.a = ra;
    now.b = rb;
    if ((grew[ra] || grew[rb]) && !accept(now, forest.normal(ra), forest.normal(rb))) continue;
    forest.unite(ra, rb);
    grew[forest.find(ra)] = 1;
    ++merged;
  }
  return merged;
}

/// Rule f's two-plane split of one face (`members`, its vertices): 1 per
/// member on the second plane's side, or empty when two planes do not fit
/// it better than one by `ratio`, a part would be under `smallest`, or
/// rule a or b would join the parts again: their mean normals under
/// `min_angle` degrees apart, or a part touching no face but the other.
std::vector<std::uint8_t> two_plane_split(std::span<const std::uint32_t> members, std::span<const Vec3> positions,
                                          std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                          std::span<const std::int32_t> face_of_vertex, double ratio, double smallest,
                                          double min_angle) {
  constexpr int directions = 4, iterations = 20;
  const std::size_t n = members.size();
  std::vector<Eigen::Vector3d> points(n);
  Moments all;
  for (std::size_t i = 0; i < n; ++i) points[i] = positions[members[i]].cast<double>(), all.add(positions[members[i]]);
  const Plane whole(all);
  const auto side_moments = [&](const std::vector<std::uint8_t>& side) {
    std::array<Moments, 2> m;
    for (std::size_t i = 0; i < n; ++i) m[side[i]].add(positions[members[i]]);
    return m;
  };
  // k-planes (two), started from cuts through the centre across each of
  // `directions` in-plane directions, in parallel; the best fit wins. The
  // planes are fitted on every stride-th member (members are in Morton
  // order, so the sample covers the face evenly), at most `sampled` of
  // them: two planes need no more, and on the whole face the fit cost a
  // tenth of a 35k fragment's instructions.
  constexpr std::size_t sampled = 2048;
  const std::size_t stride = std::max<std::size_t>(1, n / sampled);
  std::array<Plane, directions> first, second;
  std::array<double, directions> sums;
  tbb::parallel_for(0, directions, [&](int k) {
    const double angle = std::numbers::pi * k / directions;
    const Eigen::Vector3d cut = std::cos(angle) * whole.longest + std::sin(angle) * whole.across;
    std::vector<std::uint8_t> side;
    std::array<Moments, 2> m;
    for (std::size_t i = 0; i < n; i += stride) {
      side.push_back((points[i] - whole.centre).dot(cut) > 0);
      m[side.back()].add(positions[members[i]]);
    }
    sums[k] = std::numeric_limits<double>::infinity();
    for (int it = 0; it < iterations; ++it) {
      if (m[0].count < 3 || m[1].count < 3) return;
      const Plane a(m[0]), b(m[1]);
      bool changed = false;
      m = {};
      for (std::size_t i = 0, j = 0; i < n; i += stride, ++j) {
        const std::uint8_t s = b.distance(points[i]) < a.distance(points[i]);
        changed = changed || s != side[j];
        side[j] = s;
        m[s].add(positions[members[i]]);
      }
      if (!changed) break;
    }
    if (m[0].count < 3 || m[1].count < 3) return;
    const Plane a(m[0]), b(m[1]);
    first[k] = a, second[k] = b;
    sums[k] = m[0].count * a.rms * a.rms + m[1].count * b.rms * b.rms;
  });
  const auto k = std::min_element(sums.begin(), sums.end()) - sums.begin();
  if (!std::isfinite(sums[k])) return {};
  std::vector<std::uint8_t> best(n);
  for (std::size_t i = 0; i < n; ++i) best[i] = second[k].distance(points[i]) < first[k].distance(points[i]);

  // Each side keeps its largest connected region; the rest joins, ring by
  // ring, the side most of its settled neighbours are on.
  std::vector<std::int32_t> index_of(face_of_vertex.size(), -1);
  for (std::size_t i = 0; i < n; ++i) index_of[members[i]] = static_cast<std::int32_t>(i);
  const std::int32_t face = face_of_vertex[members[0]];
  const auto members_around = [&](std::size_t i, auto&& visit) {
    for (std::uint32_t u : neighbours[members[i]])
      if (face_of_vertex[u] == face && index_of[u] >= 0) visit(static_cast<std::size_t>(index_of[u]));
  };
  std::vector<std::int32_t> region(n, -1);
  std::array<std::int32_t, 2> largest{-1, -1};
  std::array<std::size_t, 2> largest_size{0, 0};
  std::vector<std::size_t> stack;
  std::int32_t regions = 0;
  for (std::size_t start = 0; start < n; ++start) {
    if (region[start] >= 0) continue;
    std::size_t size = 0;
    region[start] = regions, stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++size;
      members_around(i, [&](std::size_t j) {
        if (region[j] < 0 && best[j] == best[start]) region[j] = regions, stack.push_back(j);
      });
    }
    if (size > largest_size[best[start]]) largest_size[best[start]] = size, largest[best[start]] = regions;
    ++regions;
  }
  constexpr std::uint8_t unsettled = 2;
  std::vector<std::uint8_t> side(n);
  for (std::size_t i = 0; i < n; ++i) side[i] = region[i] == largest[best[i]] ? best[i] : unsettled;
  for (bool moved = true; moved;) {
    moved = false;
    std::vector<std::uint8_t> next = side;
    for (std::size_t i = 0; i < n; ++i) {
      if (side[i] != unsettled) continue;
      std::array<int, 2> votes{0, 0};
      members_around(i, [&](std::size_t j) {
        if (side[j] != unsettled) ++votes[side[j]];
      });
      if (votes[0] + votes[1] == 0) continue;
      next[i] = votes[1] > votes[0] || (votes[1] == votes[0] && best[i] == 1);
      moved = true;
    }
    side = std::move(next);
  }
  // A member no settled region reaches (the face is in pieces) stays
  // with the first plane.
  for (std::uint8_t& s : side) s = s == 1;

  // Rule b would join a part that touches no face but the other again.
  std::array<bool, 2> touches_other_face{false, false};
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t u : neighbours[members[i]])
      if (face_of_vertex[u] >= 0 && face_of_vertex[u] != face) touches_other_face[side[i]] = true;
  if (!touches_other_face[0] || !touches_other_face[1]) return {};
  const auto m = side_moments(side);
  if (std::min(m[0].count, m[1].count) < smallest) return {};
  const double parts = std::max({Plane(m[0]).rms, Plane(m[1]).rms, 1e-6 * std::sqrt(all.outer.trace() / all.count)});
  if (whole.rms < ratio * parts) return {};
  std::array<Vec3, 2> normal_sum{Vec3::Zero(), Vec3::Zero()};
  for (std::size_t i = 0; i < n; ++i) normal_sum[side[i]] += vertex_normals[members[i]];
  if (angle_degrees(normal_sum[0].normalized(), normal_sum[1].normalized()) < min_angle) return {};
  return side;
}

/// Rule f: splits every wide fracture face that two planes fit far better
/// than one, the parts again, until none splits. Returns how many splits.
std::size_t split_two_plane_faces(FaceLabels& labels, std::vector<std::uint8_t>& fracture, std::span<const Vec3> positions,
                                  std::span<const Vec3> vertex_normals, const Csr& neighbours,
                                  const MergingParams& params) {
  if (params.split_ratio <= 0 || labels.count == 0) return 0;
  std::size_t labelled = 0;
  for (std::int32_t f : labels.face_of_vertex) labelled += f >= 0;
  const double smallest = params.split_share * static_cast<double>(labelled);
  std::size_t splits = 0;
  std::vector<std::int32_t> pending;
  {
    const std::vector<std::uint8_t> wide = wide_faces(labels, neighbours, params.strip_rings);
    for (std::int32_t f = 0; f < labels.count; ++f)
      if (fracture[f] && wide[f]) pending.push_back(f);
  }
  while (!pending.empty()) {
    const std::int32_t f = pending.back();
    pending.pop_back();
    std::vector<std::uint32_t> members;
    for (std::uint32_t v = 0; v < labels.face_of_vertex.size(); ++v)
      if (labels.face_of_vertex[v] == f) members.push_back(v);
    if (static_cast<double>(members.size()) < 2 * smallest) continue;
    const std::vector<std::uint8_t> side =
        two_plane_split(members, positions, vertex_normals, neighbours, labels.face_of_vertex, params.split_ratio,
                        smallest, params.similar_normals ? params.gamma : 0.0);
    if (side.empty()) continue;
    const std::int32_t g = labels.count++;
    fracture.push_back(fracture[f]);
    for (std::size_t i = 0; i < members.size(); ++i)
      if (side[i]) labels.face_of_vertex[members[i]] = g;
    pending.push_back(f), pending.push_back(g);
    ++splits;
  }
  if (splits) compact_labels(labels, fracture);
  return splits;
}

/// The forest of `labels`' faces, each its own set, with its normal sum,
/// size and position moments.
FaceForest forest_of(const FaceLabels& labels, std::span<const std::uint8_t> fracture,
                     std::span<const Vec3> positions, std::span<const Vec3> vertex_normals) {
  std::vector<Vec3> sums(labels.count, Vec3::Zero());
  std::vector<float> sizes(labels.count, 0.0f);
  std::vector<Moments> moments(labels.count);
  for (std::size_t v = 0; v < labels.face_of_vertex.size(); ++v)
    if (const std::int32_t f = labels.face_of_vertex[v]; f >= 0)
      sums[f] += vertex_normals[v], sizes[f] += 1, moments[f].add(positions[v]);
  return FaceForest(std::move(sums), std::move(sizes), std::move(moments), fracture);
}

/// `labels` with every face replaced by its root in `forest`.
FaceLabels with_roots(const FaceLabels& labels, FaceForest& forest) {
  FaceLabels current = labels;
  for (std::int32_t& f : current.face_of_vertex)
    if (f >= 0) f = static_cast<std::int32_t>(forest.find(f));
  return current;
}

/// Rule e, one pass: adjacent fracture faces, a narrow one with a narrow
/// one or (`onto_wide`) with a wide one, merge when their union lies on one
/// plane about as closely as its parts: its RMS distance from its
/// least-squares plane at most `plane_ratio` times the larger of the two
/// parts' own — for a narrow face and a wide one, the wide one's, the
/// plane the narrow piece joins. The flattest union first, one merge per
/// face and pass (a grown face has a new plane). Returns the merges.
std::size_t join_plane_pieces(const FaceLabels& labels, const Csr& neighbours, std::span<const Seam> seams,
                              FaceForest& forest, const MergingParams& params, bool onto_wide) {
  const std::vector<std::uint8_t> wide =
      wide_faces(with_roots(labels, forest), neighbours, params.strip_rings);
  std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> candidates;
  for (const Seam& s : seams) {
    if (!forest.fracture(s.a) || !forest.fracture(s.b) || (wide[s.a] && wide[s.b])) continue;
    if ((wide[s.a] || wide[s.b]) && !onto_wide) continue;
    Moments both = forest.moments(s.a);
    both += forest.moments(s.b);
    const auto [rms, extent] = both.plane_rms_and_extent();
    // Parts flat to rounding (a test's exact plane) count as a millionth
    // of the union's extent off their plane.
    const auto part_rms = [&](std::uint32_t f, std::uint32_t other) {
      return wide[other] ? 0.0 : forest.moments(f).plane_rms_and_extent().first;
    };
    const double parts = std::max({part_rms(s.a, s.b), part_rms(s.b, s.a), 1e-6 * extent});
    const double ratio = rms / parts;
    if (ratio <= params.plane_ratio) candidates.emplace_back(ratio, s.a, s.b);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::uint8_t> grew(labels.count, 0);
  std::size_t m = 0;
  for (const auto& [ratio, a, b] : candidates) {
    if (grew[a] || grew[b]) continue;
    forest.unite(a, b);
    grew[a] = grew[b] = 1;
    ++m;
  }
  return m;
}

/// `labels` compacted to the roots of `forest` (in first-vertex order),
/// `fracture` the roots' types.
void settle(FaceLabels& labels, std::vector<std::uint8_t>& fracture, FaceForest& forest) {
  fracture.resize(labels.count);
  for (std::uint32_t f = 0; f < static_cast<std::uint32_t>(labels.count); ++f)
    fracture[f] = forest.fracture(forest.find(f));
  labels = with_roots(labels, forest);
  compact_labels(labels, fracture);
}

}  // namespace

MergeResult merge_faces(const FaceLabels& labels, std::span<const std::uint8_t> fracture,
                        std::span<const Vec3> positions, std::span<const Vec3> vertex_normals,
                        const Csr& neighbours, std::span<const std::uint8_t> rough,
                        const MergingParams& params) {
  FaceForest forest = forest_of(labels, fracture, positions, vertex_normals);
  const double total_vertices = static_cast<double>(std::count_if(
      labels.face_of_vertex.begin(), labels.face_of_vertex.end(), [](std::int32_t f) { return f >= 0; }));
  MergeResult result;
  const auto gamma = static_cast<float>(params.gamma);

  std::vector<std::uint32_t> seam = seam_vertices(labels, neighbours);
  for (;;) {
    auto seams = current_seams(labels, neighbours, rough, forest, seam);
    if (params.similar_normals) {
      const std::size_t m = merge_best_first(seams, forest, [&](const Seam& s, const Vec3& na, const Vec3& nb) {
        const std::uint32_t a = forest.find(s.a), b = forest.find(s.b);
        return forest.fracture(a) == forest.fracture(b) && forest.has_direction(a) && forest.has_direction(b) &&
               angle_degrees(na, nb) < gamma;
      });
      result.similar_merges += m;
      if (m) continue;
    }
    if (params.enclosed_fracture) {
      // Neighbour count per root from the sorted seam list.
      std::vector<std::uint32_t> degree(labels.count, 0), only(labels.count, 0);
      for (const Seam& s : seams) {
        ++degree[s.a], only[s.a] = s.b;
        ++degree[s.b], only[s.b] = s.a;
      }
      std::size_t m = 0;
      for (std::uint32_t f = 0; f < static_cast<std::uint32_t>(labels.count); ++f) {
        if (degree[f] != 1 || forest.find(f) != f || !forest.fracture(f)) continue;
        const std::uint32_t g = forest.find(only[f]);
        if (g != f && forest.fracture(g)) {
          forest.unite(f, g);
          ++m;
        }
      }
      result.enclosed_merges += m;
      if (m) continue;
    }
    if (params.cylinder_rule) {
      const std::size_t m = merge_best_first(seams, forest, [&](const Seam& s, const Vec3&, const Vec3&) {
        return !forest.fracture(forest.find(s.a)) && !forest.fracture(forest.find(s.b)) &&
               static_cast<double>(s.smooth) > params.rho * static_cast<double>(s.vertices);
      });
      result.cylinder_merges += m;
      if (m) continue;
    }
    if (params.splinter_share > 0) {
      // Per root: the neighbour it shares the longest seam with, one of its
      // own type first (its type rests on its own interior; the longest
      // seam of a strip is often with the other type).
      std::vector<std::uint32_t> best_seam(labels.count, 0), best(labels.count, 0);
      std::vector<std::uint8_t> best_same(labels.count, 0);
      for (const Seam& s : seams)
        for (auto [f, g] : {std::pair{s.a, s.b}, std::pair{s.b, s.a}}) {
          const bool same = forest.fracture(f) == forest.fracture(g);
          if (std::pair{same, s.vertices} > std::pair{best_same[f] != 0, best_seam[f]})
            best_seam[f] = s.vertices, best[f] = g, best_same[f] = same;
        }
      const float limit = static_cast<float>(params.splinter_share * static_cast<double>(total_vertices));
      std::vector<std::pair<float, std::uint32_t>> splinters;  // smallest first
      for (std::uint32_t f = 0; f < static_cast<std::uint32_t>(labels.count); ++f)
        if (forest.find(f) == f && best_seam[f] > 0 && forest.size(f) < limit) splinters.emplace_back(forest.size(f), f);
      std::sort(splinters.begin(), splinters.end());
      std::size_t m = 0;
      for (const auto& [size, f] : splinters) {
        const std::uint32_t rf = forest.find(f), g = forest.find(best[f]);
        if (rf == g || forest.size(rf) >= limit) continue;
        forest.absorb(g, rf);
        ++m;
      }
      result.splinter_merges += m;
      if (m) continue;
    }
    if (params.plane_ratio > 0) {
      const std::size_t m = join_plane_pieces(labels, neighbours, seams, forest, params, false);
      result.plane_merges += m;
      if (m) continue;
    }
    break;
  }
  result.labels = labels;
  settle(result.labels, result.fracture, forest);
  result.plane_splits = split_two_plane_faces(result.labels, result.fracture, positions, vertex_normals, neighbours, params);
  // Rule e once more, onto the wide faces rule f has left each on its own
  // plane: the narrow pieces along a break's edge (a strip region growing
  // cut off, a rounding typed fracture) join the break they lie on. Before
  // rule f they would join a face that still holds two breaks, and keep it
  // from splitting.
  if (params.plane_ratio > 0) {
    FaceForest split = forest_of(result.labels, result.fracture, positions, vertex_normals);
    std::vector<std::uint32_t> split_seam = seam_vertices(result.labels, neighbours);
    while (const std::size_t m = join_plane_pieces(
               result.labels, neighbours, current_seams(result.labels, neighbours, rough, split, split_seam),
               split, params, true))
      result.plane_merges += m;
    settle(result.labels, result.fracture, split);
  }
  return result;
}

}  // namespace sherd
