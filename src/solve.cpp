// SPDX-License-Identifier: MIT
#include "araplus/solve.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

#include "araplus/anchored.h"
#include "araplus/explain.h"

namespace araplus {
namespace {

// A stand-in for an infinite end of an integer range; sums with coordinates
// (at most ~2^52 after framing) stay far from the int64 limits.
constexpr Fixed kHuge = Fixed::from_millionths(std::int64_t{1} << 61);
// One step of the 1e-6 grid.
constexpr Fixed kTick = Fixed::from_millionths(1);

// Exact products of two coordinates (up to 2^104) and their sums over a hexagon.
__extension__ typedef __int128 Wide;

// --- Stn helpers -----------------------------------------------------------

// A copy of `src` with every bound passed through `f` (same points, same tags).
template <class F>
std::optional<Stn> rebuild(const Stn& src, F f) {
  Stn out(src.size());
  std::vector<Edge> edges;
  edges.reserve(src.edges().size());
  for (const Edge& e : src.edges()) edges.push_back(Edge{e.from, e.to, f(e.bound), e.tag});
  if (!out.add_batch(edges)) return std::nullopt;
  return out;
}

// Grid semantics (edges.h) on the 1e-6 grid: `x < c` becomes `x <= c - 1e-6`.
Bound on_finest_grid(Bound b) { return on_grid(b, kTick); }
// The closure: `x < c` read as `x <= c`.
Bound closed(Bound b) { return b.is_finite() && b.strict() ? Bound::le(b.value()) : b; }

// `S` is an Stn or an AnchoredStn.
template <class S>
Window window_of(const S& stn, PointId s, PointId e) {
  return Window{stn.range(s), stn.range(e),
                Range::from_bounds(stn.distance(e, s), stn.distance(s, e))};
}

// The closed integer range of the grid values in `r` (open ends moved inside).
struct IntRange {
  Fixed lo;
  Fixed hi;
};
IntRange grid_values(const Range& r) {
  return {r.lo.infinite ? -kHuge : r.lo.value + (r.lo.open ? kTick : Fixed()),
          r.hi.infinite ? kHuge : r.hi.value - (r.hi.open ? kTick : Fixed())};
}

std::string point_name(const Network& net, ObjectId o, int axis, Side side) {
  return net.name(o) + "." + axis_name(axis) + (side == Side::start ? "-" : "+");
}

// --- The frame of an unbounded axis ----------------------------------------

struct Frame {
  bool needed = false;
  Fixed lo;
  Fixed hi;
};

// What a frame must span on one Stn: W = [wlo, whi] and the forced separation S.
struct Extent {
  bool needed = false;
  Fixed wlo;
  Fixed whi;
  Fixed separation;
};

// S by every pair of the closed matrix (with the bounds added on top: pins),
// or by one search on the edges.
Fixed separation_of(const AnchoredStn& a) {
  const Stn& stn = a.base();
  Fixed s;
  for (std::size_t q = 1; q < stn.size(); ++q) {  // row by row: the matrix's order
    for (std::size_t p = 1; p < stn.size(); ++p) {
      const Bound b = a.distance(stn.point(q), stn.point(p));  // x_p - x_q <= b
      if (p != q && b.is_finite()) s = std::max(s, -b.value());
    }
  }
  return s;
}
Fixed separation_of(const AnchoredEdges& a) { return a.largest_separation(); }

// Of an axis with nothing added yet: an AnchoredStn or an AnchoredEdges.
template <class A>
Extent extent_of(const A& stn) {
  Extent x;
  for (std::size_t i = 1; i < stn.size(); ++i) {
    const Range r = stn.range(PointId::at(i));
    for (const Limit* l : {&r.lo, &r.hi}) {
      if (l->infinite) {
        x.needed = true;
      } else {
        x.wlo = std::min(x.wlo, l->value);
        x.whi = std::max(x.whi, l->value);
      }
    }
  }
  if (x.needed) x.separation = separation_of(stn);
  return x;
}

// See `solve`: L = W_lo - S - 1, H = W_hi + S + 1.
Frame frame_of(const Extent& x) {
  return {x.needed, x.wlo - x.separation - Fixed(1), x.whi + x.separation + Fixed(1)};
}

// True when `f` is consistent with the Stn of extent `x`: it spans W, strictly
// wider than any forced separation (the proof sketched at `solve`).
bool fits(const Frame& f, const Extent& x) {
  return !x.needed || (f.lo < x.wlo && f.hi > x.whi && f.hi - f.lo > x.separation);
}

// The frame's edges for the unbounded points of `stn` (axis `axis` of `net`,
// nothing added yet), and a note naming them.
template <class A>
std::vector<Edge> frame_edges(const A& stn, const Network& net, int axis, const Frame& f,
                              std::vector<std::string>* notes) {
  std::vector<Edge> edges;
  std::string names;
  const PointId origin = PointId::at(0);
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    const ObjectId o = net.object(i);
    for (Side side : {Side::start, Side::end}) {
      const PointId p = net.point(o, axis, side);
      const Range r = stn.range(p);
      if (!r.lo.infinite && !r.hi.infinite) continue;
      if (r.lo.infinite) edges.push_back(Edge{p, origin, Bound::le(-f.lo), Stn::kInternal});
      if (r.hi.infinite) edges.push_back(Edge{origin, p, Bound::le(f.hi), Stn::kInternal});
      names += (names.empty() ? "" : ", ") + point_name(net, o, axis, side);
    }
  }
  if (notes && !edges.empty()) {
    notes->push_back(std::string(1, axis_name(axis)) + " axis: unbounded points framed to [" +
                     format_fixed(f.lo) + "," + format_fixed(f.hi) + "]: " + names);
  }
  return edges;
}

// One edge at a time: a failure is an internal error, so the all-or-nothing
// `add(span)` and its copy of the bounds are not needed.
void must_add(AnchoredStn& stn, std::span<const Edge> edges) {
  for (const Edge& e : edges) {
    if (!stn.add(e)) throw Error("internal error: a placement the closure admits was rejected");
  }
}
// On the edges, a batch is one search (a frame over a chain: one pass, not one per point).
void must_add(AnchoredEdges& stn, std::span<const Edge> edges) {
  if (!stn.add(edges)) throw Error("internal error: a placement the closure admits was rejected");
}

Wide cross(const Vertex& o, const Vertex& a, const Vertex& b) {
  return static_cast<Wide>((a.start - o.start).millionths()) * (b.end - o.end).millionths() -
         static_cast<Wide>((a.end - o.end).millionths()) * (b.start - o.start).millionths();
}

// --- Window polygons ---------------------------------------------------------

// The vertices of a polygon in `polygon`, without allocating: a box has 4, and
// each of the two clips adds at most one (a convex polygon cut by a half-plane).
class Vertices {
 public:
  Vertices() = default;
  Vertices(std::initializer_list<Vertex> vs) {
    for (const Vertex& v : vs) push_back(v);
  }
  void push_back(const Vertex& v) { v_[n_++] = v; }
  void clear() { n_ = 0; }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  const Vertex& operator[](std::size_t i) const { return v_[i]; }
  const Vertex& back() const { return v_[n_ - 1]; }
  const Vertex& front() const { return v_[0]; }
  void pop_back() { --n_; }
  void erase(std::size_t i) {
    std::copy(v_.begin() + static_cast<std::ptrdiff_t>(i + 1),
              v_.begin() + static_cast<std::ptrdiff_t>(n_),
              v_.begin() + static_cast<std::ptrdiff_t>(i));
    --n_;
  }
  const Vertex* begin() const { return v_.data(); }
  const Vertex* end() const { return v_.data() + n_; }
  operator std::span<const Vertex>() const { return {v_.data(), n_}; }

