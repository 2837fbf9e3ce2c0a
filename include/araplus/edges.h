// SPDX-License-Identifier: MIT
// The edges layer: points and difference edges, their raw bound arithmetic and
// the magnitude guard that keeps every sum exact, path weights, and the free
// functions over edge lists (negative cycles, irreducible conflicts, the
// translation of one constraint into edges) that every layer above shares.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "araplus/bound.h"
#include "araplus/constraint.h"

namespace araplus {

/// A point of one axis, by index (0 is the origin). Any layer that numbers
/// points (Stn, the sparse path) makes them with `PointId::at`.
class PointId {
 public:
  static constexpr PointId at(std::uint32_t index) { return PointId(index); }
  constexpr std::uint32_t index() const { return index_; }
  friend constexpr bool operator==(PointId, PointId) = default;

 private:
  constexpr explicit PointId(std::uint32_t index) : index_(index) {}
  std::uint32_t index_;
};

/// A difference constraint `x_to - x_from` within `bound`, tagged with the id of
/// the user constraint it comes from (`kInternal` for the network's own).
struct Edge {
  PointId from;
  PointId to;
  Bound bound;
  std::uint32_t tag;
};

/// Edges tagged so belong to the caller's model itself (an interval's positive
/// length) and are never reported in a conflict.
inline constexpr std::uint32_t kInternal = 0xffffffffu;

// --- Raw bound arithmetic -------------------------------------------------------

/// Raw words of `Bound` (`2c + weak`): infinity and `<= 0`.
inline constexpr std::int64_t kRawInf = Bound::infinity().raw();
inline constexpr std::int64_t kRawZero = Bound::zero().raw();

/// The raw sum of two finite raw bounds (strict when either is). Precondition:
/// the sum fits, which the magnitude guard below guarantees for every sum the
/// kernels form.
inline std::int64_t add_raw(std::int64_t x, std::int64_t y) { return x + y - ((x | y) & 1); }

/// `|raw|` of a finite bound, 0 for infinity.
inline std::uint64_t magnitude(Bound b) {
  if (b.is_infinite()) return 0;
  const std::int64_t r = b.raw();
  return r < 0 ? 0ull - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
}

/// The exact range of sums: the magnitudes counted by `MagnitudeGuard` stay at
/// or below this.
inline constexpr std::uint64_t kMaxMagnitudeSum = std::uint64_t{1} << 60;

/// The RangeError of the magnitude guard, naming the tag of the edge that passed
/// the limit, so that a network can name the constraint.
class ExactRangeError : public RangeError {
 public:
  explicit ExactRangeError(std::uint32_t tag);
  std::uint32_t tag() const { return tag_; }

 private:
  std::uint32_t tag_;
};

/// The message of ExactRangeError: "the bounds of the network sum past the exact
/// range (2^60 millionths)".
extern const char* const kExactRangeMessage;

/// The running magnitude of a set of edges: each ordered pair (from, to) counted
/// once, with the magnitude of its tightest finite edge.
///
/// Why no sum overflows: a distance is the weight of a simple path (the kernels
/// stop at the first negative cycle, see closure.h), and a simple path uses each
/// ordered pair at most once, through the pair's tightest edge (a looser parallel
/// edge is never on a shortest path). So every finite distance, as a raw word, is
/// at most `total()` <= 2^60 in magnitude, a sum of two distances at most 2^61,
/// of three (the kernels' `d_ik + d_kj` against `d_ij`, the padded stand-ins of
/// closure.cpp included) below 2^63. Repeating a constraint costs nothing, and a
/// file within the format's number limits (1e9 units, 2^51 raw per edge) passes
/// as long as it has fewer than 512 distinct pairs with maximal bounds per axis.
class MagnitudeGuard {
 public:
  /// What `count` changed: the pair's tightest raw word before (kRawInf: none).
  struct Change {
    std::uint64_t pair;
    std::int64_t old;
  };

