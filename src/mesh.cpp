#include "sherd/mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace sherd {
namespace {

/// Items 0..count−1 sorted into `rows` rows, ascending in each: item i goes
/// into every row r that rows_of(i, into) passes to into(r) (rows past the
/// last are left out). A counting sort in consecutive runs of items, each
/// run counted and then scattered on a thread of its own, run p's items
/// after those of the runs before it in every row: the rows come out as one
/// pass over all items gives them. Rows are asked for 16 items ahead, so
/// that their cache misses overlap (the triangle order reads a shuffled
/// file's triangles: 0.15–0.19 s for a 3.94M-vertex scan on one thread,
/// 0.10–0.13 s in two runs).
template <class RowsOf>
Csr sort_into_rows(std::size_t count, std::size_t rows, RowsOf&& rows_of) {
  constexpr std::size_t ahead = 16;
  const auto threads = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  const std::size_t parts = std::clamp<std::size_t>(count / (1 << 18), 1, std::min<std::size_t>(threads, 4));
  const auto run_start = [&](std::size_t p) { return count * p / parts; };
  // Per run and row: the run's items counted, then where its next one
  // goes. Run 0 keeps these in the offsets' own array; once all are
  // scattered, the last run's cursors are where each next row starts,
  // which is the offsets one place on. So besides the offsets the sort
  // needs one array per run after the first.
  Csr csr;
  csr.offsets.assign(rows + 1, 0);
  // Allocated here, not on the threads: a worker's block stayed in its
  // malloc arena after the sort (peak +16 MiB at 3.94M vertices).
  std::vector<std::vector<std::uint32_t>> counts(parts - 1, std::vector<std::uint32_t>(rows, 0));
  const auto cursor_of = [&](std::size_t p) { return p == 0 ? csr.offsets.data() : counts[p - 1].data(); };
  const auto for_each_in_run = [&](std::size_t p, auto&& visit) {
    std::uint32_t* const at = cursor_of(p);
    const std::size_t end = run_start(p + 1);
    for (std::size_t i = run_start(p); i < end; ++i) {
      if (i + ahead < end)
        rows_of(i + ahead, [&](std::size_t r) {
          if (r < rows) __builtin_prefetch(at + r, 1);
        });
      rows_of(i, [&](std::size_t r) {
        if (r < rows) visit(at[r], i);
      });
    }
  };
  tbb::parallel_for(std::size_t{0}, parts, [&](std::size_t p) {
    for_each_in_run(p, [](std::uint32_t& counted, std::size_t) { ++counted; });
  });
  // Counts to where each run's first item goes in the row.
  std::uint32_t total = 0;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t p = 0; p < parts; ++p) total += std::exchange(cursor_of(p)[r], total);
  csr.items.resize(total);
  tbb::parallel_for(std::size_t{0}, parts, [&](std::size_t p) {
    for_each_in_run(
        p, [&](std::uint32_t& next, std::size_t i) { csr.items[next++] = static_cast<std::uint32_t>(i); });
  });
  // The last run's cursors are the ends of the rows.
  if (parts == 1) {
    std::copy_backward(csr.offsets.begin(), csr.offsets.end() - 1, csr.offsets.end());
  } else {
    const std::vector<std::uint32_t>& ends = counts.back();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 16384), [&](const auto& range) {
      std::copy(ends.begin() + range.begin(), ends.begin() + range.end(),
                csr.offsets.begin() + range.begin() + 1);
    });
  }
  csr.offsets[0] = 0;
  return csr;
}

}  // namespace

Csr vertex_neighbours(const Mesh& mesh, std::vector<std::uint8_t>* boundary_edge) {
  return vertex_neighbours(mesh, vertex_triangles(mesh), boundary_edge);
}