 private:
  std::array<Vertex, 8> v_;
  std::size_t n_ = 0;
};

// Sutherland-Hodgman: `from` cut by `sign * (e - s - k) >= 0`, into `into`.
// Every edge is horizontal, vertical or parallel to the line (never crossing
// it), so cuts are exact.
void clip(const Vertices& from, Fixed k, int sign, Vertices& into) {
  auto inside = [&](const Vertex& v) { return sign * (v.end - v.start - k) >= Fixed(); };
  auto cut = [&](const Vertex& p, const Vertex& q) {
    return p.end == q.end ? Vertex{p.end - k, p.end} : Vertex{p.start, p.start + k};
  };
  into.clear();
  const std::size_t n = from.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex& p = from[i];
    const Vertex& q = from[i + 1 == n ? 0 : i + 1];
    if (inside(q)) {
      if (!inside(p)) into.push_back(cut(p, q));
      into.push_back(q);
    } else if (inside(p)) {
      into.push_back(cut(p, q));
    }
  }
}

// `polygon(w)` into `out`, without allocating (the centring's windows).
void polygon_of(const Window& w, Vertices& out) {
  out.clear();
  if (!w.bounded()) throw InvalidConstraint("the window of an unbounded interval has no polygon");
  const Fixed a = w.start.lo.value, b = w.start.hi.value, c = w.end.lo.value, d = w.end.hi.value;
  if (a > b || c > d) return;
  if (a == b && c == d) {  // an exact interval: the clips keep the point or nothing
    const Fixed l = c - a;
    if ((w.length.lo.infinite || l >= w.length.lo.value) &&
        (w.length.hi.infinite || l <= w.length.hi.value)) {
      out.push_back({a, c});
    }
    return;
  }
  Vertices box{{a, c}, {b, c}, {b, d}, {a, d}}, other;
  const Vertices* poly = &box;  // the box, then each cut of it
  if (!w.length.lo.infinite) {
    clip(box, w.length.lo.value, 1, other);
    poly = &other;
  }
  if (!w.length.hi.infinite && !poly->empty()) {
    Vertices& into = poly == &box ? other : box;
    clip(*poly, w.length.hi.value, -1, into);
    poly = &into;
  }
  if (poly->empty()) return;
  // Repeats and collinear vertices out; a zero-area polygon becomes its two ends.
  Wide area2 = 0;
  for (std::size_t i = 1; i + 1 < poly->size(); ++i) {
    area2 += cross((*poly)[0], (*poly)[i], (*poly)[i + 1]);
  }
  if (area2 == 0) {
    const auto [lo, hi] = std::minmax_element(poly->begin(), poly->end(), [](auto& x, auto& y) {
      return std::pair(x.start, x.end) < std::pair(y.start, y.end);
    });
    out.push_back(*lo);
    if (*lo != *hi) out.push_back(*hi);
    return;
  }
  for (const Vertex& v : *poly) {
    if (out.empty() || out.back() != v) out.push_back(v);
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  for (bool removed = true; removed && out.size() > 3;) {
    removed = false;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Vertex& prev = out[(i + out.size() - 1) % out.size()];
      if (cross(prev, out[i], out[(i + 1) % out.size()]) == 0) {
        out.erase(i);
        removed = true;
        break;
      }
    }
  }
}