  /// Counts `e`. Throws ExactRangeError (with e's tag), changing nothing, when the
  /// total would pass kMaxMagnitudeSum. Appends to `trail` what it changed.
  void count(const Edge& e, std::vector<Change>& trail) { count(e, &trail); }
  /// The same, remembering nothing when `trail` is null (to undo, count again).
  void count(const Edge& e, std::vector<Change>* trail);
  /// Reverts one Change (the latest first).
  void revert(const Change& c);
  std::uint64_t total() const { return total_; }
  void clear() {
    slots_.clear();
    used_ = 0;
    total_ = 0;
  }

 private:
  // The tightest finite raw word per pair, in a flat table (open addressing,
  // linear probing, at most three quarters full): the guard sees every edge added, and a
  // node per pair cost more than the rest of an addition and of a copy.
  struct Slot {
    std::uint64_t pair;  // kEmpty: no pair
    std::int64_t raw;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no point has index 2^32 - 1
  // The slot of `pair`, or the empty slot where it would go. Precondition: a
  // table with an empty slot.
  std::size_t slot(std::uint64_t pair) const;
  std::size_t home(std::uint64_t pair) const {
    return static_cast<std::size_t>((pair * 0x9e3779b97f4a7c15ull) >> shift_);
  }
  void grow();
  void erase(std::size_t i);  // backward-shift deletion: no tombstones

  std::vector<Slot> slots_;  // a power of two in size, or empty
  std::size_t used_ = 0;
  int shift_ = 64;
  std::uint64_t total_ = 0;
};

/// MagnitudeGuard's verdicts for a list of edges that changes at its end (a
/// Network axis's), at O(1) an edge and without a table while the plain sum of
/// the edges' magnitudes, repeats included (so at least the guard's total),
/// stays within kMaxMagnitudeSum: a scene in the format's usual ranges never
/// needs more. The first batch whose plain sum would pass it builds the
/// guard's table from the list, and the edges are counted exactly from then on.
class LazyMagnitudeGuard {
 public:
  /// What `count` changed, for `revert`.
  struct Change {
    std::uint64_t plain = 0;  // added to the plain sum
    std::vector<MagnitudeGuard::Change> exact;
  };

  /// Counts `fresh`, the edges joining `counted` (those counted so far, in
  /// order). Throws ExactRangeError as MagnitudeGuard does, with the same edge's
  /// tag; what was counted before it is in `change` for `revert`, or, when
  /// `change` is null, undone by a `recount` of the edges kept.
  void count(std::span<const Edge> counted, std::span<const Edge> fresh, Change* change);
  /// Undoes the one `count` that filled `c`, the latest.
  void revert(const Change& c);
  /// Counts `edges` afresh, as if alone. Precondition: they passed before.
  void recount(std::span<const Edge> edges);
  /// Whether the table of pairs is built (the plain sum passed the range).
  bool exact() const { return exact_.has_value(); }
  /// Takes `e`, counted before, out of the plain sum, which stays within the
  /// range (so what is left passes). Precondition: `!exact()`; with the table
  /// built, a pair that loses its tightest edge counts its next one: `recount`.
  void uncount(const Edge& e) { plain_ -= magnitude(e.bound); }

 private:
  std::uint64_t plain_ = 0;
  std::optional<MagnitudeGuard> exact_;
};

/// MagnitudeGuard's verdicts and total for a list of edges that backtracks (a
/// Stn's), as LazyMagnitudeGuard gives them: the plain sum of the edges'
/// magnitudes first, the guard's table of pairs only from the first batch whose
/// plain sum would pass kMaxMagnitudeSum. Each change is one MagnitudeGuard::Change
/// on a flat trail, so that a caller keeps one trail for any number of levels.
class TrailedMagnitudeGuard {
 public:
  using Change = MagnitudeGuard::Change;

