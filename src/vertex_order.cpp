#include "sherd/vertex_order.h"

#include "sherd/errors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <string>

namespace sherd {
namespace {

/// How many elements ahead the loops that gather or scatter through an
/// input's order ask for the memory they will touch (__builtin_prefetch):
/// in a shuffled file every such access is a cache miss, and a loop that
/// waits for each in turn spends most of its time waiting.
constexpr std::size_t ahead = 16;

/// Spreads the low 21 bits of x so that two zero bits follow each (only 13
/// are used, see spatial_order).
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Sorts `keys` by their bits from `low` up (a least-significant-digit
/// radix sort, four passes of 10 bits): stable, so keys that agree there
/// keep their order. 3.94M keys of this layout (random 39-bit codes):
/// 0.21 s, against 0.62 s for tbb::parallel_sort and 0.57 s for std::sort
/// (on the shared machine at a load of 4, about one core each).
void radix_sort(std::vector<std::uint64_t>& keys, int low) {
  constexpr int digit = 10, passes = 4;
  constexpr std::uint64_t mask = (1u << digit) - 1;
  const auto scratch = std::make_unique_for_overwrite<std::uint64_t[]>(keys.size());  // written before read
  std::uint64_t* from = keys.data();
  std::uint64_t* to = scratch.get();
  for (int pass = 0; pass < passes; ++pass) {
    const int shift = low + pass * digit;
    std::array<std::size_t, (1u << digit) + 1> start{};
    for (std::size_t i = 0; i < keys.size(); ++i) ++start[((from[i] >> shift) & mask) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (std::size_t i = 0; i < keys.size(); ++i) to[start[(from[i] >> shift) & mask]++] = from[i];
    std::swap(from, to);
  }
  static_assert(passes % 2 == 0, "the last pass writes into keys");
}

}  // namespace

VertexOrder spatial_order(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  Vec3 low = Vec3::Constant(std::numeric_limits<float>::max()), high = -low;
  for (const Vec3& p : mesh.positions) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const float extent = std::max((high - low).maxCoeff(), std::numeric_limits<float>::min());
  // One 64-bit key per vertex: a 39-bit Morton code (8192 cells per axis,
  // plenty for locality) above the 25-bit input index, so a plain integer
  // sort orders by cell, then by index.
  constexpr int index_bits = 25;
  constexpr std::uint64_t index_mask = (std::uint64_t{1} << index_bits) - 1;
  if (n >= (std::size_t{1} << index_bits))
    throw InvalidInput(std::to_string(n) + " vertices, more than the " + std::to_string((1 << index_bits) - 1) +
                       " sherd analyses in one mesh");
  const float scale = static_cast<float>((1 << 13) - 1) / extent;
  std::vector<std::uint64_t> keys(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const Vec3 q = (mesh.positions[v] - low) * scale;
      const auto cell = [](float c) { return static_cast<std::uint64_t>(std::max(0.0f, c)); };
      const std::uint64_t morton = spread(cell(q.x())) | spread(cell(q.y())) << 1 | spread(cell(q.z())) << 2;
      keys[v] = morton << index_bits | v;
    }
  });
  // By Morton code; within a cell the keys are in index order already.
  static_assert(index_bits + 4 * 10 >= 64, "the radix sort's passes cover the Morton code");
  radix_sort(keys, index_bits);
  VertexOrder order;
  for (std::size_t i = 1; i < n;) {
    if (keys[i] >> index_bits != keys[i - 1] >> index_bits) {
      ++i;
      continue;
    }
    const std::size_t first = i - 1;
    while (i < n && keys[i] >> index_bits == keys[first] >> index_bits) ++i;
    order.shared_cells.push_back({static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(i)});
  }
  order.input_vertex.resize(n);
  std::vector<std::uint32_t> internal(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (i + ahead < range.end()) __builtin_prefetch(&internal[keys[i + ahead] & index_mask], 1);
      order.input_vertex[i] = static_cast<std::uint32_t>(keys[i] & index_mask);
      internal[order.input_vertex[i]] = static_cast<std::uint32_t>(i);
    }
  });
  keys = {};
  // Triangles by their smallest internal corner, in input order among those
  // with the same one.
  std::vector<std::uint32_t> smallest(mesh.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangle_count(), 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      if (t + ahead < range.end())
        for (const std::uint32_t c : mesh.triangles[t + ahead]) __builtin_prefetch(&internal[c]);
      const Triangle& tri = mesh.triangles[t];
      smallest[t] = std::min({internal[tri[0]], internal[tri[1]], internal[tri[2]]});
    }
  });
  order.input_triangle = group_into_rows(std::span<const std::uint32_t>(smallest), n).items;
  return order;
}

Mesh reorder(const Mesh& mesh, const VertexOrder& order) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> internal(n);
  Mesh out;
  out.origin = mesh.origin;
  out.positions.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (i + ahead < range.end()) {
        __builtin_prefetch(&internal[order.input_vertex[i + ahead]], 1);
        __builtin_prefetch(&mesh.positions[order.input_vertex[i + ahead]]);
      }
      internal[order.input_vertex[i]] = static_cast<std::uint32_t>(i);
      out.positions[i] = mesh.positions[order.input_vertex[i]];
    }
  });
  out.triangles.resize(mesh.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.triangles.size(), 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      // Two steps ahead: the triangle, then (once it has arrived) its corners.
      if (t + 2 * ahead < range.end()) __builtin_prefetch(&mesh.triangles[order.input_triangle[t + 2 * ahead]]);
      if (t + ahead < range.end())
        for (const std::uint32_t c : mesh.triangles[order.input_triangle[t + ahead]]) __builtin_prefetch(&internal[c]);
      const Triangle& tri = mesh.triangles[order.input_triangle[t]];
      out.triangles[t] = {internal[tri[0]], internal[tri[1]], internal[tri[2]]};
    }
  });
  return out;
}

template <class T>
std::vector<T> to_input_order(const std::vector<T>& internal, const std::vector<std::uint32_t>& input) {
  std::vector<T> out(internal.size());
  // A scatter through the input's order: in a shuffled file every write is
  // a cache miss, so each is asked for ahead (one thread alone: 0.15 s of a
  // 3.94M-vertex run, for the five arrays and the triangles' faces).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, internal.size(), 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (i + ahead < range.end()) __builtin_prefetch(&out[input[i + ahead]], 1);
      out[input[i]] = internal[i];
    }
  });
  return out;
}

template std::vector<std::int32_t> to_input_order(const std::vector<std::int32_t>&,
                                                  const std::vector<std::uint32_t>&);
template std::vector<std::uint8_t> to_input_order(const std::vector<std::uint8_t>&,
                                                  const std::vector<std::uint32_t>&);
template std::vector<float> to_input_order(const std::vector<float>&, const std::vector<std::uint32_t>&);

}  // namespace sherd