// The centroid of `poly` rounded to the grid. A single vertex is its own: the
// centroid's long double holds it exactly, so the rounding gives it back.
Vertex rounded_centroid(const Vertices& poly) {
  if (poly.size() == 1) return poly[0];
  const Centroid c = centroid(poly);
  return {Fixed::from_millionths(std::llroundl(c.start)),
          Fixed::from_millionths(std::llroundl(c.end))};
}

// --- Centring one axis -----------------------------------------------------

// The edges that fix `s` at `sv` and `e` at `ev` against the origin `o`.
std::array<Edge, 4> fix_edges(PointId s, Fixed sv, PointId e, Fixed ev) {
  const PointId o = PointId::at(0);
  return {Edge{o, s, Bound::le(sv), Stn::kInternal}, Edge{s, o, Bound::le(-sv), Stn::kInternal},
          Edge{o, e, Bound::le(ev), Stn::kInternal}, Edge{e, o, Bound::le(-ev), Stn::kInternal}};
}

// The strict constraints of `net` on `axis` that `boxes` meets only with equality
// (or violates), described for a note.
std::string strict_ties(const Network& net, int axis, const std::vector<Box>& boxes) {
  auto value = [&](PointId p) -> Fixed {
    if (p.index() == 0) return Fixed();
    const Box& b = boxes[(p.index() - 1) / 2];
    return (p.index() - 1) % 2 == 0 ? b.start[axis] : b.end[axis];
  };
  std::vector<std::uint32_t> tags;
  bool length = false;
  for (const Edge& e : net.edges(axis)) {
    if (e.bound.is_infinite()) continue;
    const Fixed d = value(e.to) - value(e.from);
    if (d > e.bound.value() || (d == e.bound.value() && e.bound.strict())) {
      if (e.tag == Stn::kInternal) {
        length = true;
      } else if (std::find(tags.begin(), tags.end(), e.tag) == tags.end()) {
        tags.push_back(e.tag);
      }
    }
  }
  // In the order kept, which is the ids' order; only these unpacked.
  std::sort(tags.begin(), tags.end());
  std::string out;
  for (const std::uint32_t tag : tags) {
    const std::optional<Constraint> c = net.find(ConstraintId::from_tag(tag));
    if (!c) continue;
    out += out.empty() ? "" : "; ";
    if (c->source) {
      out += "line " + std::to_string(c->source->line) + ": " + c->source->text;
    } else {
      out += "constraint " + std::to_string(tag);
    }
  }
  if (length) out += std::string(out.empty() ? "" : "; ") + "the positive length of an interval";
  return out;
}

// Whether fixing the interval of window `w` at `(sv, ev)` leaves its network
// consistent: a closed network is decomposable, so exactly when the values meet
// the bounds among the two points and the origin, which are the window's.
bool admits(const Window& w, Fixed sv, Fixed ev) {
  return w.start.contains(sv) && w.end.contains(ev) && w.length.contains(ev - sv);
}

