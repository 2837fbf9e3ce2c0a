// SPDX-License-Identifier: MIT
// Shortest paths on the constraint graph itself, for sparse networks: Johnson's
// all-pairs closure (the sparse alternative to the dense kernel of closure.h), the
// bounds of every point against the origin in memory linear in the edges, and
// `SparseScene`, the check of a whole problem too large for dense matrices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/closure.h"
#include "araplus/network.h"
#include "araplus/problem.h"
#include "araplus/stn.h"

namespace araplus {

/// The all-pairs closure of `edges` and `more` (points below `n`) by Johnson's
/// method: potentials from one Bellman-Ford (SPFA) with negative-cycle detection,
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
/// Precondition: the edges obey the magnitude invariant of Stn. Returns false on
/// a negative cycle (a zero-sum cycle with a strict edge counts), `out` then
/// unspecified. Cost O(V E) for the potentials at worst (about E on the networks
/// of issue 5), plus O(n (E + n) log n); memory O(E + n) besides `out`. The sources
/// are shared among `opt.threads` threads (0: both cores from n >= 256).
bool close_sparse(std::span<const Edge> edges, std::span<const Edge> more, std::size_t n,
                  std::int64_t* out, std::size_t stride, ClosureOptions opt = {});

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

/// The bounds against the origin of the points below `n`: SPFA potentials with
/// negative-cycle detection over the whole graph (so `consistent` is the
/// consistency of every edge, reachable from the origin or not), then one
/// Dijkstra forward and one on the reversed graph. Identical to
/// `Stn::distance(p, origin)` and `Stn::distance(origin, p)` of a Stn holding the
/// same edges. Memory O(n + E).
OriginBounds origin_bounds(std::span<const Edge> edges, std::size_t n);

/// Which path `ara check` takes: above this many objects, `SparseScene` (dense
/// matrices of (2n + 1)^2 words per axis, 3.2 GB per axis at 10,000 objects, are
/// not built); at or below it, a Network.
inline constexpr std::size_t kSparseObjects = 2000;
/// True when a check of `objects` objects, asking only for consistency, conflicts
/// and bounds against the origin, goes to `SparseScene` (more than kSparseObjects).
/// Rigidity, pairwise distances, placement and recovery need the dense closure.
inline bool use_sparse_check(std::size_t objects) { return objects > kSparseObjects; }

/// A problem checked on the sparse path: the edges of every axis, exactly as a
/// Network would translate them, and from them, without any N^2 matrix, the
/// answers of `Network::add_all` on a fresh network: consistency, the same
/// irreducible conflict (the same ids, the same axis), and every endpoint's range.
/// Memory linear in the number of constraints.
class SparseScene {
 public:
  /// Translates and checks `p` (with grid semantics `grid`, as `Network`).
  /// Throws what `p.network(grid).add_all(p.constraints)` would throw, with the
  /// same message: InvalidConstraint for a malformed constraint, RangeError when
  /// an axis's bounds sum past the exact range. Cost: one SPFA and two Dijkstras
  /// per axis when consistent; a conflict costs what the Network's does (Bellman-
  /// Ford over the edges, O(N E) per trial of the deletion filter).
  explicit SparseScene(const Problem& p, Fixed grid = Fixed());

  explicit operator bool() const { return static_cast<bool>(result_); }
  /// The ids (constraint `i` of the problem has id `i`) and, when inconsistent,
  /// the conflict and its axis, equal to those of `Network::add_all`.
  const AddResult& result() const { return result_; }
  int dimensions() const { return dimensions_; }
  std::size_t object_count() const { return objects_; }
  /// The admissible values of one endpoint, as `Network::range`. Precondition:
  /// consistent, `o` below `object_count()`, `axis` below `dimensions()`.
  Range range(ObjectId o, int axis, Side s) const {
    return bounds_[axis].range(2 * o.index() + (s == Side::start ? 1 : 2));
  }
  /// The difference edges of one axis: each object's positive length first
  /// (tagged Stn::kInternal), then the constraints' in order, tagged by index.
  std::span<const Edge> edges(int axis) const { return edges_[axis]; }

 private:
  int dimensions_;
  std::size_t objects_;
  std::array<std::vector<Edge>, kMaxDimensions> edges_;
  std::array<OriginBounds, kMaxDimensions> bounds_;
  AddResult result_;
};

}  // namespace araplus
