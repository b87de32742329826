// Disjoint sets that threads join at once, for the stages that split a mesh
// into connected parts (pieces, cell clusters, orientation pieces) in
// parallel instead of by a search on one thread.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace sherd {

/// Disjoint sets of 0..n−1, joined lock-free from any number of threads.
/// A union links the larger root under the smaller, so once the unions are
/// done every root is the smallest element of its set, whatever their
/// order: the sets and their numbering do not depend on the threads.
class ConcurrentSets {
 public:
  explicit ConcurrentSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }

  /// The root of v's tree (other threads may be linking meanwhile).
  std::uint32_t root(std::uint32_t v) {
    for (;;) {
      const std::uint32_t up = std::atomic_ref(parent_[v]).load(std::memory_order_relaxed);
      if (up == v) return v;
      v = up;
    }
  }

  /// Joins the sets of a and b.
  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = root(a), b = root(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      std::uint32_t expected = a;
      if (std::atomic_ref(parent_[a]).compare_exchange_weak(expected, b, std::memory_order_relaxed)) return;
    }
  }

  /// After the unions: id[v], for every v with counted(v), is the number of
  /// its set, the sets numbered in the order of their smallest element
  /// (a scan, then the members in parallel); others keep id[v] = `none`.
  /// With `smallest`, also each set's smallest element, by number.
  /// Returns the number of sets.
  template <class Id, class Counted>
  Id number(std::vector<Id>& id, Id none, Counted&& counted, std::vector<std::uint32_t>* smallest = nullptr) {
    const std::size_t n = parent_.size();
    id.assign(n, none);
    Id count = 0;
    for (std::uint32_t v = 0; v < n; ++v)
      if (parent_[v] == v && counted(v)) {
        id[v] = count++;
        if (smallest) smallest->push_back(v);
      }
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(n), 16384), [&](const auto& range) {
      for (std::uint32_t v = range.begin(); v != range.end(); ++v)
        if (parent_[v] != v && counted(v)) id[v] = id[root(v)];
    });
    return count;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace sherd