// Whether the interval of window `w` is fixed at `(sv, ev)` already (both ends
// closed points there): then the fix's edges are the bounds it has, and adding
// them changes nothing.
bool fixed_at(const Window& w, Fixed sv, Fixed ev) {
  auto at = [](const Range& r, Fixed v) {
    return !r.lo.infinite && !r.hi.infinite && !r.lo.open && !r.hi.open && r.lo.value == v &&
           r.hi.value == v;
  };
  return at(w.start, sv) && at(w.end, ev);
}

// The placement of `centre_axis` without its grid copy: each rounded centroid
// fixed on the network itself (`shape`, nothing added yet) while the network
// accepts the fix (strict bounds held strictly). Where this completes it is what
// `centre_axis` writes: the values are a placement on the grid, so each fix kept
// the grid copy consistent, and the grid copy's clamps leave a fix it admits as
// it is. Spares the grid copy's closure. Returns false, having written nothing
// that counts, at the first fix refused (a window thinner than the grid, a
// strict chain the rounding broke), where the grid copy must decide.
template <class A>
bool centre_on_network(A shape, const Network& net, int axis, std::span<const ObjectId> order,
                       std::vector<Box>& boxes, std::vector<std::string>& notes) {
  // The grid copy's extent fits the network's frame: its ranges lie inside the
  // network's, its separations exceed them by less than N ticks, and the frame
  // leaves one unit of room. Beyond 10^6 points that last step could fail.
  if (shape.size() >= 1'000'000) return false;
  std::vector<std::string> framed;
  const Frame f = frame_of(extent_of(shape));
  if (f.needed) must_add(shape, frame_edges(shape, net, axis, f, &framed));
  Vertices poly;
  for (ObjectId o : order) {
    const PointId s = net.point(o, axis, Side::start), e = net.point(o, axis, Side::end);
    const Window w = window_of(shape, s, e);
    polygon_of(w, poly);
    const Vertex c = rounded_centroid(poly);
    const Fixed sv = c.start, ev = c.end;
    if (!fixed_at(w, sv, ev)) {
      if (!admits(w, sv, ev)) return false;
      must_add(shape, fix_edges(s, sv, e, ev));
    }
    boxes[o.index()].start[axis] = sv;
    boxes[o.index()].end[axis] = ev;
  }
  notes.insert(notes.end(), framed.begin(), framed.end());
  return true;
}

// The loop of `centre_axis`: `shape` gives the windows, `admit` (when given, the
// grid copy) the grid points that may be chosen; both have nothing added yet.
// Frames and fixes are bounds against the origin added on top.
template <class A>
void centre_loop(A& shape, A* admit, const Network& net, int axis, std::span<const ObjectId> order,
                 std::vector<Box>& boxes, std::vector<std::string>& notes) {
  // The frame of the network itself; the grid copy's bounds and separations differ
  // by at most one millionth per edge of a path, far inside the frame's margin of
  // one unit, but the frame is widened if they do not fit.
  Frame f = frame_of(extent_of(shape));
  if (admit) {
    const Extent g = extent_of(*admit);
    if (!fits(f, g)) {
      const Frame fg = frame_of(g);
      f.lo = std::min(f.lo, fg.lo);
      f.hi = std::max(f.hi, fg.hi);
    }
  }
  if (f.needed) {
    const std::vector<Edge> edges = frame_edges(shape, net, axis, f, &notes);
    must_add(shape, edges);
    if (admit) must_add(*admit, edges);
  }
  const A& chooser = admit ? *admit : shape;
  Vertices poly;
  for (ObjectId o : order) {
    const PointId s = net.point(o, axis, Side::start), e = net.point(o, axis, Side::end);
    polygon_of(window_of(shape, s, e), poly);
    const Vertex c = rounded_centroid(poly);
    const Window g = window_of(chooser, s, e);
    const IntRange gs = grid_values(g.start), ge = grid_values(g.end), gl = grid_values(g.length);
    const Fixed s_lo = std::max(gs.lo, ge.lo - gl.hi), s_hi = std::min(gs.hi, ge.hi - gl.lo);
    const Fixed sv = std::clamp(c.start, s_lo, s_hi);
    const Fixed e_lo = std::max(ge.lo, sv + gl.lo), e_hi = std::min(ge.hi, sv + gl.hi);
    const Fixed ev = std::clamp(c.end, e_lo, e_hi);
    const std::array<Edge, 4> fix = fix_edges(s, sv, e, ev);
    must_add(shape, fix);
    if (admit) must_add(*admit, fix);
    boxes[o.index()].start[axis] = sv;
    boxes[o.index()].end[axis] = ev;
  }
}

