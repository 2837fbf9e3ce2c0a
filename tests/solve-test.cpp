// SPDX-License-Identifier: MIT
// Tests of solution extraction: window polygons and centroids computed by hand,
// the frame of unbounded axes, rounding to the grid, the paper's cup, and on
// 1200 random consistent networks every method's placement checked against the
// constraints by a checker of its own (its own atom and slot tables, evaluated on
// the numbers; nothing of the network's metric translation).
#include "araplus/solve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "araplus/reader.h"

namespace araplus {
namespace {

constexpr Fixed U = Fixed(1);  // one unit
constexpr Fixed M(std::int64_t m) { return Fixed::from_millionths(m); }

Range closed(double lo, double hi) {
  return Range::closed(fixed_from_double(lo), fixed_from_double(hi));
}
Range at_least(double lo) {
  return Range{Limit::closed(fixed_from_double(lo)), Limit::unbounded()};
}

// A 1-D network of one object with an At on its start and end and a Size.
Network one_interval(Range start, Range end, Range length = Range::positive()) {
  Network net(1);
  const ObjectId a = net.add_object("A");
  AtConstraint at{a, {}, {}};
  at.start[0] = start;
  at.end[0] = end;
  EXPECT_TRUE(net.add(Constraint{at, {}}));
  SizeConstraint size{a, {}};
  size.length[0] = length;
  EXPECT_TRUE(net.add(Constraint{size, {}}));
  return net;
}

// The centroid of A's window, and the centred placement of A; expected values in units.
void expect_centred(const Network& net, long double s, long double e, std::size_t vertices) {
  const ObjectId a = *net.find("A");
  const std::vector<Vertex> poly = polygon(window(net, a, 0));
  EXPECT_EQ(poly.size(), vertices);
  const Centroid c = centroid(poly);
  EXPECT_NEAR(static_cast<double>(c.start), static_cast<double>(s * kScale), 1e-6);
  EXPECT_NEAR(static_cast<double>(c.end), static_cast<double>(e * kScale), 1e-6);
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  EXPECT_EQ(sol.boxes[a.index()].start[0], Fixed::from_millionths(std::llroundl(s * kScale)));
  EXPECT_EQ(sol.boxes[a.index()].end[0], Fixed::from_millionths(std::llroundl(e * kScale)));
}

// --- Centroids computed by hand ----------------------------------------------

TEST(Centred, TriangleWindow) {
  // Start and end in [0,6], e > s: the triangle (0,0), (6,6), (0,6); centroid the
  // mean of the vertices.
  expect_centred(one_interval(closed(0, 6), closed(0, 6)), 2, 4, 3);
}

TEST(Centred, QuadrilateralWindow) {
  // s in [0,4], e in [2,8], e - s >= 2: trapezoid (0,2), (4,6), (4,8), (0,8) =
  // rectangle [0,4]x[6,8] (area 8, centroid (2,7)) + triangle (0,2),(4,6),(0,6)
  // (area 8, centroid (4/3, 14/3)): ((2 + 4/3)/2, (7 + 14/3)/2) = (5/3, 35/6).
  expect_centred(one_interval(closed(0, 4), closed(2, 8), at_least(2)), 5.0L / 3, 35.0L / 6, 4);
}

TEST(Centred, PentagonWindow) {
  // s in [0,4], e in [3,7], e > s: the square (area 16, centroid (2,5)) less the
  // corner triangle (3,3),(4,3),(4,4) (area 1/2, centroid (11/3, 10/3)):
  // ((32 - 11/6) / 15.5, (80 - 5/3) / 15.5) = (181/93, 470/93).
  expect_centred(one_interval(closed(0, 4), closed(3, 7)), 181.0L / 93, 470.0L / 93, 5);
}

TEST(Centred, HexagonWindow) {
  // s in [0,4], e in [3,7], 1 <= e - s <= 6: the square less (2,3),(4,3),(4,5)
  // (area 2, centroid (10/3, 11/3)) and (0,6),(0,7),(1,7) (area 1/2, centroid
  // (1/3, 20/3)): ((32 - 20/3 - 1/6) / 13.5, (80 - 22/3 - 10/3) / 13.5) = (151/81, 416/81).
  expect_centred(one_interval(closed(0, 4), closed(3, 7), closed(1, 6)), 151.0L / 81, 416.0L / 81,
                 6);
}

TEST(Centred, SegmentWindow) {
  // Length exactly 2, start in [0,4]: the segment (0,2)-(4,6), midpoint (2,4).
  expect_centred(one_interval(closed(0, 4), Range::all(), closed(2, 2)), 2, 4, 2);
  // End exactly 5, start in [0,4]: the segment (0,5)-(4,5), midpoint (2,5).
  expect_centred(one_interval(closed(0, 4), closed(5, 5)), 2, 5, 2);
}

TEST(Centred, PointWindow) { expect_centred(one_interval(closed(3, 3), closed(8, 8)), 3, 8, 1); }

TEST(Centred, PolygonVerticesAreExactAndCounterClockwise) {
  const Window w{closed(0, 4), closed(3, 7), closed(1, 6)};
  const std::vector<Vertex> expected{{2 * U, 3 * U}, {4 * U, 5 * U},   {4 * U, 7 * U},
                                     {1 * U, 7 * U}, {Fixed(), 6 * U}, {Fixed(), 3 * U}};
  std::vector<Vertex> got = polygon(w);
  // Same cycle, up to the starting vertex.
  ASSERT_EQ(got.size(), expected.size());
  std::rotate(got.begin(), std::find(got.begin(), got.end(), expected[0]), got.end());
  EXPECT_EQ(got, expected);
  EXPECT_TRUE(polygon(Window{closed(5, 6), closed(0, 1), Range::positive()}).empty());
  EXPECT_THROW(polygon(Window{at_least(0), closed(0, 1), Range::positive()}), InvalidConstraint);
  EXPECT_THROW(centroid(std::vector<Vertex>{}), InvalidConstraint);
}

// An exact interval's window is its point when the lengths' closure admits
// its length (strictness ignored, as for every polygon), else empty.
TEST(Centred, PolygonOfAPointWindow) {
  const Range p3 = closed(3, 3), p8 = closed(8, 8);
  const std::vector<Vertex> point{{3 * U, 8 * U}};
  EXPECT_EQ(polygon(Window{p3, p8, Range::positive()}), point);
  EXPECT_EQ(polygon(Window{p3, p8, closed(5, 5)}), point);
  EXPECT_EQ(polygon(Window{p3, p8, Range{Limit::opened(5 * U), Limit::opened(5 * U)}}), point);
  EXPECT_EQ(polygon(Window{p3, p8, Range{Limit::unbounded(), Limit::closed(5 * U)}}), point);
  EXPECT_TRUE(polygon(Window{p3, p8, closed(6, 7)}).empty());
  EXPECT_TRUE(polygon(Window{p3, p8, closed(1, 4)}).empty());
  EXPECT_TRUE(polygon(Window{p3, p8, Range{Limit::unbounded(), Limit::closed(4 * U)}}).empty());
  EXPECT_TRUE(polygon(Window{p3, p8, Range{Limit::closed(6 * U), Limit::unbounded()}}).empty());
  const std::vector<Vertex> backwards{{8 * U, 3 * U}};  // a negative length, when allowed
  EXPECT_EQ(polygon(Window{p8, p3, Range::all()}), backwards);
  EXPECT_TRUE(polygon(Window{p8, p3, Range::positive()}).empty());
}

// --- The frame of unbounded windows ----------------------------------------

TEST(Frame, FreeIntervalIsCentredInTheUnitFrameAroundTheOrigin) {
  // Nothing bounded: W = [0,0] (the origin), S = 0, frame [-1,1]; the window is
  // the triangle (-1,-1), (1,1), (-1,1) with centroid (-1/3, 1/3).
  Network net(1);
  const ObjectId a = net.add_object("A");
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  EXPECT_EQ(sol.boxes[a.index()].start[0], M(-333333));
  EXPECT_EQ(sol.boxes[a.index()].end[0], M(333333));
  ASSERT_EQ(sol.notes.size(), 1u);
  EXPECT_EQ(sol.notes[0], "x axis: unbounded points framed to [-1,1]: A.x-, A.x+");
  const Solution lo = solve(net, Method::lower), hi = solve(net, Method::upper);
  EXPECT_EQ(lo.boxes[0].start[0], -U);
  EXPECT_FALSE(lo.exact);  // A.x+ > A.x- = -1: its infimum -1 is open
  EXPECT_EQ(hi.boxes[0].end[0], U);
}

TEST(Frame, HalfBoundedWindowIsCutAtTheFrame) {
  // Start >= 10, length in [2,3]: W = [0,12] (origin, 10, 12), S = 2 (the length),
  // frame [-3, 15]. Window: s in [10,13], e in [12,15], 2 <= e - s <= 3: the
  // trapezoid (10,12), (13,15), (12,15), (10,13) between e = s+2 and e = s+3.
  // Split along (10,12)-(12,15): triangle (10,12),(13,15),(12,15) (area 3/2,
  // centroid (35/3, 14)) and (10,12),(12,15),(10,13) (area 1, centroid (32/3, 40/3)):
  // ((35/3 * 3/2 + 32/3) / (5/2), (14 * 3/2 + 40/3) / (5/2)) = (169/15, 206/15).
  Network net = one_interval(at_least(10), Range::all(), closed(2, 3));
  const std::vector<Vertex> framed = polygon(Window{closed(10, 13), closed(12, 15), closed(2, 3)});
  EXPECT_EQ(framed.size(), 4u);
  const Centroid c = centroid(framed);
  EXPECT_NEAR(static_cast<double>(c.start), 169.0 / 15 * kScale, 1e-6);
  EXPECT_NEAR(static_cast<double>(c.end), 206.0 / 15 * kScale, 1e-6);
  const Solution centred = solve(net, Method::centered);
  EXPECT_EQ(centred.boxes[0].start[0], M(11'266'667));
  EXPECT_EQ(centred.boxes[0].end[0], M(13'733'333));
  EXPECT_EQ(centred.notes,
            std::vector<std::string>{"x axis: unbounded points framed to [-3,15]: A.x-, A.x+"});
  const Solution sol = solve(net, Method::upper);
  EXPECT_TRUE(sol.exact);
  EXPECT_EQ(sol.boxes[0].start[0], 13 * U);
  EXPECT_EQ(sol.boxes[0].end[0], 15 * U);
}

TEST(Frame, ForcedSeparationWidensTheFrame) {
  // A before B with a gap of at least 1000, both free: S >= 1000, so the frame
  // holds both and the centred placement keeps the gap.
  Network net(1);
  const ObjectId a = net.add_object("A"), b = net.add_object("B");
  BoxRelation r{a, b, {}};
  r.axes[0] = AxisRelation::atom(Atom::b, {at_least(1000), {}, {}});
  ASSERT_TRUE(net.add(Constraint{r, {}}));
  for (Method m : {Method::lower, Method::upper, Method::centered}) {
    const Solution sol = solve(net, m);
    EXPECT_GE(sol.boxes[b.index()].start[0] - sol.boxes[a.index()].end[0], 1000 * U);
  }
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  EXPECT_LT(sol.boxes[a.index()].start[0], sol.boxes[a.index()].end[0]);
  EXPECT_LT(sol.boxes[b.index()].start[0], sol.boxes[b.index()].end[0]);
}

// --- Rounding to the grid ------------------------------------------------------

TEST(Grid, RoundingFollowsTheGridNetworkNotJustTheWindow) {
  // X.x- in (0, 3e-6), X.x- < Y.x- < 3e-6. The exact window of X.x- is (0, 3e-6);
  // its centroid rounds to 1e-6 or 2e-6, but only 1e-6 leaves a grid value for Y.
  Network net(1);
  const ObjectId x = net.add_object("X"), y = net.add_object("Y");
  AtConstraint ax{x, {}, {}}, ay{y, {}, {}};
  ax.start[0] = Range{Limit::opened(M(0)), Limit::opened(M(3))};
  ay.start[0] = Range{Limit::unbounded(), Limit::opened(M(3))};
  ASSERT_TRUE(net.add(Constraint{ax, {}}));
  ASSERT_TRUE(net.add(Constraint{ay, {}}));
  BoxRelation r{x, y, {}};
  r.axes[0] = AxisRelation::of(Relation(Atom::b) | Atom::m | Atom::o | Atom::fi | Atom::di);
  ASSERT_TRUE(net.add(Constraint{r, {}}));
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  EXPECT_EQ(sol.boxes[x.index()].start[0], M(1));
  EXPECT_EQ(sol.boxes[y.index()].start[0], M(2));
}

TEST(Grid, ThinnerThanTheGridIsReportedNotHidden) {
  // X.x- in (0, 1e-6): consistent over the reals, no value on the 1e-6 grid.
  SourceLocation where{"scene.ara", 4, 1, "X At[(0,0.000001)][1,1]"};
  Network net(1);
  const ObjectId x = net.add_object("X");
  AtConstraint at{x, {}, {}};
  at.start[0] = Range{Limit::opened(M(0)), Limit::opened(M(1))};
  at.end[0] = closed(1, 1);
  ASSERT_TRUE(net.add(Constraint{at, where}));
  const Solution sol = solve(net, Method::centered);
  EXPECT_FALSE(sol.exact);
  ASSERT_EQ(sol.notes.size(), 1u);
  EXPECT_EQ(sol.notes[0],
            "x axis: no placement on the 1e-6 grid satisfies every strict constraint (a gap must "
            "be positive but below 1e-6); centred on the closed network instead, meeting with "
            "equality: line 4: X At[(0,0.000001)][1,1]");
  EXPECT_EQ(sol.boxes[0].start[0], M(1));  // the centroid 0.5e-6 of [0,1e-6], rounded away from 0
}

TEST(Grid, PinsThatLeaveTheGridNoRoomAreReportedAsTheNetworkWithThem) {
  // Z between X and Y, Y at most 3e-6 past X: on the grid Z fits (X.x+ = 0,
  // Z = [1e-6, 2e-6], Y.x- = 3e-6); pinned at X.x+ = 0 and Y.x- = 1e-6, Z fits
  // over the reals only.
  const Problem p = read_problem(
      "dimensions 1\nobjects X, Y, Z\nX <b(0,0.000003]> Y\nX <b> Z\nZ <b> Y\n", "pins.ara");
  Network net = p.network();
  ASSERT_TRUE(net.add_all(p.constraints));
  (void)net.axis(0);
  ASSERT_TRUE(solve(net, Method::centered).exact);
  AtConstraint x{p.id(0), {}, {}}, y{p.id(1), {}, {}};
  x.end[0] = closed(0, 0);
  y.start[0] = Range::point(M(1));
  const std::vector<AtConstraint> pins{x, y};
  const std::optional<Solution> pinned = detail::solve_pinned(net, pins);
  ASSERT_TRUE(pinned);
  Network with = net;
  ASSERT_TRUE(with.add_all(std::vector<Constraint>{{x, std::nullopt}, {y, std::nullopt}}));
  const Solution expected = solve(with, Method::centered);
  EXPECT_FALSE(expected.exact);
  EXPECT_EQ(pinned->exact, expected.exact);
  EXPECT_EQ(pinned->notes, expected.notes);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(pinned->boxes[i].start[0], expected.boxes[i].start[0]) << i;
    EXPECT_EQ(pinned->boxes[i].end[0], expected.boxes[i].end[0]) << i;
  }
}

TEST(Grid, GridNetworkNeedsNoSecondCopy) {
  Network net(1, M(1));  // strict x < y read as x + 1e-6 <= y
  const ObjectId x = net.add_object("X");
  AtConstraint at{x, {}, {}};
  at.start[0] = Range{Limit::opened(M(0)), Limit::opened(M(4))};
  at.end[0] = closed(3, 3);
  ASSERT_TRUE(net.add(Constraint{at, {}}));
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  EXPECT_EQ(sol.boxes[0].start[0], M(2));  // the centre of [1, 2]
}

// --- Order -------------------------------------------------------------------

TEST(Order, FixedObjectsFirstThenDeclarationOrder) {
  Network net(2);
  const ObjectId a = net.add_object("a"), b = net.add_object("b"), c = net.add_object("c");
  net.set_fixed(c);
  EXPECT_EQ(centering_order(net), (std::vector<ObjectId>{c, a, b}));
  EXPECT_EQ(solve(net, Method::centered).order, (std::vector<ObjectId>{c, a, b}));
}

// --- The paper's scene, the knife's At dropped ---------------------------------

constexpr const char* kCupScene = R"(
Fork  <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Knife <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Cup   <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Fork  <b[10,15], di> Cup
Knife <bi[10,15], di> Cup
Fork  Size[4,8][18,24]
Knife Size[4,8][18,24]
Cup   Size[4,7][4,7]
fork   At[31,31][11,11][37,37][30,30]
table2 At[0,0][0,0][100,100][100,100]
table2 fixed
fork   <eq, eq> Fork
table2 <eq, eq> Table
knife  <eq, eq> Knife
)";

