// SPDX-License-Identifier: MIT
// A Simple Temporal Network over points on one axis: difference constraints
// `x_to - x_from <= c` (or `< c`), kept closed as a dense all-pairs matrix.
#pragma once

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/bound.h"
#include "araplus/edges.h"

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

/// A consistent STN with its minimal (closed) distance matrix, backtrackable.
///
/// Point 0 is the origin. `distance(p, q)` is the tightest bound on `x_q - x_p`
/// implied by the edges. Every operation that fails leaves the network exactly as
/// it was; the network is always consistent. Copies are deep (the matrix, the
/// trail and its levels) and cost O(N^2) per matrix held.
///
/// Backtracking: every change is recorded on a trail, in order: each matrix entry
/// `add` lowers (position and old value), or each row it lowers in many places
/// (kept whole, which is cheaper than entry by entry), each matrix a batch closure replaced
/// (kept whole, so the batch costs no copy), each point added; and, apart, each
/// change of the magnitude guard and the length of the edge list. `push_level()`
/// marks the trail; `pop_level()` replays it back to the mark in reverse, which
/// restores every distance, the edge list, the points and the magnitude exactly
/// as at the matching push, in O(changes since the push); `commit_level()` keeps
/// the changes and drops the mark. Levels nest to any depth. With no level open
/// the trail is emptied after each addition, so a network that never pushes
/// keeps no history. A rejected addition rewinds to where it started itself;
/// with no level open, the last edge of an `add` records nothing (its cycle test
/// comes before any change, and nothing after it can fail).
///
/// Exactness and range: bounds are exact integers. The edges pass a
/// MagnitudeGuard (edges.h: each (from, to) pair counted once with its tightest
/// finite edge, at most 2^60 in all); an edge that would pass it is refused with
/// ExactRangeError naming its tag. The table of pairs is built only once the
/// plain sum of the edges' magnitudes would pass the range (TrailedMagnitudeGuard),
/// with the same verdicts. Every matrix entry is a simple-path sum, so
/// no entry exceeds the total and no sum of three entries can overflow: the
/// closure loops add without checks.
class Stn {
 public:
  /// The tag of the network's own edges (edges.h).
  static constexpr std::uint32_t kInternal = araplus::kInternal;

  /// The network of the origin alone.
  Stn();
  /// The network of `points` unconstrained points, the origin among them (so
  /// at least one), with room for exactly that many: the distances of `Stn()`,
  /// `reserve` and `points - 1` calls of `add_point`, in one allocation.
  explicit Stn(std::size_t points);
  /// Deep copy, levels and trail included (scratch space is not copied).
  Stn(const Stn& other);
  Stn& operator=(const Stn& other);
  Stn(Stn&&) noexcept = default;
  Stn& operator=(Stn&&) noexcept = default;

  /// Makes room for `points` points in all, so that adding up to that many does
  /// not regrow the matrix (each growth allocates and fills a new one). Changes
  /// no distance. O(points^2) memory.
  void reserve(std::size_t points);

  PointId origin() const { return PointId::at(0); }
  /// A new point, unconstrained (recorded on the trail). Amortised O(N).
  PointId add_point();
  std::size_t size() const { return size_; }
  /// The point with this index. Precondition: `index < size()`.
  PointId point(std::size_t index) const {
    assert(index < size_);
    return PointId::at(static_cast<std::uint32_t>(index));
  }

  /// Adds the edges one after the other, each propagated incrementally in O(N^2):
  /// an edge is first tested against the matrix for a negative cycle. All or
  /// nothing: on a conflict the network is unchanged and the Status names the
  /// tags of the cycle. Two or more edges, at least a quarter as many as points,
  /// that all start or end at the origin (pinning points) cost O(N) each and one
  /// O(N^2) pass instead, with the same results: a path through one of them
  /// passes the origin.
  Status add(std::span<const Edge> edges);
  /// Adds the edges and recloses the whole matrix; for large batches. All or
  /// nothing, like `add`, with identical results. The closure is either the dense
  /// kernel (`close_matrix`, O(N^3)) or, for sparse graphs, Johnson's method on the
  /// edge list (`close_sparse`, O(N E log N)), chosen by `prefer_sparse_closure`
  /// (johnson.h) from the number of points and of finite edges.
  Status add_batch(std::span<const Edge> edges);
  /// The rule of a caller that adds `edges` new edges at once to a network of
  /// `points` points: one batch closure pays from as many edges as points on
  /// (Network::add_all, and the sparse path, which must give the same conflicts).
  static bool batch_pays(std::size_t edges, std::size_t points) { return edges >= points; }
  /// Removes every edge with this tag and recloses from scratch (O(N^3)).
  /// Throws ExactRangeError, changing nothing, when the edges left pass the
  /// exact range (a pair that loses its tightest edge counts its next, which
  /// may be larger in magnitude). Precondition: no level open (`levels() == 0`).
  void remove(std::uint32_t tag);

