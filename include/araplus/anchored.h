// SPDX-License-Identifier: MIT
// Bounds against the origin added on top of a closed Stn in O(N) each: the fast
// path for pinning points (centred placement) and for At constraints (culprit
// search), whose edges all touch the origin.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "araplus/edges.h"
#include "araplus/potentials.h"
#include "araplus/stn.h"

namespace araplus {

/// A closed Stn plus edges that each start or end at the origin, kept closed,
/// backtrackable.
///
/// Why it is exact: a simple path that uses an added edge passes through the
/// origin, so it is a path to the origin followed by a path from it. With
/// `down[i]` the tightest bound on `x_0 - x_i` and `up[j]` the tightest on
/// `x_j - x_0`, the closure is `d'(i,j) = min(d(i,j), down[i] + up[j])`, and an
/// added edge `p -> 0` of weight `w` only lowers `down[i]` to `d(i,p) + w`
/// (symmetrically `0 -> q`). So an addition costs O(N), and a query O(1),
/// against O(N^2) for an addition to the Stn itself.
///
/// Each bound remembers the tag of the edge that set it (kInternal: the base's
/// own), so that a rejected edge names the other end of its negative cycle (the
/// culprit search learns its conflicts so). Levels as in Stn: `pop_level()`
/// restores every bound and tag as at the matching `push_level()`, in
/// O(changes). Holds a reference to the base, which must outlive it and not
/// change. Copies are cheap (vectors of N words). A rejected addition changes
/// nothing.
class AnchoredStn {
 public:
  explicit AnchoredStn(const Stn& base);

  /// Adds `e`, which must start or end at the origin. Returns false, changing
  /// nothing, when it would close a negative cycle; then sets `*blocker` (when
  /// given) to the tag of the bound the cycle runs through.
  bool add(const Edge& e, std::uint32_t* blocker = nullptr);
  /// Adds all edges or none.
  bool add(std::span<const Edge> edges);

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const {
    return std::min(base_->distance(from, to),
                    ends_[from.index()].bound[kDown] + ends_[to.index()].bound[kUp]);
  }
  /// The admissible values of `x_p`.
  Range range(PointId p) const {
    return Range::from_bounds(ends_[p.index()].bound[kDown], ends_[p.index()].bound[kUp]);
  }
  const Stn& base() const { return *base_; }
  std::size_t size() const { return ends_.size(); }

  // --- Backtracking --------------------------------------------------------
  void push_level() { levels_.push_back(trail_size_); }
  /// Precondition: `levels() > 0`.
  void pop_level();
  /// Keeps the changes since the matching push. Precondition: `levels() > 0`.
  void commit_level();
  std::size_t levels() const { return levels_.size(); }

 private:
  // The bounds of one point against the origin, `bound[kUp]` on `x_j - x_0`
  // and `bound[kDown]` on `x_0 - x_j`, with the tags that set them: one vector
  // of these, so that a new AnchoredStn allocates once.
  static constexpr int kDown = 0, kUp = 1;
  struct End {
    Bound bound[2];
    std::uint32_t tag[2];
  };
  // Lowers the bound of every point the path through `e` (finite) tightens:
  // `up` of each j to `e.bound + d(q, j)` (Up), else `down` of each i to
  // `d(i, p) + e.bound`.
  template <bool Up>
  void lower_through(const Edge& e);

  struct Change {
    std::uint32_t index;  // the point, with kUpBit set for bound[kUp]
    std::uint32_t tag;
    Bound old;
  };
  static constexpr std::uint32_t kUpBit = 0x80000000u;

  const Stn* base_;
  std::vector<End> ends_;  // per point
  // The changes since the first open level are the first `trail_size_`
  // entries; the rest is room, so that lower_through writes through a pointer.
  std::vector<Change> trail_;
  std::size_t trail_size_ = 0;
  std::vector<std::size_t> levels_;
};

/// The sparse twin of AnchoredStn, for axes too large to close: the same bounds
/// against the origin added on top of the edges themselves instead of a closed
/// matrix, with the same answers, in memory linear in the edges.
///
/// How: `up` and `down` of every point start from two Dijkstras, as exact path
/// weights (PathWeight, strict edges counted). An added edge `0 -> q` of weight
/// `w` lowers `up[j]` to `w + d(q,j)` where that is lower. That is passed on
/// lazily: `q`'s label is lowered and queued (keys reduced by the potentials),
/// and a query of `up[j]` first settles the queue up to `j`'s own key, after
/// which no queued label can lower `j` (reduced weights are not negative). A
/// point bounded both ways at one value is exact whatever is queued. So a fix
/// costs what the queries after it need, not what it changes: on a chain,
/// fixing an object changes every later bound, yet the next window reads two.
/// An edge `p -> 0` lowers `down` the same way, backwards. A small batch (a
/// fix) is checked against the current bounds and the distances between its
/// points; a large one (a frame) settles the queues and is one eager search
/// from all its edges at once. A distance is `min(d(i,j), down[i] + up[j])` (a
/// path using an added edge passes the origin), `d` by one search from `i` that
/// stops once it cannot beat the second term: A* toward `j` once every point is
/// bounded both ways (the exact bounds, settled at each point it reaches, give
/// `d(v,j) >= max(down[v] - down[j], up[j] - up[v])`), else Dijkstra. Not
/// backtrackable; queries use scratch space and settle the queues, so one
/// object must not be queried from two threads at once.
class AnchoredEdges {
 public:
  /// Over `edges` (points below `n`, consistent, guarded as a Stn's) with
  /// feasible potentials `h` (packed PathWeights, as IncrementalPotentials
  /// keeps them).
  AnchoredEdges(std::span<const Edge> edges, std::size_t n, std::span<const Wide> h);
  /// Over `edges` alone, their potentials from one label-correcting pass;
  /// nothing when they close a negative cycle.
  static std::optional<AnchoredEdges> of(std::span<const Edge> edges, std::size_t n);