Network cup_scene() {
  const Problem p = read_problem(kCupScene, "cup.ara");
  Network net = p.network();
  EXPECT_TRUE(net.add_all(p.constraints));
  return net;
}

Range range(Limit lo, Limit hi) { return Range{lo, hi}; }
Limit c(std::int64_t v) { return Limit::closed(v * U); }
Limit o(std::int64_t v) { return Limit::opened(v * U); }

TEST(PaperScene, CupWindowsAndRegion) {
  const Network net = cup_scene();
  const ObjectId cup = *net.find("Cup");
  // x: Cup.x- = Fork.x+ + [10,15] = [47,52]; Cup.x+ <= Cup.x- + 7 = 59 and >= 47 + 4.
  const Window x = window(net, cup, 0);
  EXPECT_EQ(x.start, range(c(47), c(52)));
  EXPECT_EQ(x.end, range(c(51), c(59)));
  EXPECT_EQ(x.length, range(c(4), c(7)));
  // y: di puts the cup strictly inside the fork's [11,30]: open at 11 and on the
  // side the fork bounds; the table's [5,20] closes Cup.y- at 20.
  const Window y = window(net, cup, 1);
  EXPECT_EQ(y.start, range(o(11), c(20)));
  EXPECT_EQ(y.end, range(o(15), c(27)));
  EXPECT_EQ(y.length, range(c(4), c(7)));
  const Region r = region(net, cup);
  EXPECT_EQ(r.lower[0], x.start);
  EXPECT_EQ(r.upper[1], y.end);
}

