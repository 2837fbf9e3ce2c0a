// SPDX-License-Identifier: MIT
// A Simple Temporal Network over points on one axis: difference constraints
// `x_to - x_from <= c` (or `< c`), kept closed as a dense all-pairs matrix.
#pragma once

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/bound.h"

namespace araplus {

namespace detail {
/// Memory for Stn matrices: blocks of 2 MiB and more are 2 MiB aligned and
/// advised for transparent huge pages (Linux `madvise`), so that walking a column
/// (one row apart per entry) does not miss the TLB on every entry. Throws
/// std::bad_alloc when out of memory.
void* matrix_allocate(std::size_t bytes);
void matrix_free(void* p) noexcept;
template <class T>
struct MatrixAllocator {
  using value_type = T;
  MatrixAllocator() = default;
  template <class U>
  MatrixAllocator(const MatrixAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(matrix_allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { matrix_free(p); }
  template <class U>
  bool operator==(const MatrixAllocator<U>&) const {
    return true;
  }
};
}  // namespace detail

/// A point of one Stn. Created only by the Stn (`add_point`, `point`).
class PointId {
 public:
  constexpr std::uint32_t index() const { return index_; }
  friend constexpr bool operator==(PointId, PointId) = default;

 private:
  friend class Stn;
  friend class SparseScene;  // builds the edges of scenes too large for an Stn
  constexpr explicit PointId(std::uint32_t index) : index_(index) {}
  std::uint32_t index_;
};

/// A difference constraint `x_to - x_from` within `bound`, tagged with the id of
/// the user constraint it comes from (`Stn::kInternal` for the network's own).
struct Edge {
  PointId from;
  PointId to;
  Bound bound;
  std::uint32_t tag;
};

/// The outcome of adding constraints: accepted, or rejected with the tags of the
/// edges on a negative cycle (internal edges left out, sorted, each once).
class Status {
 public:
  Status() = default;
  static Status inconsistent(std::vector<std::uint32_t> conflict) {
    Status s;
    s.ok_ = false;
    s.conflict_ = std::move(conflict);
    return s;
  }
  explicit operator bool() const { return ok_; }
  const std::vector<std::uint32_t>& conflict() const { return conflict_; }

 private:
  bool ok_ = true;
  std::vector<std::uint32_t> conflict_;
};

/// A consistent STN with its minimal (closed) distance matrix.
///
/// Point 0 is the origin. `distance(p, q)` is the tightest bound on `x_q - x_p`
/// implied by the edges. Every operation that fails leaves the network exactly as
/// it was; the network is always consistent. Copies are deep and cost O(N^2).
///
/// Undo: `add` logs each matrix entry it lowers (position and old value), so a
/// rejection or `undo()` costs what the addition changed. `add_batch` closes into
/// a second matrix and keeps the old one for the undo (a swap, no copy).
///
/// Exactness and range: bounds are exact integers. Every edge added is counted in
/// a running total of magnitudes; an edge that would take the total past 2^60 is
/// refused with RangeError. Every matrix entry is a simple-path sum, so no entry
/// exceeds the total and no sum of three entries can overflow: the closure loops
/// add without checks.
class Stn {
 public:
  /// Edges tagged so belong to the caller's model itself (an interval's positive
  /// length) and are never reported in a conflict.
  static constexpr std::uint32_t kInternal = 0xffffffffu;

  /// The network of the origin alone.
  Stn();
  /// Deep copy of the network and of a pending undo (scratch space is not copied).
  Stn(const Stn& other);
  Stn& operator=(const Stn& other);
  Stn(Stn&&) noexcept = default;
  Stn& operator=(Stn&&) noexcept = default;

  /// Makes room for `points` points in all, so that adding up to that many does
  /// not regrow the matrix (each growth allocates and fills a new one). Changes
  /// no distance; discards a pending undo when it grows. O(points^2) memory.
  void reserve(std::size_t points);

