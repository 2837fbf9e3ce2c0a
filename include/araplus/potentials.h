// SPDX-License-Identifier: MIT
// Potentials of difference graphs (a kernel beside closure.h and johnson.h):
// the one label-correcting shortest-path pass under every sparse consistency
// test (edges.h's negative cycles, johnson.h's potentials), and potentials kept
// up to date as edges come and go (the Network's, and the deletion filter's).
// The pass: worst case O(V E), as Bellman-Ford; near-linear where the graph
// allows: strongly connected components are solved one at a time in
// topological order (a chain or tree of constraints is one pass), and inside a
// component each pass scans the points in the topological order of the arcs
// that currently improve a label (Goldberg and Radzik's order), so a bounded
// chain is settled in a few passes rather than one step per pass.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "araplus/edges.h"

namespace araplus::detail {

/// The finite edges of a difference graph as compressed adjacency rows, each
/// arc with its weight (PathWeight, packed) and the index of its edge among the
/// parts given (counted across the parts in order).
struct Digraph {
  std::size_t n = 0;
  std::vector<std::uint32_t> first;  // n + 1 offsets into head, weight, edge
  std::vector<std::uint32_t> head;
  std::vector<Wide> weight;
  std::vector<std::uint32_t> edge;
  /// An edge from a point to itself below zero (a negative cycle of one edge),
  /// or kNone.
  std::uint32_t negative_loop = kNone;
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// Points below `points`; `reversed` turns every arc around.
  Digraph(std::span<const std::span<const Edge>> parts, std::size_t points, bool reversed = false);

  /// One arc given directly, with any weight of the group (a residual arc's
  /// negated weight, say); its index in the span is its `edge`.
  struct Arc {
    std::uint32_t from, to;
    Wide weight;
  };
  Digraph(std::span<const Arc> arcs, std::size_t points);

  /// The edges `edges[pick[k]]`, in the order of `pick` (their `edge` is k),
  /// with no copy of them.
  Digraph(std::span<const Edge> edges, std::span<const std::uint32_t> pick, std::size_t points);

 private:
  // Counts and then places the arcs of the edges that `for_each` visits (it
  // calls its argument with each edge's index and the edge, in order).
  template <class ForEach>
  void place(ForEach for_each, bool reversed);
  // The arrays sized from the counts in `first`; then `first` put back after
  // the arcs are placed through it.
  void size_arcs();
  void restore_first();
};

/// Potentials `h` with `h[v] <= h[u] + w` for every arc (shortest distances
/// from a virtual source at weight 0 to every point), or a negative cycle.
/// Returns true and sets `h` when there is no negative cycle; else returns
/// false and, when `cycle` is given, sets it to the edge indices (`Digraph::edge`)
/// of one negative cycle, in the order of the walk. The labels returned are
/// weights of simple paths, and those on the way of walks of fewer than 2^30
/// arcs, so with guarded edges (edges.h) they fit the packing. Plain sweeps
/// first (Bellman-Ford in point order, up and down), then the solver from zero
/// labels where they stop at a sign of a negative cycle or a slow graph: the
/// potentials are unique, and a cycle is always the solver's.
bool potentials(const Digraph& g, std::vector<Wide>& h,
                std::vector<std::uint32_t>* cycle = nullptr);
/// `potentials` straight to its solver, without the plain sweeps it tries
/// first: for a graph known to close a negative cycle (a conflict's
/// own), where the sweeps only run to their limit. The same outcome, the cycle
/// included: the solver starts from zero labels either way.
bool solver_potentials(const Digraph& g, std::vector<Wide>& h,
                       std::vector<std::uint32_t>* cycle = nullptr);
/// One of the two passes above.
using Pass = bool (*)(const Digraph&, std::vector<Wide>&, std::vector<std::uint32_t>*);

}  // namespace araplus::detail

namespace araplus::detail {

/// Potentials of a changing subset of a growing list of edges: an edge leaves
/// in O(1) (potentials stay valid), and joins by Cotton and Maler's
/// propagation, which visits only the points whose potential it lowers, in the
/// order of how much, and finds the negative cycle the edge would close (then
/// nothing changes). The Network keeps its axes' consistency this way, and the
/// deletion filter and the blame of a conflict test hundreds of neighbouring
/// subsets, each at the cost of what changes.
class IncrementalPotentials {
 public:
  /// `points` points, no edge, every potential 0.
  explicit IncrementalPotentials(std::size_t points = 0);
  /// The same with `edges` (over points below `points`) appended, all inactive.
  IncrementalPotentials(std::span<const Edge> edges, std::size_t points);
  /// Copies the edges and potentials, not the scratch space (sized on use).
  IncrementalPotentials(const IncrementalPotentials& other);
  IncrementalPotentials& operator=(const IncrementalPotentials& other);
  IncrementalPotentials(IncrementalPotentials&&) noexcept = default;
  IncrementalPotentials& operator=(IncrementalPotentials&&) noexcept = default;