TEST(PaperScene, CupCentredPlacement) {
  const Network net = cup_scene();
  const ObjectId cup = *net.find("Cup");
  // x: the parallelogram (47,51), (52,56), (52,59), (47,54): centroid (49.5, 55).
  // y: the parallelogram (11,15), (20,24), (20,27), (11,18): centroid (15.5, 21).
  const Placement p = instantiate(net, cup);
  EXPECT_TRUE(p.exact);
  EXPECT_EQ(p.centered.start[0], M(49'500'000));
  EXPECT_EQ(p.centered.end[0], 55 * U);
  EXPECT_EQ(p.centered.start[1], M(15'500'000));
  EXPECT_EQ(p.centered.end[1], 21 * U);
  EXPECT_EQ(p.windows[0].start, range(c(47), c(52)));
  // In the full centred solution the knowledge Knife comes first (declared
  // earlier): fixed at y- = 12.5 it narrows the cup's y window to s in (12.5,20],
  // e in (16.5,27]: centroid (16.25, 21.75). x is unchanged.
  const Solution sol = solve(net, Method::centered);
  EXPECT_TRUE(sol.exact);
  const Box& b = sol.boxes[cup.index()];
  EXPECT_EQ(b.start[0], M(49'500'000));
  EXPECT_EQ(b.end[0], 55 * U);
  EXPECT_EQ(b.start[1], M(16'250'000));
  EXPECT_EQ(b.end[1], M(21'750'000));
}