  /// Counts `fresh`, the edges joining `counted` (those counted so far, in
  /// order). Throws ExactRangeError as MagnitudeGuard does, with the same edge's
  /// tag; what was counted before it is on `trail` (when given) for `revert`.
  void count(std::span<const Edge> counted, std::span<const Edge> fresh,
             std::vector<Change>* trail);
  /// Reverts one Change of the trail (the latest first).
  void revert(const Change& c);
  /// MagnitudeGuard's total for `counted`, the edges counted: O(1) once the
  /// table is built, else counted aside in O(edges).
  std::uint64_t total(std::span<const Edge> counted) const;
  /// Whether the table of pairs is built (the plain sum passed the range).
  bool exact() const { return exact_; }

 private:
  // Trail entries of the plain sum, apart from the table's (whose pairs are
  // below 2^63: no point has index 2^32 - 1).
  static constexpr std::uint64_t kPlain = ~std::uint64_t{0};  // the sum grew by `old`
  static constexpr std::uint64_t kBuilt = kPlain - 1;         // the table was built

  std::uint64_t plain_ = 0;  // while !exact_
  bool exact_ = false;
  MagnitudeGuard table_;  // while exact_
};

/// Grid semantics: with `grid > 0` a strict `x < c` reads `x <= c - grid` (an
/// implementation on integer coordinates); otherwise `b` unchanged.
inline Bound on_grid(Bound b, Fixed grid) {
  return grid > Fixed() && b.is_finite() && b.strict() ? Bound::le(b.value() - grid) : b;
}

// --- Path weights ---------------------------------------------------------------

__extension__ using Wide = __int128;

/// The weight of a path: (sum of values, number of strict edges), ordered
/// lexicographically with more strict edges lighter, so that a zero-sum cycle
/// through a strict edge is negative. With that order the weights are an ordered
/// group: potentials make reduced weights non-negative, and the least weight
/// over the paths is the tightest bound (its sum; strict when it has a strict edge).
///
/// Packed into one 128-bit integer `sum * 2^32 - strict`: the integer order is
/// the weight order and addition is addition while |strict| < 2^31 and |sum| <
/// 2^94 (walks of fewer than 2^31 edges of raw magnitude below 2^62).
class PathWeight {
 public:
  constexpr PathWeight() = default;
  /// The weight of one edge. Precondition: `b` finite.
  static constexpr PathWeight of(Bound b) {
    return PathWeight((static_cast<Wide>(b.raw() >> 1) << 32) - ((b.raw() & 1) == 0 ? 1 : 0));
  }
  static constexpr PathWeight from_packed(Wide packed) { return PathWeight(packed); }
  constexpr Wide packed() const { return packed_; }
  /// The sum of values (rounded so that a negative strict count stays with its sum).
  constexpr Wide sum() const { return -((-packed_) >> 32); }
  constexpr Wide strict() const { return (sum() << 32) - packed_; }
  /// The tightest bound of a path of this weight, as a raw word. Precondition:
  /// the sum fits a Fixed.
  constexpr std::int64_t raw() const {
    return 2 * static_cast<std::int64_t>(sum()) + (strict() > 0 ? 0 : 1);
  }
  friend constexpr PathWeight operator+(PathWeight x, PathWeight y) {
    return PathWeight(x.packed_ + y.packed_);
  }
  friend constexpr PathWeight operator-(PathWeight x, PathWeight y) {
    return PathWeight(x.packed_ - y.packed_);
  }
  friend constexpr bool operator<(PathWeight x, PathWeight y) { return x.packed_ < y.packed_; }
  friend constexpr bool operator==(PathWeight x, PathWeight y) { return x.packed_ == y.packed_; }

