// SPDX-License-Identifier: MIT
// Solution extraction (the paper's Section V): lower, upper and centred
// placements of every object of a consistent network, and action instantiation
// (process 2): the admissible region of an object to be placed and its centred box.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "araplus/network.h"

namespace araplus {

enum class Method { lower, upper, centered };

/// `lower`, `upper`, `centered`.
std::string to_string(Method m);

/// One placement of an object: the start and end coordinate on each axis
/// (`start` is the lower corner, `end` the upper one).
struct Box {
  std::array<Fixed, kMaxDimensions> start{};
  std::array<Fixed, kMaxDimensions> end{};
};

/// A placement of every object (`boxes[id.index()]`).
struct Solution {
  Method method = Method::centered;
  std::vector<Box> boxes;
  /// False when the placement does not satisfy every constraint: for `lower`
  /// (`upper`), a point sits on a lower (upper) bound that is the infimum
  /// (supremum) of an open set; for `centered`, an axis has no placement on the
  /// 1e-6 grid at all (see `solve`). `notes` then says which points or constraints.
  bool exact = true;
  /// Why `exact` is false, and where an unbounded point was framed; one sentence each.
  std::vector<std::string> notes;
  /// For `centered`: the objects in the order they were fixed (`centering_order`).
  std::vector<ObjectId> order;
};

/// The order in which the centred solution fixes objects: the `fixed`
/// (immovable) objects first, then the others, each group by id (declaration order).
///
/// Why fixed first: an immovable object's place is a fact of the world that the
/// robot cannot choose, known only within its bounds. Centring it first takes the
/// middle of what is known about it as the best estimate; the movable objects are
/// then centred in the room it leaves. Fixing a movable object first could instead
/// push an immovable one to the edge of its bounds, a bet the robot cannot act on.
/// Objects already exact (observed with a point `At`) are unaffected by the order.
std::vector<ObjectId> centering_order(const Network& net);

/// One placement of every object of `net` by `method`.
///
/// Preconditions: none beyond a valid network (a Network is always consistent).
///
/// Unbounded axes, for every method: when a point of an axis has no lower
/// (upper) bound, the axis is first *framed* on a copy: every such point gets the
/// bound `x >= L` (`x <= H`) with `L = W_lo - S - 1`, `H = W_hi + S + 1`, where
/// `[W_lo, W_hi]` spans the origin and every finite bound of every point of the
/// axis, and `S >= 0` is the largest separation the network forces between two
/// object points of the axis (the largest finite lower bound on `x_q - x_p`).
/// The frame is consistent with any consistent network (a negative cycle would
/// need a forced separation larger than `H - L`) and cuts only unbounded parts;
/// each framed point gets a note.
///
/// `lower` (`upper`): every point at its lower (upper) bound after closure (and
/// framing). Such a placement satisfies every constraint except where a bound is
/// open: then `exact` is false and a note names each point at an unattainable
/// bound ("Cup.x- = 47 is the infimum of (47,52], not attainable"); each violated
/// constraint has such a point, and each such point violates a constraint.
///
/// `centered` (Section V): for each object in `centering_order` and each axis, the
/// window of the object's interval: the convex polygon cut from the box
/// `[s_lo,s_hi] x [e_lo,e_hi]` by `l_lo <= e - s <= l_hi` (closure values, `range`
/// and `length`); its centre of mass (a segment's midpoint, a point itself) is
/// rounded to the 1e-6 grid and the interval fixed there by the `At` edges
/// `x = value` (bounds against the origin, O(N) each on the closed axis), then
/// the next object. Rounding: the grid point is chosen among those that the
/// network read with grid semantics (`x < y` as `x + 1e-6 <= y`, kept in a second
/// copy that receives the same fixes) still admits: first the start nearest the
/// centroid's, then the end nearest the centroid's for that start. Such a point
/// satisfies strict bounds strictly and can always be extended, so the placement
/// satisfies every constraint. The second copy costs a closure of the axis, so
/// it is made only when a rounded centroid is refused by the network itself (a
/// placement completed without it is the same: it is a grid placement, so the
/// copy would have admitted every fix unclamped). Theta(N^2) per axis after the
/// closure, or one more closure. When even the first grid copy of an axis
/// is inconsistent (the network needs a positive gap below 1e-6: the polygon is
/// thinner than the grid), no placement in `Fixed` coordinates exists on that
/// axis: it is centred on the closed network instead (strict read as non-strict),
/// `exact` is false and a note names the strict constraints met with equality.
/// A network with `grid() > 0` is already on its grid: one copy suffices.
///
/// Where it works: on an axis whose closed matrix is not built and would cost
/// more than searching its edges (about N^3 against N (e + N) log2 N with the
/// constant measured in bench/RESULTS.md, from about 200 points on the random
/// family), every method works on the edges instead (AnchoredEdges): each
/// window and fix by Dijkstra searches that visit what they change, the frame's
/// separation by one search, the grid copy as edges with their own potentials.
/// The answers are the same, value for value and note for note; the matrix is
/// not built (`is_closed` stays false), so memory stays linear in the edges.
///
/// Throws RangeError when the frame or the fixes exceed the exact range of Stn
/// (coordinates near 1e9 on hundreds of objects).
Solution solve(const Network& net, Method method);

namespace detail {
/// `solve(net, centered)` of `net` with the `At` constraints `pins` added,
/// without making that network (the culprits' nearest places in
/// `recommend_recovery`): each pin is bounds against the origin, put on top of
/// the closed axes (AnchoredStn, O(N) a bound) before the centring, so the
/// answer is that network's, value for value and note for note. Builds every
/// axis's matrix (`Network::axis`). Returns nothing when the pins do not fit
/// the network; throws InvalidConstraint for a malformed one (`metric`).
std::optional<Solution> solve_pinned(const Network& net, std::span<const AtConstraint> pins);
/// Axis `axis` of `net` on the 1e-6 grid (strict `x < c` as `x <= c - 1e-6`),
/// closed, as the centring's grid copy; nothing when it has no placement on the
/// grid. A network with a grid is on it already: its own axis.
std::optional<Stn> grid_copy(const Network& net, int axis);
/// The distances among `points` that `grid_copy(net, axis)` holds: `out[i * m +
/// j]` is its `distance(points[i], points[j])` (m points, m * m entries), without
/// closing the copy (one search of its edges from each point, and one for its
/// consistency). Returns false, `out` undefined, where `grid_copy` gives nothing.
bool grid_distances(const Network& net, int axis, std::span<const PointId> points,
                    std::span<Bound> out);
}  // namespace detail

/// Whether `solve` works on the edges of axis `a` rather than its closed matrix:
/// when the matrix is not built (`Network::is_closed`) and closing it would cost
/// more than the searches (see `solve`). Memory is then linear in the edges.
/// Throws InvalidConstraint for an axis the network does not have.
bool solves_on_edges(const Network& net, int a);

/// The admissible region of an object after closure: the ranges of its lower
/// corner and of its upper corner on each axis, as an executive searches them.
struct Region {
  std::array<Range, kMaxDimensions> lower;
  std::array<Range, kMaxDimensions> upper;
};
/// Precondition: `o` is an object of `net`. O(D).
Region region(const Network& net, ObjectId o);

// --- Windows (the two-dimensional representation of an interval) -----------

/// The admissible `(start, end)` placements of one interval after closure: start
/// in `start`, end in `end`, length `end - start` in `length`.
struct Window {
  Range start;
  Range end;
  Range length;
  /// True when `start` and `end` are both bounded on both sides (then so is the polygon).
  bool bounded() const;
};

/// The window of `o` on `axis`, from the closure (no framing): `Network::range`
/// and `Network::length`, O(1) on a closed axis, else a few Dijkstras.
Window window(const Network& net, ObjectId o, int axis);

/// A vertex of a window's polygon, in the `(start, end)` plane.
struct Vertex {
  Fixed start;
  Fixed end;
  friend bool operator==(const Vertex&, const Vertex&) = default;
};

/// The vertices of the closure of `w`'s polygon, counter-clockwise in the
/// `(start, end)` plane, without repeats: one for a point, two (ends) for a
/// segment, three to six for a polygon. Every vertex lies on lines `s = c`,
/// `e = c`, `e - s = c` with integer `c`, so vertices are exact. Strictness is
/// ignored (the closure has the same centre of mass). Empty when the closure is empty.
/// Throws InvalidConstraint when `w` is not bounded.
std::vector<Vertex> polygon(const Window& w);

/// A point of the `(start, end)` plane in real coordinates (millionths, as Fixed).
struct Centroid {
  long double start = 0;
  long double end = 0;
};

/// The centre of mass of the polygon with these vertices (in order); a segment's
/// midpoint when the area is zero; the point itself for one vertex. Computed
/// relative to the first vertex in long double, so exact to about 1e-19 of the
/// polygon's width. Throws InvalidConstraint for no vertices.
Centroid centroid(std::span<const Vertex> vertices);

// --- Action instantiation (process 2) --------------------------------------

/// What an executive needs to place one object: where its corners may go, the
/// window of each axis, and the centred box inside.
struct Placement {
  Region region;
  std::array<Window, kMaxDimensions> windows{};
  /// The centred placement of the object alone: as `solve(net, centered)` would
  /// place it if it came first in the order (each axis's window centroid, rounded
  /// as there, with the frame where unbounded). Satisfies every constraint and
  /// extends to a placement of all other objects, unless `exact` is false.
  Box centered;
  bool exact = true;
  std::vector<std::string> notes;
};

/// The placement of `o` for an action that puts it in the scene. Precondition: `o`
/// is an object of `net`. O(D N^2) (one framing closure when an axis is unbounded:
/// O(D N^3)).
Placement instantiate(const Network& net, ObjectId o);

}  // namespace araplus