  // --- Backtracking --------------------------------------------------------
  /// Opens a level: `pop_level()` returns the network to this state. O(1).
  void push_level();
  /// Reverts every change since the matching `push_level()` and closes that level.
  /// Precondition: `levels() > 0`. O(changes since the push).
  void pop_level();
  /// Closes the innermost level keeping its changes (they join the enclosing
  /// level, or are forgotten when none is left). Precondition: `levels() > 0`.
  void commit_level();
  std::size_t levels() const { return levels_.size(); }

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const {
    return Bound::from_raw(matrix_[from.index() * stride_ + to.index()]);
  }
  /// For loops over a row or a column: `raw_row(from)[q]` is the raw word
  /// (Bound::raw) of `distance(from, q)`, and the next point's row starts
  /// `raw_stride()` words further on. Valid until the network changes.
  const std::int64_t* raw_row(PointId from) const { return &matrix_[from.index() * stride_]; }
  std::size_t raw_stride() const { return stride_; }
  /// The admissible values of `x_p` (relative to the origin).
  Range range(PointId p) const {
    return Range::from_bounds(distance(p, origin()), distance(origin(), p));
  }
  std::span<const Edge> edges() const { return edges_; }
  /// The magnitude guard's total (edges.h): at most 2^60. O(1) once the guard
  /// has built its table, else O(edges) (counted aside).
  std::uint64_t magnitude() const { return guard_.total(edges_); }

 private:
  using Matrix = std::vector<std::int64_t, detail::MatrixAllocator<std::int64_t>>;
  // One trail entry: entry (i, j) had `old`; or, with i == kRowMark, row j
  // (its first `size_` entries) was kept whole at `rows_[old]` on; or, with i ==
  // kMatrixMark, the matrix was replaced and the old one is `saved_.back()`; or,
  // with i == kPointMark, a point was added.
  struct Change {
    std::uint32_t i;
    std::uint32_t j;
    std::int64_t old;
  };
  static constexpr std::uint32_t kMatrixMark = 0xffffffffu;
  static constexpr std::uint32_t kPointMark = 0xfffffffeu;
  static constexpr std::uint32_t kRowMark = 0xfffffffdu;
  struct Saved {
    Matrix matrix;
    std::size_t stride;
  };
  // A position on the trails: what a level remembers.
  struct Mark {
    std::size_t trail;
    std::size_t guard;
    std::size_t edges;
  };

  std::int64_t& at(std::size_t i, std::size_t j) { return matrix_[i * stride_ + j]; }
  void grow(std::size_t capacity);
  Mark mark() const { return Mark{trail_.size(), guard_trail_.size(), edges_.size()}; }
  void rewind(const Mark& m);
  // Forgets the trails when no level needs them.
  void settle();
  void count_magnitudes(std::span<const Edge> edges, const Mark& m);
  // Relaxes the matrix through one edge, recording what it lowers when `log`;
  // false (nothing changed) on a negative cycle.
  bool propagate(const Edge& e, bool log);
  // The batch of `add` whose edges all start or end at the origin: each edge
  // lowers `down` (the bounds on x_0 - x_i) or `up` (on x_j - x_0) in O(N), then
  // one pass closes the matrix through the origin. Same results as propagate.
  Status add_anchored(std::span<const Edge> edges, const Mark& m);
  // Passes one such edge (tested first for a negative cycle: false, nothing
  // changed) into `down` and `up`, which are column and row 0 of the closure so far.
  bool lower_ends(const Edge& e, std::int64_t* down, std::int64_t* up) const;
  // d(i, j) = min(d(i, j), down[i] + up[j]), recording what it lowers when `log`.
  void close_through_origin(const std::int64_t* down, const std::int64_t* up, bool log);
  // row_i[j] = min(row_i[j], via + row[j]) at the `columns` only, each entry
  // lowered recorded on the trail when `log`.
  void relax_columns(std::size_t i, const std::int64_t* row, std::int64_t via,
                     std::span<const std::uint32_t> columns, bool log);
  // Keeps row i whole on the trail before a change.
  void save_row(std::size_t i);
  bool close();  // Floyd-Warshall; false on a negative cycle
  // The dense batch of a network with no edge and no level, closed in place:
  // nothing to keep, and on a negative cycle the matrix is the identity again.
  bool close_fresh(std::span<const Edge> edges);
  Status reject(std::span<const Edge> added) const;

  std::size_t size_ = 0;
  std::size_t stride_ = 0;
  Matrix matrix_;  // raw bounds, row-major, `stride_` wide
  std::vector<Edge> edges_;
  TrailedMagnitudeGuard guard_;

  std::vector<Change> trail_;
  std::vector<std::int64_t> rows_;  // the rows kept whole by the trail, in order
  std::vector<MagnitudeGuard::Change> guard_trail_;
  std::vector<Saved> saved_;  // the matrices replaced by batch closures, in order
  std::vector<Mark> levels_;
  Matrix spare_;                 // scratch: the other matrix of add_batch
  std::vector<Change> scratch_;  // scratch: the new edges written for a dense batch
  std::vector<std::uint32_t>
      columns_;  // scratch of propagate past 64 points: the columns that can improve
  std::vector<std::int64_t> ends_;  // scratch of add_anchored past 64 points: down, then up
};

}  // namespace araplus