  PointId origin() const { return PointId(0); }
  /// A new point, unconstrained. Amortised O(N).
  PointId add_point();
  std::size_t size() const { return size_; }
  /// The point with this index. Precondition: `index < size()`.
  PointId point(std::size_t index) const {
    assert(index < size_);
    return PointId(static_cast<std::uint32_t>(index));
  }

  /// Adds the edges one after the other, each propagated incrementally in O(N^2):
  /// an edge is first tested against the matrix for a negative cycle. All or
  /// nothing: on a conflict the network is unchanged and the Status names the
  /// tags of the cycle.
  Status add(std::span<const Edge> edges);
  /// Adds the edges and recloses the whole matrix; for large batches. All or
  /// nothing, like `add`, with identical results. The closure is either the dense
  /// kernel (`close_matrix`, O(N^3)) or, for sparse graphs, Johnson's method on the
  /// edge list (`close_sparse`, O(N E log N)), chosen by `prefer_sparse_closure`
  /// (sparse.h) from the number of points and of finite edges.
  Status add_batch(std::span<const Edge> edges);
  /// Reverts the last `add` or `add_batch`, when it succeeded and nothing else was
  /// tried since (a failed addition has nothing to revert, and discards the earlier
  /// undo). Lets a caller make one change across several Stns atomic.
  void undo();
  /// Removes every edge with this tag and recloses from scratch (O(N^3)).
  void remove(std::uint32_t tag);

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const {
    return Bound::from_raw(matrix_[from.index() * stride_ + to.index()]);
  }
  /// The admissible values of `x_p` (relative to the origin).
  Range range(PointId p) const {
    return Range::from_bounds(distance(p, origin()), distance(origin(), p));
  }
  std::span<const Edge> edges() const { return edges_; }

  /// The tags of a negative cycle among `edges` (any points below `points`), or
  /// nothing when they are consistent. Bellman-Ford on the edges themselves, with
  /// path weights (sum, strict edges) ordered lexicographically, so that a
  /// zero-sum cycle through a strict edge counts as negative. O(points * edges).
  static std::vector<std::uint32_t> negative_cycle(std::span<const Edge> edges, std::size_t points);

  /// Shrinks `conflict`, the tags of an inconsistent set of edges, to an
  /// irreducible one: without any one of its tags the rest is consistent.
  /// `axes[b]` holds the edges of axis b (all over the same `points`); an edge
  /// tagged kInternal always stays, and a trial set is inconsistent when a
  /// negative cycle closes on any axis (a constraint's other axes can make a
  /// subset inconsistent too). Sets `axis` to the axis of the final cycle.
  /// Deletion filter: O(|conflict|) runs of `negative_cycle` per axis.
  static std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                                std::span<const std::vector<Edge>> axes,
                                                std::size_t points, int& axis);

 private:
  std::int64_t& at(std::size_t i, std::size_t j) { return matrix_[i * stride_ + j]; }
  void grow(std::size_t capacity);
  void count_magnitudes(std::span<const Edge> edges);
  // Relaxes the matrix through one edge, logging what it lowers; false (nothing
  // changed) on a negative cycle.
  bool propagate(const Edge& e);
  bool close();  // Floyd-Warshall; false on a negative cycle
  Status reject(std::span<const Edge> added);
  void clear_undo();

  std::size_t size_ = 0;
  std::size_t stride_ = 0;
  using Matrix = std::vector<std::int64_t, detail::MatrixAllocator<std::int64_t>>;
  Matrix matrix_;  // raw bounds, row-major, `stride_` wide
  std::vector<Edge> edges_;
  std::uint64_t magnitude_ = 0;  // sum of |raw| over finite edges

  // Undo of the last change: a log of the entries lowered (in order; undone in
  // reverse), or the whole old matrix in `spare_`.
  struct Change {
    std::size_t position;  // i * stride_ + j
    std::int64_t old;
  };
  enum class Undo { none, log, matrix } undo_ = Undo::none;
  std::size_t undo_edges_ = 0;  // edges_.size() before the change
  std::uint64_t undo_magnitude_ = 0;
  std::vector<Change> log_;
  Matrix spare_;  // the other matrix of add_batch (stride_^2 when in use)
};

}  // namespace araplus