// The pins of one axis (`solve_pinned`): bounds against the origin, and the
// closed axis with them added when its test that they fit made it.
struct AxisPins {
  std::span<const Edge> edges;
  const AnchoredStn* on_axis = nullptr;
};

// Fixes the objects of `order` on `axis` at their window centroids, one after the
// other; writes their coordinates into `boxes`. Returns false when the axis has no
// placement on the grid (then the closed network is used; see `solve`).
// `pins`: bounds against the origin (non-strict, admitted by the closed axis)
// added first, on every copy, as if they were edges of the network.
bool centre_on_matrix(const Network& net, int axis, std::span<const ObjectId> order,
                      std::vector<Box>& boxes, std::vector<std::string>& notes,
                      const AxisPins& pins) {
  const Stn& original = net.axis(axis);
  auto anchored = [&](const Stn& base) {
    if (&base == &original && pins.on_axis) return AnchoredStn(*pins.on_axis);
    AnchoredStn out(base);
    must_add(out, pins.edges);
    return out;
  };
  if (net.grid() == Fixed() &&
      centre_on_network(anchored(original), net, axis, order, boxes, notes)) {
    return true;
  }
  // Both copies are closed once; frames and fixes are added on top in O(N)
  // each (AnchoredStn), so the loop costs O(n N) after the closures.
  std::optional<Stn> admit_base, closed_base;
  std::optional<AnchoredStn> admit;
  const Stn* shape_base = &original;
  bool on_grid_ok = true;
  if (net.grid() == Fixed()) {
    admit_base = rebuild(original, on_finest_grid);
    // The grid copy of the network with the pins: none when they leave it no room.
    if (admit_base && !admit.emplace(*admit_base).add(pins.edges)) admit.reset();
    if (!admit) {
      on_grid_ok = false;
      closed_base = rebuild(original, closed);
      shape_base = &*closed_base;
    }
  }
  AnchoredStn shape = anchored(*shape_base);
  centre_loop(shape, admit ? &*admit : nullptr, net, axis, order, boxes, notes);
  return on_grid_ok;
}

// The same on the axis's edges: every window and fix by searches that visit
// what the windows read (AnchoredEdges), in memory linear in the edges.
bool centre_on_edges(const Network& net, int axis, std::span<const ObjectId> order,
                     std::vector<Box>& boxes, std::vector<std::string>& notes) {
  const std::span<const Edge> edges = net.edges(axis);
  const std::size_t n = net.potentials(axis).size();
  auto network = [&] { return AnchoredEdges(edges, n, net.potentials(axis)); };
  if (net.grid() == Fixed() && centre_on_network(network(), net, axis, order, boxes, notes)) {
    return true;
  }
  auto copy = [&](auto f) {
    std::vector<Edge> out;
    out.reserve(edges.size());
    for (const Edge& e : edges) out.push_back(Edge{e.from, e.to, f(e.bound), e.tag});
    return AnchoredEdges::of(out, n);
  };
  if (net.grid() != Fixed()) {
    AnchoredEdges shape = network();
    centre_loop<AnchoredEdges>(shape, nullptr, net, axis, order, boxes, notes);
    return true;
  }
  std::optional<AnchoredEdges> admit = copy(on_finest_grid);
  if (admit) {
    AnchoredEdges shape = network();
    centre_loop(shape, &*admit, net, axis, order, boxes, notes);
    return true;
  }
  std::optional<AnchoredEdges> shape = copy(closed);
  if (!shape) throw Error("internal error: the closure of a consistent axis is inconsistent");
  centre_loop<AnchoredEdges>(*shape, nullptr, net, axis, order, boxes, notes);
  return false;
}

// `pins` as centre_on_matrix takes them: only on an axis whose matrix is built.
bool centre_axis(const Network& net, int axis, std::span<const ObjectId> order,
                 std::vector<Box>& boxes, std::vector<std::string>& notes,
                 const AxisPins& pins = {}) {
  if (!solves_on_edges(net, axis)) return centre_on_matrix(net, axis, order, boxes, notes, pins);
  assert(pins.edges.empty());
  return centre_on_edges(net, axis, order, boxes, notes);
}