TEST(PaperScene, LowerSolutionExplainsOpenBounds) {
  const Solution sol = solve(cup_scene(), Method::lower);
  EXPECT_FALSE(sol.exact);
  EXPECT_NE(std::find(sol.notes.begin(), sol.notes.end(),
                      "Cup.y- = 11 is the infimum of (11,20], not attainable"),
            sol.notes.end());
}

// --- Random consistent networks against an independent checker -----------------

// Concrete endpoints of A and B on one axis.
struct Pair {
  Fixed a1, a2, b1, b2;
};

// The atom holding between [a1,a2] and [b1,b2], from endpoint comparisons.
Atom which(const Pair& p) {
  const auto [a1, a2, b1, b2] = p;
  if (a2 < b1) return Atom::b;
  if (b2 < a1) return Atom::bi;
  if (a2 == b1) return Atom::m;
  if (b2 == a1) return Atom::mi;
  if (a1 == b1 && a2 == b2) return Atom::eq;
  if (a1 == b1) return a2 < b2 ? Atom::s : Atom::si;
  if (a2 == b2) return a1 < b1 ? Atom::fi : Atom::f;
  if (a1 < b1) return a2 > b2 ? Atom::di : Atom::o;
  return a2 < b2 ? Atom::d : Atom::oi;
}

// The contract's table, written out: the equalities and the gaps of each atom.
struct Meaning {
  std::vector<std::pair<int, int>> equal;  // endpoint indices 0 a1, 1 a2, 2 b1, 3 b2
  std::vector<std::pair<int, int>> gaps;   // (from, to): to - from
};
Meaning meaning(Atom a) {
  switch (a) {
    case Atom::b:
      return {{}, {{1, 2}}};
    case Atom::bi:
      return {{}, {{3, 0}}};
    case Atom::m:
      return {{{1, 2}}, {}};
    case Atom::mi:
      return {{{3, 0}}, {}};
    case Atom::o:
      return {{}, {{0, 2}, {2, 1}, {1, 3}}};
    case Atom::oi:
      return {{}, {{2, 0}, {0, 3}, {3, 1}}};
    case Atom::s:
      return {{{0, 2}}, {{1, 3}}};
    case Atom::si:
      return {{{0, 2}}, {{3, 1}}};
    case Atom::d:
      return {{}, {{2, 0}, {1, 3}}};
    case Atom::di:
      return {{}, {{0, 2}, {3, 1}}};
    case Atom::f:
      return {{{1, 3}}, {{2, 0}}};
    case Atom::fi:
      return {{{1, 3}}, {{0, 2}}};
    case Atom::eq:
      return {{{0, 2}, {1, 3}}, {}};
  }
  return {};
}

bool inside(const Range& r, Fixed x) {
  if (!r.lo.infinite && (x < r.lo.value || (r.lo.open && x == r.lo.value))) return false;
  if (!r.hi.infinite && (x > r.hi.value || (r.hi.open && x == r.hi.value))) return false;
  return true;
}