 private:
  constexpr explicit PathWeight(Wide packed) : packed_(packed) {}
  Wide packed_ = 0;
};

// --- Edge lists -----------------------------------------------------------------

/// The tags of a negative cycle among `edges` (any points below `points`), or
/// nothing when they are consistent; internal tags left out, sorted, each once.
/// The label-correcting pass of src/potentials.h on the edges themselves, with
/// PathWeight order: O(points * edges) at worst, one pass on a chain or tree.
std::vector<std::uint32_t> negative_cycle(std::span<const Edge> edges, std::size_t points);
/// The tags of the edges `cycle` (indices into `edges`) as `negative_cycle`
/// gives them: internal tags left out, sorted, each once.
std::vector<std::uint32_t> cycle_tags(std::span<const Edge> edges,
                                      std::span<const std::uint32_t> cycle);

/// Shrinks `conflict`, the tags of an inconsistent set of edges, to an
/// irreducible one: without any one of its tags the rest is consistent.
/// `axes[b]` holds the edges of axis b (all over the same `points`); an edge
/// tagged kInternal always stays, and a trial set is inconsistent when a
/// negative cycle closes on any axis (a constraint's other axes can make a
/// subset inconsistent too). Sets `axis` to the axis of the final cycle; on
/// entry, `axis` is the axis where `conflict`'s cycle was found (any value
/// gives the same answer, this one the fastest).
/// Deletion filter on the conflict's own edges and points, in the order of its
/// cycle, each trial an incremental update of the trial before (src/potentials.h).
std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                       std::span<const std::span<const Edge>> axes,
                                       std::size_t points, int& axis);
/// The same on lists of edges.
std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                       std::span<const std::vector<Edge>> axes, std::size_t points,
                                       int& axis);

/// Throws the RangeError of `e` for a caller that tagged constraint `cs[i]` with
/// `first + i`: a LocatedRangeError (`FILE:LINE:COLUMN: error: ...`) when the
/// constraint has a source location, else a RangeError prefixed `constraint TAG: `.
[[noreturn]] void throw_located(const ExactRangeError& e, std::span<const Constraint> cs,
                                std::uint32_t first);

// --- Constraints as edges -------------------------------------------------------

/// The two points of an object's interval on an axis: `x-` and `x+`.
enum class Side : std::uint8_t { start, end };

/// The point layout of every axis, shared by the network and the sparse path:
/// the origin is point 0, object o's start point `2 o + 1` and its end `2 o + 2`.
inline PointId endpoint(ObjectId o, Side s) {
  return PointId::at(2 * o.index() + (s == Side::start ? 1 : 2));
}
/// The points of an axis with `objects` objects.
inline std::size_t point_count(std::size_t objects) { return 2 * objects + 1; }
/// The edge that gives every interval a positive length: `x+ - x- > 0` (on the
/// grid, at least `grid`), tagged kInternal.
inline Edge positive_length(ObjectId o, Fixed grid) {
  return Edge{endpoint(o, Side::end), endpoint(o, Side::start), on_grid(Bound::lt(Fixed()), grid),
              kInternal};
}

/// Throws InvalidConstraint unless `dimensions` is 1, 2 or 3 and `grid` is not
/// negative (the shape of every network and scene).
void check_network_shape(int dimensions, Fixed grid);

/// Throws InvalidConstraint unless `o` is one of the `objects` objects of the
/// ids of `family` (an id of another network is refused even when it fits).
void check_object(ObjectId o, IdFamily family, std::size_t objects);

/// Throws InvalidConstraint, with the format's message, when `c` is malformed for
/// a network of `dimensions` axes and `objects` objects of `family` (an object of
/// another family or none, an empty or non-convex relation, bounds on a
/// disjunction, an empty range, a bound beyond 1e9, a relation, Size or At bound
/// on an axis beyond `dimensions`, which would otherwise be ignored).
void check_constraint(const Constraint& c, int dimensions, std::size_t objects, IdFamily family);

/// Appends the difference edges of `c` (checked) on each of the `dimensions`
/// axes to `out[axis]`, tagged `tag`, in the layout of `endpoint`, as the format
/// contract's table says (convex relations through Ligozat's lattice), each bound
/// `on_grid`.
void translate(const Constraint& c, int dimensions, Fixed grid, std::uint32_t tag,
               std::span<std::vector<Edge>> out);
/// The same for axis `axis` alone, appended to `out`: what `translate` appends
/// to `out[axis]`.
void translate_axis(const Constraint& c, int axis, Fixed grid, std::uint32_t tag,
                    std::vector<Edge>& out);

}  // namespace araplus