// The centred placement of `solve`, each axis with its `pins` (none: empty).
Solution centred(const Network& net, std::span<const AxisPins> pins) {
  Solution sol;
  sol.method = Method::centered;
  sol.boxes.resize(net.object_count());
  sol.order = centering_order(net);
  for (int a = 0; a < net.dimensions(); ++a) {
    if (!centre_axis(net, a, sol.order, sol.boxes, sol.notes,
                     pins.empty() ? AxisPins{} : pins[a])) {
      sol.exact = false;
      sol.notes.push_back(std::string(1, axis_name(a)) +
                          " axis: no placement on the 1e-6 grid satisfies every strict "
                          "constraint (a gap must be positive but below 1e-6); centred on the "
                          "closed network instead, meeting with equality: " +
                          strict_ties(net, a, sol.boxes));
    }
  }
  return sol;
}

// Every point of `stn` (nothing added yet) at its lower or upper bound, framed.
template <class A>
void extreme_axis(A stn, const Network& net, int a, bool lower, Solution& sol) {
  const Frame f = frame_of(extent_of(stn));
  if (f.needed) must_add(stn, frame_edges(stn, net, a, f, &sol.notes));
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    const ObjectId o = net.object(i);
    for (Side side : {Side::start, Side::end}) {
      const Range r = stn.range(net.point(o, a, side));
      const Limit& l = lower ? r.lo : r.hi;
      (side == Side::start ? sol.boxes[i].start : sol.boxes[i].end)[a] = l.value;
      if (l.open) {
        sol.exact = false;
        sol.notes.push_back(point_name(net, o, a, side) + " = " + format_fixed(l.value) +
                            " is the " + (lower ? "infimum" : "supremum") + " of " + r.to_string() +
                            ", not attainable");
      }
    }
  }
}

}  // namespace

std::string to_string(Method m) {
  switch (m) {
    case Method::lower:
      return "lower";
    case Method::upper:
      return "upper";
    case Method::centered:
      return "centered";
  }
  return "centered";
}

// The closure costs about N^3, the searches about N (e + N) log2 N times a constant
// measured with BM_SolveFresh (bench/RESULTS.md): 4, which on the random family
// (e about 5.2 N) picks the edges from about 100 objects (200 points) on.
bool solves_on_edges(const Network& net, int axis) {
  net.check_axis(axis);
  if (net.is_closed(axis)) return false;
  const double n = static_cast<double>(net.potentials(axis).size());
  const double e = static_cast<double>(net.edges(axis).size());
  return 4 * (e + n) * std::log2(std::max(n, 2.0)) < n * n;
}

std::vector<ObjectId> centering_order(const Network& net) {
  std::vector<ObjectId> order;
  order.reserve(net.object_count());
  for (bool fixed : {true, false}) {
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      if (net.is_fixed(net.object(i)) == fixed) order.push_back(net.object(i));
    }
  }
  return order;
}

Solution solve(const Network& net, Method method) {
  if (method == Method::centered) return centred(net, {});
  Solution sol;
  sol.method = method;
  sol.boxes.resize(net.object_count());
  const bool lower = method == Method::lower;
  for (int a = 0; a < net.dimensions(); ++a) {
    if (solves_on_edges(net, a)) {
      extreme_axis(AnchoredEdges(net.edges(a), net.potentials(a).size(), net.potentials(a)), net, a,
                   lower, sol);
    } else {
      extreme_axis(AnchoredStn(net.axis(a)), net, a, lower, sol);
    }
  }
  return sol;
}

Region region(const Network& net, ObjectId o) {
  Region r;
  for (int a = 0; a < net.dimensions(); ++a) {
    r.lower[a] = net.range(o, a, Side::start);
    r.upper[a] = net.range(o, a, Side::end);
  }
  return r;
}

bool Window::bounded() const {
  return !start.lo.infinite && !start.hi.infinite && !end.lo.infinite && !end.hi.infinite;
}

Window window(const Network& net, ObjectId o, int axis) {
  return Window{net.range(o, axis, Side::start), net.range(o, axis, Side::end),
                net.length(o, axis)};
}

std::vector<Vertex> polygon(const Window& w) {
  Vertices v;
  polygon_of(w, v);
  return std::vector<Vertex>(v.begin(), v.end());
}