// How many constraints (and positive lengths) `boxes` violates.
int violations(const Network& net, const std::vector<Box>& boxes) {
  int bad = 0;
  const int dims = net.dimensions();
  for (const Box& b : boxes) {
    for (int a = 0; a < dims; ++a) bad += b.start[a] < b.end[a] ? 0 : 1;
  }
  for (const auto& entry : net.constraints()) {
    const auto& what = entry.constraint.what;
    bool ok = true;
    if (const auto* r = std::get_if<BoxRelation>(&what)) {
      const Box &A = boxes[r->a.index()], &B = boxes[r->b.index()];
      for (int a = 0; a < dims; ++a) {
        const Pair p{A.start[a], A.end[a], B.start[a], B.end[a]};
        const AxisRelation& ar = r->axes[a];
        if (!ar.bounded) {
          ok = ok && ar.relation.contains(which(p));
          continue;
        }
        const Fixed v[4] = {p.a1, p.a2, p.b1, p.b2};
        const Meaning m = meaning(ar.relation.atom());
        for (auto [x, y] : m.equal) ok = ok && v[x] == v[y];
        for (std::size_t k = 0; k < m.gaps.size(); ++k) {
          ok = ok && inside(ar.slots[k], v[m.gaps[k].second] - v[m.gaps[k].first]);
        }
      }
    } else if (const auto* s = std::get_if<SizeConstraint>(&what)) {
      const Box& A = boxes[s->object.index()];
      for (int a = 0; a < dims; ++a) ok = ok && inside(s->length[a], A.end[a] - A.start[a]);
    } else {
      const auto& at = std::get<AtConstraint>(what);
      const Box& A = boxes[at.object.index()];
      for (int a = 0; a < dims; ++a) {
        ok = ok && inside(at.start[a], A.start[a]) && inside(at.end[a], A.end[a]);
      }
    }
    bad += ok ? 0 : 1;
  }
  return bad;
}

struct Random {
  std::mt19937_64 rng;
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  bool chance(int percent) { return uniform(1, 100) <= percent; }
  // A value in units, sometimes with a half.
  Fixed value(int lo, int hi) { return uniform(lo, hi) * U + (chance(20) ? Fixed(0.5) : Fixed()); }
  Range range(int lo, int hi, int width) {
    Range r;
    if (!chance(15))
      r.lo = chance(30) ? Limit::opened(value(lo, hi)) : Limit::closed(value(lo, hi));
    if (!chance(15)) {
      const Fixed base = r.lo.infinite ? value(lo, hi) : r.lo.value;
      const Fixed v = base + value(0, width);
      r.hi = chance(30) ? Limit::opened(v) : Limit::closed(v);
    }
    if (r.empty()) r.hi.open = r.lo.open = false;
    return r;
  }
  Relation relation() {
    if (chance(10)) return Relation::all();
    Relation r;
    for (int k = uniform(1, 3); k > 0; --k) r = r | static_cast<Atom>(uniform(0, 12));
    return r.convex_closure();
  }
};

Network random_network(Random& g) {
  const int dims = g.uniform(1, 3);
  const int pick = g.uniform(1, 100);
  Network net(dims, pick <= 85 ? Fixed() : pick <= 95 ? M(1) : U);
  const int n = g.uniform(1, 6);
  for (int i = 0; i < n; ++i) net.add_object(std::string("o").append(std::to_string(i)));
  for (int i = 0; i < n; ++i) net.set_fixed(net.object(i), g.chance(20));
  for (int k = g.uniform(0, 14); k > 0; --k) {
    const ObjectId a = net.object(g.uniform(0, n - 1));
    const int kind = g.uniform(1, 100);
    const Constraint c = [&]() -> Constraint {
      if (kind <= 55 && n > 1) {
        ObjectId b = net.object(g.uniform(0, n - 1));
        while (b == a) b = net.object(g.uniform(0, n - 1));
        BoxRelation r{a, b, {}};
        for (int ax = 0; ax < dims; ++ax) {
          if (g.chance(30)) {
            const Atom atom = static_cast<Atom>(g.uniform(0, 12));
            std::array<Range, 3> slots{};
            for (auto& s : slots) s = g.range(0, 5, 8);
            r.axes[ax] = AxisRelation::atom(atom, slots);
          } else {
            r.axes[ax] = AxisRelation::of(g.relation());
          }
        }
        return Constraint{r, {}};
      } else if (kind <= 75) {
        SizeConstraint s{a, {}};
        for (int ax = 0; ax < dims; ++ax) s.length[ax] = g.range(0, 6, 6);
        return Constraint{s, {}};
      } else {
        AtConstraint at{a, {}, {}};
        for (int ax = 0; ax < dims; ++ax) {
          at.start[ax] = g.range(-5, 20, 10);
          at.end[ax] = g.range(-5, 30, 10);
        }
        return Constraint{at, {}};
      }
    }();
    net.add(c);  // rejected ones change nothing
  }
  return net;
}

TEST(Random, EveryMethodSatisfiesEveryConstraint) {
  Random g{std::mt19937_64(20130603)};
  int inexact_bounds = 0, framed = 0;
  for (int round = 0; round < 1200; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const Network net = random_network(g);
    const Solution centred = solve(net, Method::centered);
    ASSERT_TRUE(centred.exact);
    ASSERT_EQ(violations(net, centred.boxes), 0);
    framed += centred.notes.empty() ? 0 : 1;
    for (Method m : {Method::lower, Method::upper}) {
      const Solution sol = solve(net, m);
      // Exact exactly when every constraint holds; otherwise the notes say why.
      ASSERT_EQ(sol.exact, violations(net, sol.boxes) == 0);
      if (!sol.exact) {
        ASSERT_FALSE(sol.notes.empty());
        ++inexact_bounds;
      }
    }
    // The first object of the order is placed as instantiate places it alone.
    if (net.object_count() > 0) {
      const ObjectId first = centred.order.front();
      const Placement p = instantiate(net, first);
      ASSERT_TRUE(p.exact);
      for (int a = 0; a < net.dimensions(); ++a) {
        ASSERT_EQ(p.centered.start[a], centred.boxes[first.index()].start[a]);
        ASSERT_EQ(p.centered.end[a], centred.boxes[first.index()].end[a]);
      }
    }
  }
  // The family exercises both the open bounds and the frame.
  EXPECT_GT(inexact_bounds, 100);
  EXPECT_GT(framed, 100);
}