  std::size_t size() const { return up_.size(); }
  /// Adds `e`, which must start or end at the origin. Returns false, changing
  /// nothing, when it would close a negative cycle.
  bool add(const Edge& e);
  /// Adds all edges or none.
  bool add(std::span<const Edge> edges);

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const;
  /// The admissible values of `x_p`.
  Range range(PointId p) const;
  /// Of the edges given (nothing added): the largest lower bound they force on
  /// `x_p - x_q` over two distinct points other than the origin, or zero when
  /// none is positive. One Dijkstra from every point at once.
  Fixed largest_separation() const;

 private:
  // The edges as rows of arcs, one direction each (potentials.h).
  using Rows = detail::Digraph;
  enum class Step { expand, skip, stop };
  // Labels `p` with the key `key` (the search's distance to it, reduced).
  void seed(std::uint32_t p, Wide key) const;
  // Dijkstra over `rows` from the points seeded, with the reduced weight
  // `cost(u, v, w)` of an arc `u -> v` of weight `w` (never negative);
  // `visit(u, key)` at each point settled says whether to go on from it.
  // Leaves the scratch clear.
  template <class Cost, class Visit>
  void settle(const Rows& rows, Cost cost, Visit visit) const;
  // The cost of an arc for `settle`, its weight reduced by `h_` (never
  // negative): of `u -> v` in `forward_`, and of `v -> u` in `backward_`
  // (the arc `u -> v` reversed).
  auto by_h() const {
    return [this](std::uint32_t u, std::uint32_t v, Wide w) { return w + h_[u] - h_[v]; };
  }
  auto by_h_back() const {
    return [this](std::uint32_t v, std::uint32_t u, Wide w) { return w + h_[u] - h_[v]; };
  }
  // Sets `up_[j]` (or `down_[j]`) to `w`, recording the old value when tracing.
  void lower(bool up, std::uint32_t j, Wide w);
  // The lazy side: a queued label, its key reduced by `h_` as the searches' are.
  using Queue = std::vector<std::pair<Wide, std::uint32_t>>;  // a min-heap (std::greater)
  Wide key_of(bool up, std::uint32_t u) const { return up ? up_[u] - h_[u] : down_[u] + h_[u]; }
  // Lowers the label of `u` to `w` and queues it, to be passed on later.
  void relabel(bool up, std::uint32_t u, Wide w) const;
  // Takes the least queued label and passes it on along its arcs (a stale one: nothing).
  void pass_on(bool up) const;
  // Makes `up_[u]` (or `down_[u]`) exact: settles the queue up to its key.
  void resolve(bool up, std::uint32_t u) const;
  void resolve(std::uint32_t u) const {
    resolve(false, u);
    resolve(true, u);
  }
  // Settles the whole queue: every bound exact and closed, as the eager search needs.
  void flush(bool up) const;
  // `distance` as a packed PathWeight, kNone when there is no path.
  Wide packed_distance(std::uint32_t s, std::uint32_t t) const;
  // `add` for a batch settled first and searched eagerly.
  bool add_eager(std::span<const Edge> edges);
  // Lowers `up_` (or `down_`) by the edges of `edges` out of (into) the origin.
  void lower_from(bool up, std::span<const Edge> edges);

  std::vector<Wide> h_;
  Rows forward_, backward_;
  // Labels: bounds of real paths, exact once resolved; queries settle them.
  mutable std::vector<Wide> up_;       // x_j - x_0 <= up_[j], packed; 2^120: no bound
  mutable std::vector<Wide> down_;     // x_0 - x_i <= down_[i]
  mutable std::size_t unbounded_ = 0;  // entries of up_ and down_ without a bound
  // Labels lowered and not yet passed on along their arcs (stale entries skipped).
  mutable Queue queue_up_, queue_down_;
  std::vector<std::pair<std::uint32_t, Wide>> trail_;  // while tracing; kUpBit set for up_
  bool tracing_ = false;
  static constexpr std::uint32_t kUpBit = 0x80000000u;
  // Scratch of one search, per point: its key and whether it is labelled or settled.
  mutable std::vector<Wide> key_;
  mutable std::vector<char> state_;
  mutable std::vector<std::uint32_t> touched_;
  mutable std::vector<std::pair<Wide, std::uint32_t>> heap_;
};

}  // namespace araplus