Centroid centroid(std::span<const Vertex> v) {
  if (v.empty()) throw InvalidConstraint("the centre of mass of an empty polygon");
  const Vertex& o = v[0];
  Wide area2 = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) area2 += cross(o, v[i], v[i + 1]);
  if (area2 == 0) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end(), [](auto& x, auto& y) {
      return std::pair(x.start, x.end) < std::pair(y.start, y.end);
    });
    return {(static_cast<long double>(lo->start.millionths()) + hi->start.millionths()) / 2,
            (static_cast<long double>(lo->end.millionths()) + hi->end.millionths()) / 2};
  }
  // Triangles fanned from the first vertex: the area-weighted mean of their centroids.
  long double sx = 0, sy = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const long double w = static_cast<long double>(cross(o, v[i], v[i + 1]));
    sx += w * (static_cast<long double>((v[i].start - o.start).millionths()) +
               (v[i + 1].start - o.start).millionths());
    sy += w * (static_cast<long double>((v[i].end - o.end).millionths()) +
               (v[i + 1].end - o.end).millionths());
  }
  const long double a3 = 3 * static_cast<long double>(area2);
  return {o.start.millionths() + sx / a3, o.end.millionths() + sy / a3};
}

std::optional<Stn> detail::grid_copy(const Network& net, int axis) {
  const Stn& src = net.axis(axis);
  if (net.grid() > Fixed()) return src;
  return rebuild(src, on_finest_grid);
}

namespace {

// The least path weights of the grid copy of an axis from one point, or from
// all at once, without its closure: a label-correcting queue over its edges as
// adjacency rows, in millionths. Exact: every label stored is the weight of a
// simple path (a shorter walk through a cycle would need the cycle negative),
// so a label set through as many arcs as points, or below the negated sum of
// all weights, proves a negative cycle; and the labels stay within 64 bits.
// Johnson's method (johnson.h) would give the same rows, but its potentials,
// 128-bit arcs and heaps cost the paper's scene 35,000 instructions more than
// this queue (442,000 against 407,000 an iteration): its axes have 15 points.
class GridSearch {
 public:
  static constexpr std::int64_t kNoPath = std::numeric_limits<std::int64_t>::max();

  // `edges` over `n` points, their bounds read on the grid.
  GridSearch(std::span<const Edge> edges, std::size_t n)
      : n_(static_cast<std::uint32_t>(n)), node_(n + 1), queue_(n) {
    for (const Edge& e : edges) {
      const Bound b = on_finest_grid(e.bound);
      if (b.is_infinite()) continue;
      ++node_[e.from.index() + 1].first;
      magnitudes_ += magnitude(b);
    }
    for (std::size_t i = 0; i < n; ++i) node_[i + 1].first += node_[i].first;
    arc_.resize(node_[n].first);
    for (const Edge& e : edges) {
      const Bound b = on_finest_grid(e.bound);
      if (b.is_infinite()) continue;
      const std::int64_t w = b.value().millionths();
      floor_ -= w < 0 ? -w : w;
      arc_[node_[e.from.index()].first++] = Arc{e.to.index(), w};
    }
    for (std::size_t i = n; i > 0; --i) node_[i].first = node_[i - 1].first;  // rows back
    node_[0].first = 0;
  }
  // The sum of the magnitudes of the edges (each pair's tightest counted by a
  // Stn's guard is among them). Precondition of the searches: at most
  // kMaxMagnitudeSum.
  Wide magnitudes() const { return magnitudes_; }
  // From every point at weight 0 (a virtual source): false on a negative cycle.
  bool from_all() {
    for (std::uint32_t v = 0; v < n_; ++v) start(v);
    return run();
  }
  // From `s` alone. Precondition: no negative cycle.
  void from(std::uint32_t s) {
    for (std::uint32_t v = 0; v < n_; ++v) node_[v].label = kNoPath;
    start(s);
    [[maybe_unused]] const bool ok = run();
    assert(ok);
  }
  std::int64_t label(std::uint32_t v) const { return node_[v].label; }

 private:
  struct Node {
    std::int64_t label = 0;
    std::uint32_t first = 0;  // its row of arc_
    std::uint32_t arcs = 0;   // of the path that set the label
    bool queued = false;
  };
  struct Arc {
    std::uint32_t to;
    std::int64_t w;
  };
  void start(std::uint32_t v) {
    node_[v].label = 0;
    node_[v].arcs = 0;
    push(v);
  }
  void push(std::uint32_t v) {
    node_[v].queued = true;
    std::size_t tail = head_ + size_++;
    if (tail >= n_) tail -= n_;
    queue_[tail] = v;
  }
  bool run() {
    Node* const node = node_.data();
    const Arc* const arc = arc_.data();
    while (size_ > 0) {
      const std::uint32_t u = queue_[head_];
      if (++head_ == n_) head_ = 0;
      --size_;
      node[u].queued = false;
      const std::int64_t label = node[u].label;
      const std::uint32_t arcs = node[u].arcs + 1;
      const Arc* const end = arc + node[u + 1].first;
      for (const Arc* a = arc + node[u].first; a != end; ++a) {
        const std::int64_t d = label + a->w;
        Node& to = node[a->to];
        if (d >= to.label) continue;
        if (arcs >= n_ || d < floor_) {  // not a simple path
          size_ = 0;
          return false;
        }
        to.label = d;
        to.arcs = arcs;
        if (!to.queued) push(a->to);
      }
    }
    return true;
  }