// The centred placement exactly as `solve` documents it, on plain Stn copies:
// per axis the closed network and its grid copy (x < c read as x <= c - 1e-6),
// each object's window centroid rounded, the start then the end clamped to what
// the grid copy admits, and both copies fixed there. Nullopt for networks the
// rule leaves to other paragraphs (a frame, a grid, no grid placement). Counts in
// `clamped` the values the grid copy moved off the rounded centroid.
std::optional<std::vector<Box>> centred_by_the_rule(const Network& net, int& clamped) {
  if (net.grid() != Fixed()) return std::nullopt;
  std::vector<Box> boxes(net.object_count());
  for (int a = 0; a < net.dimensions(); ++a) {
    Stn exact = net.axis(a);
    Stn grid;
    for (std::size_t i = 1; i < exact.size(); ++i) grid.add_point();
    std::vector<Edge> edges;
    for (const Edge& e : exact.edges())
      edges.push_back(Edge{e.from, e.to, on_grid(e.bound, M(1)), e.tag});
    if (!grid.add_batch(edges)) return std::nullopt;
    for (std::size_t i = 1; i < exact.size(); ++i) {
      const Range r = exact.range(exact.point(i));
      if (r.lo.infinite || r.hi.infinite) return std::nullopt;
    }
    auto window_in = [](const Stn& stn, PointId s, PointId e) {
      return Window{stn.range(s), stn.range(e),
                    Range::from_bounds(stn.distance(e, s), stn.distance(s, e))};
    };
    for (ObjectId o : centering_order(net)) {
      const PointId s = net.point(o, a, Side::start), e = net.point(o, a, Side::end);
      const Centroid c = centroid(polygon(window_in(exact, s, e)));
      const Window g = window_in(grid, s, e);  // closed bounds only, all finite
      const Fixed s_lo = std::max(g.start.lo.value, g.end.lo.value - g.length.hi.value);
      const Fixed s_hi = std::min(g.start.hi.value, g.end.hi.value - g.length.lo.value);
      const Fixed sv = std::clamp(Fixed::from_millionths(std::llroundl(c.start)), s_lo, s_hi);
      const Fixed e_lo = std::max(g.end.lo.value, sv + g.length.lo.value);
      const Fixed e_hi = std::min(g.end.hi.value, sv + g.length.hi.value);
      const Fixed ev = std::clamp(Fixed::from_millionths(std::llroundl(c.end)), e_lo, e_hi);
      clamped += sv != Fixed::from_millionths(std::llroundl(c.start)) ||
                 ev != Fixed::from_millionths(std::llroundl(c.end));
      const PointId z = exact.origin();
      const std::vector<Edge> fix{{z, s, Bound::le(sv), 0},
                                  {s, z, Bound::le(-sv), 0},
                                  {z, e, Bound::le(ev), 0},
                                  {e, z, Bound::le(-ev), 0}};
      EXPECT_TRUE(exact.add(fix) && grid.add(fix));
      boxes[o.index()].start[a] = sv;
      boxes[o.index()].end[a] = ev;
    }
  }
  return boxes;
}

// Random networks with windows a few grid steps wide (strict chains, the grid
// copy's clamp) besides the wide ones: `solve` places every object as the rule.
TEST(Random, CentredExactlyAsTheRuleStates) {
  Random g{std::mt19937_64(1306)};
  int compared = 0, clamped = 0;
  for (int round = 0; round < 1500; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Network net = random_network(g);
    const Fixed near = g.value(-5, 20);  // where the thin windows crowd
    const bool chain = g.chance(30);     // see below
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      // Every point bounded (no frame), some in a window of 1 to 6 steps.
      AtConstraint at{net.object(i), {}, {}};
      for (int a = 0; a < net.dimensions(); ++a) {
        const bool thin = (chain && a == 0) || g.chance(40);
        const auto n = static_cast<int>(net.object_count());
        const Fixed lo = chain && a == 0 ? near
                         : thin          ? near + M(g.uniform(0, 3))
                                         : g.value(-5, 20);
        const Fixed width = chain && a == 0 ? M(n + g.uniform(1, 3))
                            : thin          ? M(g.uniform(1, 6))
                                            : g.value(20, 40);
        at.start[a] = Range{g.chance(50) ? Limit::opened(lo) : Limit::closed(lo),
                            g.chance(50) ? Limit::opened(lo + width) : Limit::closed(lo + width)};
        at.end[a] = Range{Limit::closed(lo - U), Limit::closed(lo + width + 40 * U)};
      }
      net.add(Constraint{at, {}});
    }
    if (chain) {
      // A strict chain of starts through the crowded spot: each start before
      // the next one's, by the relation of Grid.RoundingFollowsTheGridNetwork.
      const Relation before = Relation(Atom::b) | Atom::m | Atom::o | Atom::fi | Atom::di;
      for (std::size_t i = 0; i + 1 < net.object_count(); ++i) {
        BoxRelation r{net.object(i), net.object(i + 1), {}};
        r.axes[0] = AxisRelation::of(before);
        net.add(Constraint{r, {}});
      }
    }
    const std::optional<std::vector<Box>> expected = centred_by_the_rule(net, clamped);
    if (!expected) continue;
    const Solution sol = solve(net, Method::centered);
    ASSERT_TRUE(sol.exact);
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      for (int a = 0; a < net.dimensions(); ++a) {
        ASSERT_EQ(sol.boxes[i].start[a], (*expected)[i].start[a])
            << "object " << i << " axis " << a;
        ASSERT_EQ(sol.boxes[i].end[a], (*expected)[i].end[a]) << "object " << i << " axis " << a;
      }
    }
    ++compared;
  }
  EXPECT_GT(compared, 700);
  EXPECT_GT(clamped, 80);
}

