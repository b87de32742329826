#include "sherd/rough_patches.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace sherd {

std::size_t split_rough_patches(FaceLabels& labels, std::vector<std::uint8_t>& fracture,
                                std::span<const std::uint8_t> interior, std::span<const float> roughness,
                                double threshold, const Csr& neighbours, int grow_rings,
                                const RoughPatchParams& params) {
  if (params.min_share <= 0) return 0;
  std::vector<std::int32_t>& face = labels.face_of_vertex;
  const std::size_t n = face.size();
  const auto candidate = [&](std::uint32_t v) { return face[v] >= 0 && !fracture[face[v]] && interior[v]; };

  // Core points, cleaned by majority votes among same-face interior points.
  const double strong = params.factor * threshold;
  std::vector<std::uint8_t> core(n, 0), vote(n, 0);
  std::size_t labelled = 0;
  for (std::uint32_t v = 0; v < n; ++v) {
    labelled += face[v] >= 0;
    core[v] = candidate(v) && roughness[v] > strong;
  }
  for (int pass = 0; pass < params.majority_passes; ++pass) {
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!candidate(v)) continue;
      int votes = core[v], voters = 1;
      for (std::uint32_t u : neighbours[v])
        if (face[u] == face[v] && interior[u]) votes += core[u], ++voters;
      vote[v] = 2 * votes > voters;
    }
    core.swap(vote);
  }

  // Connected cores large enough become fracture faces.
  const auto min_core = static_cast<std::size_t>(params.min_share * static_cast<double>(labelled));
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::uint32_t> patch, frontier, next;
  std::vector<std::int32_t> split_from;  // per new patch face: the original face it came from
  for (std::uint32_t seed = 0; seed < n; ++seed) {
    // A core vertex an earlier patch grew over belongs to that patch.
    if (!core[seed] || seen[seed] || fracture[face[seed]]) continue;
    const std::int32_t from = face[seed];
    patch.assign(1, seed);
    seen[seed] = 1;
    for (std::size_t i = 0; i < patch.size(); ++i)
      for (std::uint32_t u : neighbours[patch[i]])
        if (core[u] && !seen[u] && face[u] == from) seen[u] = 1, patch.push_back(u);
    if (patch.size() < std::max<std::size_t>(min_core, 1)) continue;
    const std::int32_t id = labels.count++;
    fracture.push_back(1);
    split_from.push_back(from);
    for (std::uint32_t v : patch) face[v] = id;
    frontier = patch;
    for (int ring = 0; ring < grow_rings && !frontier.empty(); ++ring) {
      next.clear();
      for (std::uint32_t v : frontier)
        for (std::uint32_t u : neighbours[v])
          if (face[u] == from && roughness[u] > threshold) face[u] = id, next.push_back(u);
      frontier.swap(next);
    }
  }
  if (split_from.empty()) return 0;

  // What is left of a split face: one face per connected piece, the
  // largest keeping the id and type, a smaller one fracture when most of
  // it is rough; a face the patches took whole goes.
  std::vector<std::uint8_t> cut(labels.count, 0);
  for (std::int32_t f : split_from) cut[f] = 1;
  std::fill(seen.begin(), seen.end(), 0);
  std::vector<std::uint32_t> members;                                 // the pieces, one after another
  std::vector<std::tuple<std::int32_t, std::size_t, std::size_t>> pieces;  // face, begin, end
  for (std::uint32_t seed = 0; seed < n; ++seed) {
    if (face[seed] < 0 || !cut[face[seed]] || seen[seed]) continue;
    const std::size_t begin = members.size();
    members.push_back(seed);
    seen[seed] = 1;
    for (std::size_t i = begin; i < members.size(); ++i)
      for (std::uint32_t u : neighbours[members[i]])
        if (face[u] == face[seed] && !seen[u]) seen[u] = 1, members.push_back(u);
    pieces.emplace_back(face[seed], begin, members.size());
  }
  std::vector<std::int32_t> origin(labels.count);  // the face a face was split from (itself for the rest)
  for (std::int32_t f = 0; f < labels.count; ++f) origin[f] = f;
  for (std::size_t i = 0; i < split_from.size(); ++i) origin[labels.count - split_from.size() + i] = split_from[i];
  std::vector<std::size_t> largest(labels.count, 0);
  for (auto [f, begin, end] : pieces) largest[f] = std::max(largest[f], end - begin);
  for (auto [f, begin, end] : pieces) {
    if (end - begin == largest[f]) {
      largest[f] = 0;  // the first piece of that size keeps the id
      continue;
    }
    std::size_t rough = 0;
    for (std::size_t i = begin; i < end; ++i) rough += roughness[members[i]] > threshold;
    const std::int32_t id = labels.count++;
    fracture.push_back(2 * rough > end - begin);
    origin.push_back(f);
    for (std::size_t i = begin; i < end; ++i) face[members[i]] = id;
  }

  // Fracture parts split from one face that touch are one break.
  std::vector<std::int32_t> joined(labels.count);
  std::iota(joined.begin(), joined.end(), 0);
  const auto root = [&](std::int32_t f) {
    while (joined[f] != f) f = joined[f] = joined[joined[f]];
    return f;
  };
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::int32_t f = face[v];
    if (f < 0 || !fracture[f] || origin[f] == f) continue;
    for (std::uint32_t u : neighbours[v])
      if (const std::int32_t g = face[u]; g >= 0 && g != f && fracture[g] && origin[g] == origin[f])
        joined[std::max(root(f), root(g))] = std::min(root(f), root(g));
  }
  for (std::int32_t& f : face)
    if (f >= 0) f = root(f);
  compact_labels(labels, fracture);
  return split_from.size();
}

}  // namespace sherd