  std::uint32_t n_;
  std::vector<Node> node_;  // n + 1: the last closes the rows
  std::vector<Arc> arc_;
  std::vector<std::uint32_t> queue_;  // a ring: each point queued once at a time
  std::size_t head_ = 0, size_ = 0;
  Wide magnitudes_ = 0;
  std::int64_t floor_ = 0;  // the negated sum of |weight|: below any simple path
};

// True when the grid copy of `stn` (closed) is consistent because every cycle
// through a strict edge has a sum of at least N millionths (N points): a simple
// cycle has at most N edges, so reading each strict one a millionth tighter
// leaves it non-negative. The sum through `u -> v` is at least its bound plus
// d(v, u). Cycles without a strict edge are the network's own.
bool grid_surely_consistent(const Stn& stn) {
  const std::int64_t n = static_cast<std::int64_t>(stn.size());
  for (const Edge& e : stn.edges()) {
    if (e.bound.is_infinite() || !e.bound.strict()) continue;
    const Bound back = stn.distance(e.to, e.from);
    if (back.is_finite() && (e.bound.value() + back.value()).millionths() < n) return false;
  }
  return true;
}

}  // namespace

bool detail::grid_distances(const Network& net, int axis, std::span<const PointId> points,
                            std::span<Bound> out) {
  const Stn& src = net.axis(axis);
  const std::size_t m = points.size();
  assert(out.size() == m * m);
  auto read = [&](const Stn& stn) {
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < m; ++j) out[i * m + j] = stn.distance(points[i], points[j]);
    }
    return true;
  };
  if (net.grid() > Fixed()) return read(src);
  GridSearch search(src.edges(), src.size());
  // Where the copy's magnitude guard could refuse an edge (ExactRangeError): the copy itself.
  if (search.magnitudes() > static_cast<Wide>(kMaxMagnitudeSum)) {
    const std::optional<Stn> copy = grid_copy(net, axis);
    return copy && read(*copy);
  }
  if (!grid_surely_consistent(src) && !search.from_all()) return false;
  for (std::size_t i = 0; i < m; ++i) {
    search.from(points[i].index());
    for (std::size_t j = 0; j < m; ++j) {
      const std::int64_t d = search.label(points[j].index());
      out[i * m + j] =
          d == GridSearch::kNoPath ? Bound::infinity() : Bound::le(Fixed::from_millionths(d));
    }
  }
  return true;
}

std::optional<Solution> detail::solve_pinned(const Network& net,
                                             std::span<const AtConstraint> pins) {
  const int dims = net.dimensions();
  std::array<std::vector<Edge>, kMaxDimensions> edges;
  for (int a = 0; a < dims; ++a) edges[a].reserve(4 * pins.size());
  for (const AtConstraint& at : pins) {
    const auto metric = net.metric(Constraint{at, std::nullopt});
    for (int a = 0; a < dims; ++a)
      edges[a].insert(edges[a].end(), metric[a].begin(), metric[a].end());
  }
  // Each axis with the pins, kept for the centring to start from. One edge at a
  // time: a refused one changes nothing, and all is dropped then.
  std::array<std::optional<AnchoredStn>, kMaxDimensions> with;
  std::array<AxisPins, kMaxDimensions> axes{};
  for (int a = 0; a < dims; ++a) {
    AnchoredStn& stn = with[a].emplace(net.axis(a));
    for (const Edge& e : edges[a]) {
      if (!stn.add(e)) return std::nullopt;
    }
    axes[a] = AxisPins{edges[a], &stn};
  }
  return centred(net, std::span<const AxisPins>(axes.data(), static_cast<std::size_t>(dims)));
}

Placement instantiate(const Network& net, ObjectId o) {
  Placement p;
  p.region = region(net, o);
  for (int a = 0; a < net.dimensions(); ++a) p.windows[a] = window(net, o, a);
  std::vector<Box> boxes(net.object_count());
  const std::array<ObjectId, 1> order{o};
  for (int a = 0; a < net.dimensions(); ++a) {
    if (!centre_axis(net, a, order, boxes, p.notes)) {
      p.exact = false;
      p.notes.push_back(std::string(1, axis_name(a)) +
                        " axis: no placement on the 1e-6 grid satisfies every strict constraint; "
                        "centred on the closed network instead");
    }
  }
  p.centered = boxes[o.index()];
  return p;
}

}  // namespace araplus