// The grid copy's distances without its closure (`grid_distances`) are the
// closed copy's, entry for entry, and missing exactly where the copy is: on
// random networks with windows a few grid steps wide and strict chains through
// them, where the copy is tighter than the network or has no placement at all.
TEST(Random, GridDistancesAsTheClosedGridCopy) {
  Random g{std::mt19937_64(1812)};
  int none = 0, tighter = 0, same = 0;
  for (int round = 0; round < 1500; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Network net = random_network(g);
    const Fixed near = g.value(-5, 20);
    const auto n = static_cast<int>(net.object_count());
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      if (g.chance(30)) continue;
      AtConstraint at{net.object(i), {}, {}};
      for (int a = 0; a < net.dimensions(); ++a) {
        const Fixed lo = near + M(g.uniform(0, 3)), width = M(g.uniform(0, n + 2));
        at.start[a] = Range{g.chance(50) ? Limit::opened(lo) : Limit::closed(lo),
                            g.chance(50) ? Limit::opened(lo + width) : Limit::closed(lo + width)};
        if (at.start[a].empty()) at.start[a] = Range::point(lo);
      }
      net.add(Constraint{at, {}});
    }
    if (g.chance(50)) {
      const Relation before = Relation(Atom::b) | Atom::m | Atom::o | Atom::fi | Atom::di;
      for (int i = 0; i + 1 < n; ++i) {
        BoxRelation r{net.object(i), net.object(i + 1), {}};
        r.axes[0] = AxisRelation::of(before);
        net.add(Constraint{r, {}});
      }
    }
    for (int a = 0; a < net.dimensions(); ++a) {
      const Stn& stn = net.axis(a);
      std::vector<PointId> points;  // every point, in a shuffled order, some twice
      for (std::size_t i = 0; i < stn.size(); ++i) points.push_back(stn.point(i));
      std::shuffle(points.begin(), points.end(), g.rng);
      if (g.chance(50)) points.push_back(points.front());
      std::vector<Bound> d(points.size() * points.size());
      const std::optional<Stn> copy = detail::grid_copy(net, a);
      ASSERT_EQ(detail::grid_distances(net, a, points, d), copy.has_value());
      if (!copy) {
        ++none;
        continue;
      }
      bool differs = false;
      for (std::size_t i = 0; i < points.size(); ++i) {
        for (std::size_t j = 0; j < points.size(); ++j) {
          const Bound b = copy->distance(points[i], points[j]);
          ASSERT_EQ(d[i * points.size() + j], b) << i << " " << j;
          differs =
              differs || b.raw() != Bound::le(stn.distance(points[i], points[j]).value()).raw();
        }
      }
      ++(differs ? tighter : same);
    }
  }
  EXPECT_GT(none, 100);
  EXPECT_GT(tighter, 300);
  EXPECT_GT(same, 300);
}

// Edges whose magnitudes sum past the exact range (a constraint repeated: the
// network counts each pair once, the sum of the grid copy's edges counts every
// edge): the distances are still the closed copy's.
TEST(Grid, GridDistancesOfBoundsSummingPastTheExactRange) {
  Network net(1);
  const Fixed big = Fixed(1'000'000'000);
  for (int i = 0; i < 60; ++i) {
    const ObjectId o = net.add_object("o" + std::to_string(i));
    AtConstraint at{o, {}, {}};
    at.start[0] = Range{Limit::opened(-big), Limit::opened(big)};
    at.end[0] = Range{Limit::closed(-big), Limit::opened(big)};
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(net.add(Constraint{at, {}}));
  }
  Wide sum = 0;
  for (const Edge& e : net.edges(0)) sum += magnitude(on_grid(e.bound, M(1)));
  ASSERT_GT(sum, static_cast<Wide>(kMaxMagnitudeSum));
  const std::vector<PointId> points{PointId::at(0), PointId::at(1), PointId::at(2), PointId::at(7)};
  std::vector<Bound> d(points.size() * points.size());
  const std::optional<Stn> copy = detail::grid_copy(net, 0);
  ASSERT_TRUE(copy);
  ASSERT_TRUE(detail::grid_distances(net, 0, points, d));
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      EXPECT_EQ(d[i * points.size() + j], copy->distance(points[i], points[j])) << i << " " << j;
    }
  }
  EXPECT_EQ(d[1], Bound::le(big - M(2)));  // o0.x- < o0.x+ < 1e9: two millionths inside
}

TEST(Random, CentredPointsLieInsideTheirWindows) {
  Random g{std::mt19937_64(7)};
  for (int round = 0; round < 300; ++round) {
    const Network net = random_network(g);
    const Solution sol = solve(net, Method::centered);
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      for (int a = 0; a < net.dimensions(); ++a) {
        const Window w = window(net, net.object(i), a);
        ASSERT_TRUE(inside(w.start, sol.boxes[i].start[a]));
        ASSERT_TRUE(inside(w.end, sol.boxes[i].end[a]));
        ASSERT_TRUE(inside(w.length, sol.boxes[i].end[a] - sol.boxes[i].start[a]));
      }
    }
  }
}