Csr vertex_neighbours(const Mesh& mesh, const Csr& triangles_of_vertex, std::vector<std::uint8_t>* boundary_edge,
                      std::vector<std::uint32_t>* across) {
  const std::size_t n = mesh.vertex_count();
  // Row v's distinct neighbours are written at twice v's offset among the
  // triangle rows (room for the other two corners of each of v's
  // triangles), in parallel, then compacted, all in flat arrays. A simple
  // row is sorted as keys in a small buffer (below); any other is sorted
  // and deduplicated in place. (The raw rows are scratch, written before
  // they are read: left uninitialised, not zeroed first.)
  const std::vector<std::uint32_t>& count = triangles_of_vertex.offsets;
  const auto raw = std::make_unique_for_overwrite<std::uint32_t[]>(2 * std::size_t{count[n]});
  std::vector<std::uint32_t> unique_count(n, 0);
  const auto raw_boundary = std::make_unique_for_overwrite<std::uint8_t[]>(boundary_edge ? 2 * std::size_t{count[n]} : 0);
  if (across) across->resize(3 * mesh.triangle_count());  // every entry written below
  // Edge k of t from its first corner's whole row: for rows with a
  // triangle that has a corner twice, or with very many triangles.
  const auto across_edge = [&](std::uint32_t t, int k, std::span<const std::uint32_t> row) {
    const std::uint32_t b = mesh.triangles[t][(k + 1) % 3];
    std::uint32_t other = no_triangle;
    int sharing = 0;
    for (const std::uint32_t x : row) {
      const Triangle& c = mesh.triangles[x];
      int hits = (c[0] == b) + (c[1] == b) + (c[2] == b);
      hits = x == t ? 0 : hits;
      sharing += hits;
      other = hits ? x : other;
    }
    (*across)[3 * t + k] = sharing <= 1 ? other : several_triangles;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    // A simple row (each triangle has v once, at most `most` of them) is
    // sorted as keys: the neighbour above, the triangle's place in the row
    // and whether the edge leaves v towards it (the triangle's edge from
    // corner k, k the corner at v) below. A neighbour's run of keys holds
    // the triangles that share the edge to it.
    constexpr std::size_t most = 32;
    std::uint64_t key[2 * most];
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      std::uint32_t* const first = raw.get() + 2 * std::size_t{count[v]};
      std::uint8_t* const flag = boundary_edge ? raw_boundary.get() + 2 * std::size_t{count[v]} : nullptr;
      const auto around = triangles_of_vertex[v];
      const std::size_t m = around.size();
      bool simple = m <= most;
      std::uint8_t corner[most];
      for (std::size_t i = 0; simple && i < m; ++i) {
        const Triangle& t = mesh.triangles[around[i]];
        simple = i == 0 || around[i] != around[i - 1];  // a triangle with v twice is listed twice
        const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        corner[i] = static_cast<std::uint8_t>(k);
        key[2 * i] = std::uint64_t{t[(k + 1) % 3]} << 32 | i << 1 | 1;  // the edge from v
        key[2 * i + 1] = std::uint64_t{t[(k + 2) % 3]} << 32 | i << 1;
      }
      std::uint32_t kept = 0;
      if (simple) {
        std::sort(key, key + 2 * m);
        for (std::size_t r = 0; r < 2 * m;) {
          const std::uint32_t u = static_cast<std::uint32_t>(key[r] >> 32);
          std::size_t end = r + 1;
          while (end < 2 * m && key[end] >> 32 == u) ++end;
          // After sorting, a neighbour listed once shares a single triangle
          // with v: the edge is on an open boundary.
          if (flag) flag[kept] = end - r == 1;
          first[kept++] = u;
          if (across)
            for (std::size_t e = r; e < end; ++e) {
              if (!(key[e] & 1)) continue;
              // Triangle i's edge to u; the others in the run share it.
              const auto place = [&](std::size_t f) { return static_cast<std::uint32_t>(key[f]) >> 1; };
              const std::uint32_t i = place(e);
              std::size_t others = 0, other = e;
              for (std::size_t f = r; f < end; ++f)
                if (place(f) != i) ++others, other = f;
              (*across)[3 * std::size_t{around[i]} + corner[i]] =
                  others == 0 ? no_triangle : others == 1 ? around[place(other)] : several_triangles;
            }
          r = end;
        }
      } else {
        std::uint32_t* last = first;
        for (std::size_t i = 0; i < m; ++i) {
          if (i > 0 && around[i] == around[i - 1]) continue;  // a corner repeated: all its corners below
          const Triangle& t = mesh.triangles[around[i]];
          for (int k = 0; k < 3; ++k)
            if (t[k] == v) {
              *last++ = t[(k + 1) % 3], *last++ = t[(k + 2) % 3];
              if (across) across_edge(around[i], k, around);
            }
        }
        std::sort(first, last);
        for (auto* it = first; it != last;) {
          auto* run = it;
          while (run != last && *run == *it) ++run;
          if (flag) flag[kept] = run - it == 1;
          first[kept++] = *it;
          it = run;
        }
      }
      unique_count[v] = kept;
    }
  });
  Csr csr;
  csr.offsets.resize(n + 1);
  csr.offsets[0] = 0;
  for (std::size_t v = 0; v < n; ++v) csr.offsets[v + 1] = csr.offsets[v] + unique_count[v];
  csr.items.resize(csr.offsets[n]);
  if (boundary_edge) boundary_edge->resize(csr.items.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      std::copy_n(raw.get() + 2 * std::size_t{count[v]}, unique_count[v], csr.items.data() + csr.offsets[v]);
      if (boundary_edge)
        std::copy_n(raw_boundary.get() + 2 * std::size_t{count[v]}, unique_count[v],
                    boundary_edge->data() + csr.offsets[v]);
    }
  });
  return csr;
}

Csr vertex_triangles(const Mesh& mesh) {
  return sort_into_rows(mesh.triangle_count(), mesh.vertex_count(), [&](std::size_t t, auto&& into) {
    for (std::uint32_t c : mesh.triangles[t]) into(c);
  });
}

template <class Id>
Csr group_into_rows(std::span<const Id> row_of, std::size_t rows) {
  // −1 wraps round, past every row, and is left out.
  return sort_into_rows(row_of.size(), rows,
                        [&](std::size_t i, auto&& into) { into(static_cast<std::size_t>(row_of[i])); });
}

template Csr group_into_rows(std::span<const std::int32_t>, std::size_t);
template Csr group_into_rows(std::span<const std::uint32_t>, std::size_t);

double mean_edge_length(const Mesh& mesh, const Csr& neighbours) {
  struct Sum {
    double length = 0;
    std::size_t edges = 0;
  };
  const Sum total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, neighbours.rows(), 4096), Sum{},
      [&](const auto& range, Sum sum) {
        for (std::size_t v = range.begin(); v != range.end(); ++v)
          for (std::uint32_t u : neighbours[v])
            if (u > v) {
              sum.length += (mesh.positions[u] - mesh.positions[v]).norm();
              ++sum.edges;
            }
        return sum;
      },
      [](Sum a, Sum b) { return Sum{a.length + b.length, a.edges + b.edges}; });
  return total.edges ? total.length / static_cast<double>(total.edges) : 0.0;
}

}  // namespace sherd