  std::size_t points() const { return h_.size(); }
  /// A new point, with no edge. Amortised O(1).
  void add_point();
  /// Makes room for `edges` edges in all, at least doubling the room when it
  /// grows (so a batch is appended without regrowth, and batches stay linear).
  void reserve(std::size_t edges);
  /// Makes room for `points` points in all.
  void reserve_points(std::size_t points);
  /// Appends `e` (inactive) and returns its index. Precondition: its points exist.
  std::uint32_t append(const Edge& e);
  /// Removes the last edge appended. Precondition: it is inactive.
  void pop_back();
  /// Every edge appended, active or not, in order.
  std::span<const Edge> edges() const { return edges_; }
  /// The potentials, packed PathWeights: `h[v] <= h[u] + w` for every active
  /// edge `u -> v` of weight `w`.
  std::span<const Wide> potentials() const { return h_; }

  bool active(std::size_t i) const { return links_[i].active != 0; }
  void remove(std::size_t i) { links_[i].active = 0; }
  /// Drops every inactive edge from the list, the active ones kept in order
  /// (their indices renumbered) with the potentials as they are: a subset of
  /// edges is satisfied by the same potentials. O(points + edges), no pass.
  void erase_inactive();
  /// Activates edge `i`; returns false, changing nothing, when it would close a
  /// negative cycle, whose edge indices are then in `cycle()`, in walk order.
  bool add(std::size_t i);
  /// Activates the edges `which` together with one batch pass (`pass`),
  /// cheaper than one by one when there are many; on a negative cycle returns
  /// false, changing nothing, the cycle in `cycle()`.
  bool add_all(std::span<const std::uint32_t> which, Pass pass = detail::potentials);
  const std::vector<std::uint32_t>& cycle() const { return cycle_; }

  /// The least weight (PathWeight, packed) of a path from `s` to `t` over the
  /// active edges, or false when there is none: Dijkstra on reduced weights.
  bool distance(std::uint32_t s, std::uint32_t t, Wide& out);

 private:
  std::vector<Edge> edges_;
  // Per edge: the next and previous out-edge of its point (each point's
  // out-edges a list through the edges, in the order appended), and whether it
  // is active; one array, so that a scan of a point's list reads one place.
  struct Link {
    std::uint32_t next, prev;
    char active;
  };
  std::vector<Link> links_;
  // Per point: the first and last of its out-edges.
  struct Ends {
    std::uint32_t first, last;
  };
  std::vector<Ends> ends_;
  void link(std::uint32_t i);  // edge i at the end of its point's list
  std::vector<Wide> h_;
  // The weight of finite edge `i`, from its bound (not kept: 16 bytes an edge).
  Wide weight(std::size_t i) const { return PathWeight::of(edges_[i].bound).packed(); }
  // Whether point `v` has no active finite out-edge.
  bool leaf(std::uint32_t v) const;

  // Scratch of one propagation or Dijkstra, per point, all clear between
  // calls; sized on use, with the heap's room, so that a call allocates only
  // when its heap outgrows the points.
  void size_scratch();
  struct Mark {
    Wide best;  // how far the point comes down (add), its reduced distance (distance)
    std::uint32_t parent;
    std::uint32_t touched;  // the point touched before this one (a list through the marks)
    char done;
  };
  std::vector<Mark> marks_;
  std::uint32_t touched_ = Digraph::kNone;  // the point touched last
  // Marks point `x` touched (once per call).
  void touch(std::uint32_t x) {
    marks_[x].touched = touched_;
    touched_ = x;
  }
  // Clears the marks of the points touched.
  void clear_marks();
  std::vector<std::uint32_t> cycle_;
  using Item = std::pair<Wide, std::uint32_t>;
  std::vector<Item> heap_;  // a min-heap (std::greater), kept from one call to the next
};

}  // namespace araplus::detail

namespace araplus::detail {

/// Every edge of an IncrementalPotentials but a few, one set of few after
/// another: `make(out)` leaves exactly the edges of `out` (and the dropped ones)
/// inactive, re-adding only what the previous call left out. The deletion
/// filter and a conflict's blame are sequences of such neighbouring subsets.
class AllBut {
 public:
  /// Over every edge of `p` (all inactive at first).
  AllBut(IncrementalPotentials& p, std::size_t edges);
  // Moved, the lists stay where they are; a copy would share them.
  AllBut(const AllBut&) = delete;
  AllBut(AllBut&&) noexcept = default;
  /// Makes the active edges every edge not dropped and not in `out`; false when
  /// those have a negative cycle (`potentials().cycle()`), some then still out.
  /// Many edges to add at once go in one batch `pass`.
  bool make(std::span<const std::uint32_t> out, Pass pass = detail::potentials);
  /// Takes edge `i` out for good.
  void drop(std::uint32_t i) {
    state_[i] |= kDropped;
    p_.remove(i);
  }
  IncrementalPotentials& potentials() { return p_; }

 private:
  // Edges in a part of `room_`, each at most once.
  struct List {
    std::uint32_t* at;
    std::size_t size;
    void push_back(std::uint32_t i) { at[size++] = i; }
    std::span<const std::uint32_t> items() const { return {at, size}; }
  };
  IncrementalPotentials& p_;
  // Per edge: whether it is in `waiting_` (kPending), taken out for good.
  static constexpr std::uint32_t kPending = 1, kDropped = 2;
  // The states and the lists, each sized for every edge, in one block: on a
  // conflict's few edges the allocations cost more than the lists' work.
  std::vector<std::uint32_t> room_;
  std::uint32_t* state_;
  List waiting_;      // maybe inactive and wanted
  List add_, still_;  // make's scratch
};

}  // namespace araplus::detail