// A network large enough that `solve` works on its edges (`solves_on_edges`), of
// `n` objects: random relations between near neighbours (so chains form), sizes,
// observations, some of them a few grid steps wide and strict, and sometimes a
// strict chain of starts through them (the grid copy's cases), many objects
// left unbounded (framed).
Network large_network(Random& g, int n) {
  const int dims = g.uniform(1, 3);
  const int pick = g.uniform(1, 100);
  Network net(dims, pick <= 85 ? Fixed() : pick <= 95 ? M(1) : U);
  for (int i = 0; i < n; ++i) net.add_object(std::string("o").append(std::to_string(i)));
  for (int i = 0; i < n; ++i) net.set_fixed(net.object(i), g.chance(20));
  const Fixed near = g.value(-5, 20);
  for (int k = 0; k < 3 * n / 2; ++k) {
    const int i = g.uniform(0, n - 1);
    const ObjectId a = net.object(i);
    const int kind = g.uniform(1, 100);
    if (kind <= 60) {
      const int j = std::clamp(i + g.uniform(-5, 5), 0, n - 1);
      if (j == i) continue;
      BoxRelation r{a, net.object(j), {}};
      for (int ax = 0; ax < dims; ++ax) {
        if (g.chance(30)) {
          std::array<Range, 3> slots{};
          for (auto& sl : slots) sl = g.range(0, 5, 8);
          r.axes[ax] = AxisRelation::atom(static_cast<Atom>(g.uniform(0, 12)), slots);
        } else {
          r.axes[ax] = AxisRelation::of(g.relation());
        }
      }
      net.add(Constraint{r, {}});
    } else if (kind <= 75) {
      SizeConstraint sz{a, {}};
      for (int ax = 0; ax < dims; ++ax) sz.length[ax] = g.range(0, 6, 6);
      net.add(Constraint{sz, {}});
    } else {
      AtConstraint at{a, {}, {}};
      const bool thin = g.chance(3);
      for (int ax = 0; ax < dims; ++ax) {
        const Fixed lo = thin ? near + M(g.uniform(0, 3)) : g.value(-5, 20);
        const Fixed width = thin ? M(g.uniform(1, 6)) : g.value(20, 40);
        at.start[ax] = Range{g.chance(50) ? Limit::opened(lo) : Limit::closed(lo),
                             g.chance(50) ? Limit::opened(lo + width) : Limit::closed(lo + width)};
        at.end[ax] = Range{Limit::closed(lo - U), Limit::closed(lo + width + 40 * U)};
      }
      net.add(Constraint{at, {}});
    }
  }
  if (g.chance(30)) {
    const Relation before = Relation(Atom::b) | Atom::m | Atom::o | Atom::fi | Atom::di;
    for (int i = 0; i + 1 < 12; ++i) {
      BoxRelation r{net.object(i), net.object(i + 1), {}};
      r.axes[0] = AxisRelation::of(before);
      net.add(Constraint{r, {}});
    }
  }
  return net;
}

// solve_pinned gives what solve gives on the network with the pins added,
// placement for placement and note for note, and refuses exactly the pins that
// network refuses. Pins at the corners of the lower and upper placements meet
// open bounds (refused) and thin strict windows (no grid placement left).
TEST(Random, PinnedAsTheNetworkWithThePins) {
  Random g{std::mt19937_64(18122026)};
  int refused = 0, solved = 0;
  for (int round = 0; round < 1500; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Network net = random_network(g);
    for (int a = 0; a < net.dimensions(); ++a) (void)net.axis(a);
    const Method from = g.chance(50)   ? Method::centered
                        : g.chance(50) ? Method::lower
                                       : Method::upper;
    const Solution where = solve(net, from);
    std::vector<AtConstraint> pins;
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      if (!g.chance(40)) continue;
      AtConstraint at{net.object(i), {}, {}};
      for (int a = 0; a < net.dimensions(); ++a) {
        if (g.chance(20)) continue;  // an axis left free
        at.start[a] = Range::point(where.boxes[i].start[a]);
        at.end[a] = Range::point(where.boxes[i].end[a]);
      }
      pins.push_back(at);
    }
    Network with = net;
    std::vector<Constraint> cs;
    for (const AtConstraint& at : pins) cs.push_back(Constraint{at, std::nullopt});
    const bool fits = bool(with.add_all(std::move(cs)));
    const std::optional<Solution> x = detail::solve_pinned(net, pins);
    ASSERT_EQ(x.has_value(), fits);
    if (!fits) {
      ++refused;
      continue;
    }
    const Solution y = solve(with, Method::centered);
    ASSERT_EQ(x->exact, y.exact);
    ASSERT_EQ(x->notes, y.notes);
    ASSERT_EQ(x->order, y.order);
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      for (int a = 0; a < net.dimensions(); ++a) {
        ASSERT_EQ(x->boxes[i].start[a], y.boxes[i].start[a]) << "object " << i << " axis " << a;
        ASSERT_EQ(x->boxes[i].end[a], y.boxes[i].end[a]) << "object " << i << " axis " << a;
      }
    }
    ++solved;
  }
  EXPECT_GT(refused, 50);
  EXPECT_GT(solved, 500);
}

// The searches on the edges give what the closed matrix gives, placement for
// placement, for every method; and they never build the matrix.
TEST(Random, OnTheEdgesAsOnTheClosedMatrix) {
  Random g{std::mt19937_64(2026)};
  int framed = 0, exact = 0, inexact = 0, open = 0;
  for (int round = 0; round < 50; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const Network built = large_network(g, g.uniform(230, 270));
    Network matrix = built;
    for (int a = 0; a < matrix.dimensions(); ++a) (void)matrix.axis(a);
    for (Method m : {Method::centered, Method::lower, Method::upper}) {
      const Network edges = built;
      const Solution x = solve(edges, m), y = solve(matrix, m);
      for (int a = 0; a < edges.dimensions(); ++a) ASSERT_FALSE(edges.is_closed(a));
      ASSERT_EQ(x.exact, y.exact);
      ASSERT_EQ(x.notes, y.notes);
      ASSERT_EQ(x.order, y.order);
      for (std::size_t i = 0; i < built.object_count(); ++i) {
        for (int a = 0; a < built.dimensions(); ++a) {
          ASSERT_EQ(x.boxes[i].start[a], y.boxes[i].start[a]) << "object " << i << " axis " << a;
          ASSERT_EQ(x.boxes[i].end[a], y.boxes[i].end[a]) << "object " << i << " axis " << a;
        }
      }
      const bool has_frame = std::any_of(x.notes.begin(), x.notes.end(), [](const auto& n) {
        return n.find("framed") != std::string::npos;
      });
      framed += has_frame;
      if (m == Method::centered) (x.exact ? exact : inexact)++;
      if (m != Method::centered) open += !x.exact;
    }
  }
  EXPECT_GT(framed, 100);
  EXPECT_GT(exact, 30);
  EXPECT_GT(inexact, 2);
  EXPECT_GT(open, 50);
}

}  // namespace
}  // namespace araplus
