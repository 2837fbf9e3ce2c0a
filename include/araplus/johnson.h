// SPDX-License-Identifier: MIT
// Shortest paths on the constraint graph itself, for sparse networks: Johnson's
// all-pairs closure (the sparse alternative to the dense kernel of closure.h), and
// the bounds of every point against the origin in memory linear in the edges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/closure.h"
#include "araplus/edges.h"

namespace araplus {

/// The all-pairs closure of `edges` and `more` (points below `n`) by Johnson's
/// method: potentials from one label-correcting pass with negative-cycle detection,
/// then one Dijkstra per source on the reduced weights, written to the `n x n`
/// matrix at `out` (row `i` at `out + i * stride`) as raw bounds, with the
/// diagonal `Bound::zero()`. Only entries with `i, j < n` are written.
///
/// Exact, and identical entry for entry to `close_matrix` of the same edges: path
/// weights are the pairs (sum of values, number of strict edges), ordered
/// lexicographically with more strict edges lighter; with that order the weights
/// form an ordered group, so potentials make every reduced weight non-negative
/// and Dijkstra is exact. The least pair over the paths is the tightest bound
/// (its sum; strict when it has a strict edge). Sums are formed in 128 bits.
///
/// Precondition: the edges pass the magnitude guard (edges.h). Returns false on
/// a negative cycle (a zero-sum cycle with a strict edge counts), `out` then
/// unspecified. Cost O(V E) for the potentials at worst (about E on the networks
/// of issue 5), plus O(n (E + n) log n); memory O(E + n) besides `out`. The sources
/// are shared among the threads of `kernel_threads` (closure.h).
bool close_sparse(std::span<const Edge> edges, std::span<const Edge> more, std::size_t n,
                  std::int64_t* out, std::size_t stride, ClosureOptions opt = {});

/// True when `edges` (points below `n`) have no negative cycle: the potentials of
/// `close_sparse` alone (src/potentials.h): O(V E) at worst, one pass on a
/// chain or tree of constraints; memory O(n + E).
bool edges_consistent(std::span<const Edge> edges, std::size_t n);

/// The rule `Stn::add_batch` uses to choose between the dense kernel and
/// `close_sparse`, from the number of points `n` and of finite edges `e` (old and
/// new): sparse when `n >= 96` and `25 (e + n) log2(n) < n^2`. It compares the
/// two costs measured on this project's 2-core machine (bench/RESULTS.md): the
/// dense kernel about n^3 / 15e9 s, Johnson about n (e + n) log2(n) / 6e8 s. On
/// the family (e about 5.3 n per axis) it picks Johnson from about 2,000
/// points (1,000 objects) on.
bool prefer_sparse_closure(std::size_t n, std::size_t e);

/// The tightest bounds of every point against the origin (point 0), from the
/// edges alone: `up[p]` bounds `x_p - x_0`, `down[p]` bounds `x_0 - x_p`.
struct OriginBounds {
  bool consistent = true;  ///< false: a negative cycle, and `up`, `down` are empty
  std::vector<Bound> up;
  std::vector<Bound> down;
  /// The admissible values of `x_p`, as `Stn::range`. Precondition: consistent.
  Range range(std::size_t p) const { return Range::from_bounds(down[p], up[p]); }
};

/// The bounds against the origin of the points below `n`: potentials with
/// negative-cycle detection over the whole graph (so `consistent` is the
/// consistency of every edge, reachable from the origin or not), then one
/// Dijkstra forward and one on the reversed graph. Identical to
/// `Stn::distance(p, origin)` and `Stn::distance(origin, p)` of a Stn holding the
/// same edges. Memory O(n + E).
OriginBounds origin_bounds(std::span<const Edge> edges, std::size_t n);
/// The same with potentials `h` of `edges` already known (`h[v] <= h[u] + w` for
/// every edge, packed PathWeights, as IncrementalPotentials keeps them): the two
/// Dijkstras alone. Precondition: `h` has `n` entries and is feasible.
OriginBounds origin_bounds(std::span<const Edge> edges, std::size_t n, std::span<const Wide> h);

}  // namespace araplus
