// SPDX-License-Identifier: MIT
// Tests of the ARA+ network: the metric translation of every atom and every
// convex relation, checked on concrete intervals with shared endpoints against
// endpoint comparisons made here; bounds, Size and At; transactional add across
// axes; remove; copies; grid semantics; malformed constraints.
#include "araplus/network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "araplus/problem.h"
#include "araplus/reader.h"
#include "expect-throw.h"

namespace araplus {

// Ranges in failure messages as `[5,20]`.
void PrintTo(const Range& r, std::ostream* os) { *os << r.to_string(); }

namespace {

// The networks of these tests share one id family, so that a constraint made
// with the ids of one network can be added to another of the same objects.
const IdFamily kFamily = IdFamily::fresh();

constexpr Fixed U(std::int64_t units) { return Fixed::from_millionths(units * kScale); }

// --- Building constraints -----------------------------------------------------

Range closed(std::int64_t lo, std::int64_t hi) { return Range::closed(U(lo), U(hi)); }
Range open(std::int64_t lo, std::int64_t hi) {
  return {Limit::opened(U(lo)), Limit::opened(U(hi))};
}
Range point(std::int64_t v) { return Range::point(U(v)); }
Range at_least(std::int64_t lo) { return {Limit::closed(U(lo)), Limit::unbounded()}; }

AxisRelation ax(Relation r) { return AxisRelation::of(r); }
AxisRelation ax(Atom a, std::initializer_list<Range> slots) {
  std::array<Range, 3> s{};
  std::copy(slots.begin(), slots.end(), s.begin());
  return AxisRelation::atom(a, s);
}
const AxisRelation kAny = AxisRelation::of(Relation::all());

Constraint box(ObjectId a, ObjectId b, std::initializer_list<AxisRelation> axes) {
  BoxRelation r{a, b, {}};
  std::copy(axes.begin(), axes.end(), r.axes.begin());
  return {r, std::nullopt};
}
Constraint size(ObjectId o, std::initializer_list<Range> lengths) {
  SizeConstraint s{o, {}};
  std::copy(lengths.begin(), lengths.end(), s.length.begin());
  return {s, std::nullopt};
}
Constraint at(ObjectId o, std::initializer_list<Range> start, std::initializer_list<Range> end) {
  AtConstraint c{o, {}, {}};
  std::copy(start.begin(), start.end(), c.start.begin());
  std::copy(end.begin(), end.end(), c.end.begin());
  return {c, std::nullopt};
}

// Every distance on every axis.
std::vector<std::int64_t> snapshot(const Network& n) {
  std::vector<std::int64_t> out;
  for (int a = 0; a < n.dimensions(); ++a) {
    const Stn& s = n.axis(a);
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = 0; j < s.size(); ++j) {
        out.push_back(s.distance(s.point(i), s.point(j)).raw());
      }
    }
  }
  return out;
}

// `O3`; appended, since `"O" + std::string` trips GCC 12's -Wrestrict.
std::string object_name(int k) {
  std::string s(1, 'O');
  s += std::to_string(k);
  return s;
}

// --- The oracle: relations of concrete intervals ------------------------------

struct Interval {
  int lo, hi;
};

// The atom of [a.lo,a.hi] against [b.lo,b.hi], from endpoint comparisons.
Atom classify(Interval a, Interval b) {
  if (a.hi < b.lo) return Atom::b;
  if (a.hi == b.lo) return Atom::m;
  if (a.lo > b.hi) return Atom::bi;
  if (a.lo == b.hi) return Atom::mi;
  if (a.lo == b.lo && a.hi == b.hi) return Atom::eq;
  if (a.lo == b.lo) return a.hi < b.hi ? Atom::s : Atom::si;
  if (a.hi == b.hi) return a.lo > b.lo ? Atom::f : Atom::fi;
  if (a.lo < b.lo) return a.hi < b.hi ? Atom::o : Atom::di;
  return a.hi < b.hi ? Atom::d : Atom::oi;
}

// Every interval with endpoints in {0,1,2,3}: pairs of them share endpoints often.
std::vector<Interval> grid_intervals() {
  std::vector<Interval> out;
  for (int lo = 0; lo <= 3; ++lo) {
    for (int hi = lo + 1; hi <= 3; ++hi) out.push_back({lo, hi});
  }
  return out;
}

// The contract's table of point equalities and bound slots; an endpoint is
// 0 A-, 1 A+, 2 B-, 3 B+, a slot {x, y} bounds the gap x - y.
struct Row {
  Atom atom;
  std::vector<std::pair<int, int>> equal;
  std::vector<std::pair<int, int>> slots;
};
const std::vector<Row> kTable{
    {Atom::b, {}, {{2, 1}}},
    {Atom::bi, {}, {{0, 3}}},
    {Atom::m, {{1, 2}}, {}},
    {Atom::mi, {{3, 0}}, {}},
    {Atom::o, {}, {{2, 0}, {1, 2}, {3, 1}}},
    {Atom::oi, {}, {{0, 2}, {3, 0}, {1, 3}}},
    {Atom::s, {{0, 2}}, {{3, 1}}},
    {Atom::si, {{0, 2}}, {{1, 3}}},
    {Atom::d, {}, {{0, 2}, {3, 1}}},
    {Atom::di, {}, {{2, 0}, {1, 3}}},
    {Atom::f, {{1, 3}}, {{0, 2}}},
    {Atom::fi, {{1, 3}}, {{2, 0}}},
    {Atom::eq, {{0, 2}, {1, 3}}, {}},
};

// Whether A <atom slots> B holds for the concrete intervals, by the table.
bool holds(const Row& row, const std::array<Range, 3>& slots, Interval a, Interval b) {
  const Fixed p[4] = {U(a.lo), U(a.hi), U(b.lo), U(b.hi)};
  for (auto [x, y] : row.equal) {
    if (p[x] != p[y]) return false;
  }
  for (std::size_t k = 0; k < row.slots.size(); ++k) {
    if (!slots[k].contains(p[row.slots[k].first] - p[row.slots[k].second])) return false;
  }
  return true;
}

// Fixes an object to concrete intervals, one per axis.
Constraint fix(ObjectId o, const std::vector<Interval>& per_axis) {
  AtConstraint c{o, {}, {}};
  for (std::size_t a = 0; a < per_axis.size(); ++a) {
    c.start[a] = point(per_axis[a].lo);
    c.end[a] = point(per_axis[a].hi);
  }
  return {c, std::nullopt};
}

using Make = std::function<Constraint(ObjectId, ObjectId)>;

// Adds the relation made by `make` to objects A and B fixed at `ia`, `ib` (one
// interval per axis), in two orders. Sets `answer` to whether the network took
// everything; fails when the orders disagree, when a rejection changed the
// network, or when a conflict is not an inconsistent set on its own.
::testing::AssertionResult decide(int dims, const Make& make, const std::vector<Interval>& ia,
                                  const std::vector<Interval>& ib, bool& answer) {
  bool answers[2];
  for (int order = 0; order < 2; ++order) {
    Network n(dims, Fixed(), kFamily);
    const ObjectId a = n.add_object("A"), b = n.add_object("B");
    std::vector<Constraint> cs{fix(a, ia), fix(b, ib), make(a, b)};
    if (order == 1) std::rotate(cs.begin(), cs.begin() + 2, cs.end());  // the relation first
    answers[order] = true;
    for (const Constraint& c : cs) {
      const std::vector<std::int64_t> before = snapshot(n);
      const AddResult r = n.add(c);
      if (r) continue;
      answers[order] = false;
      if (snapshot(n) != before) return ::testing::AssertionFailure() << "a rejection changed";
      if (r.conflict().empty() || r.conflict().back() != r.ids()[0]) {
        return ::testing::AssertionFailure() << "the conflict lacks the rejected constraint";
      }
      if (r.conflict_axis() < 0 || r.conflict_axis() >= dims) {
        return ::testing::AssertionFailure() << "conflict axis " << r.conflict_axis();
      }
      // The conflict alone, in a fresh network, is inconsistent.
      Network fresh(dims, Fixed(), kFamily);
      fresh.add_object("A");
      fresh.add_object("B");
      std::vector<Constraint> subset;
      for (ConstraintId id : r.conflict()) subset.push_back(id == r.ids()[0] ? c : *n.find(id));
      if (fresh.add_all(subset)) return ::testing::AssertionFailure() << "conflict consistent";
      break;
    }
  }
  if (answers[0] != answers[1]) return ::testing::AssertionFailure() << "the order matters";
  answer = answers[0];
  return ::testing::AssertionSuccess();
}

std::string show(Interval i) {
  return "[" + std::to_string(i.lo) + "," + std::to_string(i.hi) + "]";
}

// --- The metric translation of atoms and convex relations ---------------------

TEST(Network, EveryAtomOnEveryPairOfGridIntervals) {
  const std::vector<Interval> iv = grid_intervals();
  ASSERT_EQ(iv.size(), 6u);
  std::uint16_t seen = 0;
  int yes = 0;
  for (int r = 0; r < kAtomCount; ++r) {
    const Atom atom = static_cast<Atom>(r);
    for (Interval ia : iv) {
      for (Interval ib : iv) {
        const Atom actual = classify(ia, ib);
        seen = static_cast<std::uint16_t>(seen | Relation(actual).bits());
        bool consistent = false;
        const Make make = [&](ObjectId a, ObjectId b) { return box(a, b, {ax(atom)}); };
        ASSERT_TRUE(decide(1, make, {ia}, {ib}, consistent))
            << info(atom).short_name << " " << show(ia) << " " << show(ib);
        EXPECT_EQ(consistent, actual == atom)
            << "A " << show(ia) << " <" << info(atom).short_name << "> B " << show(ib);
        yes += consistent;
      }
    }
  }
  EXPECT_EQ(seen, Relation::all().bits());  // all 13 atoms occur among the pairs
  EXPECT_EQ(yes, 36);                       // each pair stands in exactly one atom
}

TEST(Network, TheTableAgreesWithTheAtoms) {
  // The oracle's table with default slots says the same as endpoint comparisons.
  for (const Row& row : kTable) {
    for (Interval ia : grid_intervals()) {
      for (Interval ib : grid_intervals()) {
        const std::array<Range, 3> positive{Range::positive(), Range::positive(),
                                            Range::positive()};
        EXPECT_EQ(holds(row, positive, ia, ib), classify(ia, ib) == row.atom);
      }
    }
  }
}

TEST(Network, BoundedAtomsOnGridIntervals) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> value(-2, 4);
  auto random_range = [&]() {
    for (;;) {
      Range r;
      const int lo = value(rng), hi = value(rng);
      if (rng() % 5) r.lo = rng() % 2 ? Limit::closed(U(lo)) : Limit::opened(U(lo));
      if (rng() % 5) r.hi = rng() % 2 ? Limit::closed(U(hi)) : Limit::opened(U(hi));
      if (!r.empty()) return r;
    }
  };
  const std::vector<Interval> iv = grid_intervals();
  int yes = 0, no = 0;
  for (int round = 0; round < 3000; ++round) {
    const Row& row = kTable[round % kTable.size()];
    const std::array<Range, 3> slots{random_range(), random_range(), random_range()};
    const Interval ia = iv[rng() % iv.size()], ib = iv[rng() % iv.size()];
    const Make make = [&](ObjectId a, ObjectId b) {
      return box(a, b, {AxisRelation::atom(row.atom, slots)});
    };
    bool consistent = false;
    ASSERT_TRUE(decide(1, make, {ia}, {ib}, consistent));
    const bool expected = holds(row, slots, ia, ib);
    EXPECT_EQ(consistent, expected)
        << "A " << show(ia) << " <" << info(row.atom).short_name << slots[0].to_string()
        << slots[1].to_string() << slots[2].to_string() << "> B " << show(ib);
    (expected ? yes : no)++;
  }
  EXPECT_GT(yes, 300);
  EXPECT_GT(no, 300);
}

TEST(Network, EveryConvexRelationOnEveryPairOfGridIntervals) {
  int convex = 0;
  for (int bits = 1; bits < (1 << kAtomCount); ++bits) {
    const Relation rel = Relation::from_bits(static_cast<std::uint16_t>(bits));
    if (!rel.is_convex()) continue;
    ++convex;
    for (Interval ia : grid_intervals()) {
      for (Interval ib : grid_intervals()) {
        bool consistent = false;
        const Make make = [&](ObjectId a, ObjectId b) { return box(a, b, {ax(rel)}); };
        ASSERT_TRUE(decide(1, make, {ia}, {ib}, consistent));
        EXPECT_EQ(consistent, rel.contains(classify(ia, ib)))
            << "A " << show(ia) << " <" << rel.to_string() << "> B " << show(ib);
      }
    }
  }
  EXPECT_EQ(convex, 82);
}

TEST(Network, ConvexRelationsIn3D) {
  std::vector<Relation> convex;
  for (int bits = 1; bits < (1 << kAtomCount); ++bits) {
    const Relation r = Relation::from_bits(static_cast<std::uint16_t>(bits));
    if (r.is_convex()) convex.push_back(r);
  }
  std::mt19937_64 rng(12);
  const std::vector<Interval> iv = grid_intervals();
  int yes = 0, no = 0;
  for (int round = 0; round < 1000; ++round) {
    const int dims = 2 + round % 2;
    std::vector<Interval> ia, ib;
    std::vector<Relation> rel;
    bool expected = true;
    for (int a = 0; a < dims; ++a) {
      ia.push_back(iv[rng() % iv.size()]);
      ib.push_back(iv[rng() % iv.size()]);
      // Mostly relations that hold, so that all axes hold together often.
      Relation r = convex[rng() % convex.size()];
      if (rng() % 2) r = (r | Relation(classify(ia.back(), ib.back()))).convex_closure();
      rel.push_back(r);
      expected = expected && r.contains(classify(ia.back(), ib.back()));
    }
    const Make make = [&](ObjectId a, ObjectId b) {
      BoxRelation br{a, b, {}};
      for (int k = 0; k < dims; ++k) br.axes[k] = ax(rel[k]);
      return Constraint{br, std::nullopt};
    };
    bool consistent = false;
    ASSERT_TRUE(decide(dims, make, ia, ib, consistent));
    EXPECT_EQ(consistent, expected) << "round " << round;
    (expected ? yes : no)++;
  }
  EXPECT_GT(yes, 200);
  EXPECT_GT(no, 200);
}

// --- Strictness, bounds, Size, At ---------------------------------------------

TEST(Network, MeetsAndBeforeAreIncompatible) {
  Network n(2, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  const AddResult m = n.add(box(a, b, {ax(Atom::m), kAny}));
  ASSERT_TRUE(m);
  const AddResult before = n.add(box(a, b, {ax(Atom::b), kAny}));
  EXPECT_FALSE(before);
  EXPECT_EQ(before.conflict(), (std::vector<ConstraintId>{m.ids()[0], before.ids()[0]}));
  EXPECT_EQ(before.conflict_axis(), 0);
  // With a closed gap the two agree.
  EXPECT_TRUE(n.add(box(a, b, {ax(Atom::b, {closed(0, 5)}), kAny})));
  EXPECT_EQ(n.constraints().size(), 2u);
}

TEST(Network, GapBounds) {
  struct Case {
    AxisRelation rel;
    Range start;  // of B.x-, with A at [0,1]
    Range end;    // of B.x+
  };
  const Range after1{Limit::opened(U(1)), Limit::unbounded()};
  const std::vector<Case> cases{
      {ax(Atom::b), after1, after1},
      {ax(Atom::b, {closed(0, 5)}), closed(1, 6), after1},
      {ax(Atom::b, {{Limit::opened(U(0)), Limit::closed(U(5))}}),
       {Limit::opened(U(1)), Limit::closed(U(6))},
       after1},
      {ax(Atom::b, {{Limit::closed(U(2)), Limit::opened(U(4))}}),
       {Limit::closed(U(3)), Limit::opened(U(5))},
       {Limit::opened(U(3)), Limit::unbounded()}},
      {ax(Atom::b, {at_least(2)}), at_least(3), {Limit::opened(U(3)), Limit::unbounded()}},
      {ax(Atom::b, {point(2)}), point(3), {Limit::opened(U(3)), Limit::unbounded()}},
      // Explicit bounds replace the default: the gap may be negative.
      {ax(Atom::b, {{Limit::unbounded(), Limit::closed(U(2))}}),
       {Limit::unbounded(), Limit::closed(U(3))},
       Range::all()},
      {ax(Atom::m), point(1), after1},
      {ax(Atom::di, {closed(-2, -1), open(-3, 0)}), closed(-2, -1), open(1, 4)},
      {ax(Atom::oi, {closed(1, 3), Range::positive(), Range::positive()}), closed(-3, -1),
       open(0, 1)},
      // Unbounded slots given explicitly as (-inf,inf) leave the gap free.
      {ax(Atom::oi, {closed(1, 3), Range::all(), Range::all()}),
       closed(-3, -1),
       {Limit::opened(U(-3)), Limit::unbounded()}},
  };
  for (const Case& c : cases) {
    Network n(1, Fixed(), kFamily);
    const ObjectId a = n.add_object("A"), b = n.add_object("B");
    ASSERT_TRUE(n.add(fix(a, {{0, 1}})));
    ASSERT_TRUE(n.add(box(a, b, {c.rel})));
    EXPECT_EQ(n.range(b, 0, Side::start), c.start) << n.range(b, 0, Side::start).to_string();
    EXPECT_EQ(n.range(b, 0, Side::end), c.end) << n.range(b, 0, Side::end).to_string();
  }
}

TEST(Network, SizeAndAt) {
  Network n(2, Fixed(), kFamily);  // 2-D by default
  EXPECT_EQ(n.dimensions(), 2);
  const ObjectId a = n.add_object("A");
  EXPECT_EQ(n.length(a, 0), Range::positive());
  EXPECT_EQ(n.range(a, 1, Side::end), Range::all());
  ASSERT_TRUE(n.add(size(a, {closed(2, 3), open(2, 3)})));
  EXPECT_EQ(n.length(a, 0), closed(2, 3));
  EXPECT_EQ(n.length(a, 1), open(2, 3));
  ASSERT_TRUE(n.add(at(a, {point(0), {Limit::unbounded(), Limit::opened(U(5))}}, {})));
  EXPECT_EQ(n.range(a, 0, Side::start), point(0));
  EXPECT_EQ(n.range(a, 0, Side::end), closed(2, 3));
  EXPECT_EQ(n.range(a, 1, Side::start), (Range{Limit::unbounded(), Limit::opened(U(5))}));
  EXPECT_EQ(n.range(a, 1, Side::end), (Range{Limit::unbounded(), Limit::opened(U(8))}));
  EXPECT_FALSE(n.is_exact(a));
  ASSERT_TRUE(n.add(at(a, {}, {point(3), at_least(7)})));
  EXPECT_EQ(n.range(a, 1, Side::end), (Range{Limit::closed(U(7)), Limit::opened(U(8))}));
  EXPECT_EQ(n.range(a, 0, Side::end), point(3));
  EXPECT_EQ(n.range(a, 1, Side::start), open(4, 5));
  ASSERT_TRUE(n.add(at(a, {}, {{}, point(7)})));
  EXPECT_EQ(n.range(a, 1, Side::start), open(4, 5));
  EXPECT_FALSE(n.is_exact(a));
  ASSERT_TRUE(n.add(at(a, {}, {{}, {}})));  // no bounds at all
  const Range half{Limit::closed(Fixed(4.5)), Limit::closed(Fixed(4.5))};
  ASSERT_TRUE(n.add(at(a, {point(0), half}, {})));
  EXPECT_TRUE(n.is_exact(a));
  // A zero length contradicts the positive length of every interval.
  Network z(1, Fixed(), kFamily);
  const ObjectId c = z.add_object("C");
  const AddResult r = z.add(size(c, {point(0)}));
  EXPECT_FALSE(r);
  EXPECT_EQ(r.conflict(), std::vector<ConstraintId>{r.ids()[0]});
  const AddResult s = z.add(at(c, {point(4)}, {point(4)}));
  EXPECT_FALSE(s);
  EXPECT_EQ(s.conflict(), std::vector<ConstraintId>{s.ids()[0]});
  EXPECT_TRUE(z.constraints().empty());
}

TEST(Network, Dimensions) {
  Network one(1, Fixed(), kFamily);
  const ObjectId a = one.add_object("A"), b = one.add_object("B");
  EXPECT_EQ(one.axis(0).size(), 5u);
  ASSERT_TRUE(one.add(box(a, b, {ax(Atom::o)})));
  ASSERT_TRUE(one.add(at(a, {point(0)}, {point(4)})));
  ASSERT_TRUE(one.add(size(b, {point(10)})));
  EXPECT_EQ(one.range(b, 0, Side::start), open(0, 4));
  EXPECT_EQ(one.range(b, 0, Side::end), open(10, 14));

  Network three(3, Fixed(), kFamily);
  EXPECT_EQ(three.dimensions(), 3);
  const ObjectId c = three.add_object("C"), d = three.add_object("D");
  ASSERT_TRUE(three.add(box(c, d, {ax(Atom::m), ax(Atom::eq), ax(Atom::bi, {closed(1, 2)})})));
  ASSERT_TRUE(three.add(at(d, {point(0), point(1), point(2)}, {point(3), point(4), point(5)})));
  ASSERT_TRUE(three.add(size(c, {point(1), {}, {}})));
  EXPECT_EQ(three.range(c, 0, Side::start), point(-1));
  EXPECT_EQ(three.range(c, 0, Side::end), point(0));
  EXPECT_EQ(three.range(c, 1, Side::start), point(1));
  EXPECT_EQ(three.range(c, 1, Side::end), point(4));
  EXPECT_EQ(three.range(c, 2, Side::start), closed(6, 7));
  EXPECT_EQ(three.range(c, 2, Side::end), (Range{Limit::opened(U(6)), Limit::unbounded()}));
  EXPECT_EQ(three.length(c, 2), Range::positive());
  // A 3-D constraint inconsistent on z only.
  const AddResult r = three.add(box(c, d, {kAny, kAny, ax(Atom::b)}));
  EXPECT_FALSE(r);
  EXPECT_EQ(r.conflict_axis(), 2);

  EXPECT_THROW_MSG(Network(0), InvalidConstraint, "a network has 1, 2 or 3 dimensions, not 0");
  EXPECT_THROW_MSG(Network(4), InvalidConstraint, "a network has 1, 2 or 3 dimensions, not 4");
}

// --- Transactions -------------------------------------------------------------

TEST(Network, RejectionIsTransactionalAcrossAxes) {
  for (int axis = 0; axis < 2; ++axis) {
    Network n(2, Fixed(), kFamily);
    const ObjectId a = n.add_object("A"), b = n.add_object("B");
    // A is after B on one axis; then A <b, b> B holds on the other axis only.
    ASSERT_TRUE(
        n.add(axis == 1 ? box(a, b, {kAny, ax(Atom::bi)}) : box(a, b, {ax(Atom::bi), kAny})));
    ASSERT_TRUE(n.add(size(a, {closed(1, 2), closed(1, 2)})));
    const std::vector<std::int64_t> before = snapshot(n);
    const std::size_t edges0 = n.axis(0).edges().size(), edges1 = n.axis(1).edges().size();
    const AddResult r = n.add(box(a, b, {ax(Atom::b), ax(Atom::b)}));
    EXPECT_FALSE(r);
    EXPECT_EQ(r.conflict_axis(), axis);
    EXPECT_EQ(r.conflict().size(), 2u);
    EXPECT_EQ(snapshot(n), before);
    EXPECT_EQ(n.axis(0).edges().size(), edges0);
    EXPECT_EQ(n.axis(1).edges().size(), edges1);
    EXPECT_EQ(n.constraints().size(), 2u);
    EXPECT_FALSE(n.find(r.ids()[0]));
    // Later additions behave as if the rejected one had never been tried.
    Network clean(2, Fixed(), kFamily);
    clean.add_object("A");
    clean.add_object("B");
    for (const auto& e : n.constraints()) ASSERT_TRUE(clean.add(e.constraint));
    for (Network* m : {&n, &clean}) {
      // `b` holds only on the axis where A is not after B.
      EXPECT_EQ(static_cast<bool>(m->add(box(a, b, {ax(Atom::b), kAny}))), axis != 0);
      EXPECT_EQ(static_cast<bool>(m->add(box(a, b, {kAny, ax(Atom::b)}))), axis != 1);
    }
    EXPECT_EQ(snapshot(n), snapshot(clean));
  }
}

TEST(Network, RandomRejectionsLeaveNoTrace) {
  std::mt19937_64 rng(13);
  std::vector<Relation> convex;
  for (int bits = 1; bits < (1 << kAtomCount); ++bits) {
    const Relation r = Relation::from_bits(static_cast<std::uint16_t>(bits));
    if (r.is_convex()) convex.push_back(r);
  }
  std::uniform_int_distribution<int> value(0, 6);
  auto random_range = [&]() {
    const int lo = value(rng), hi = lo + value(rng) % 3;
    Range r{rng() % 3 ? Limit::closed(U(lo)) : Limit::opened(U(lo)),
            rng() % 3 ? Limit::closed(U(hi)) : Limit::opened(U(hi))};
    if (rng() % 4 == 0) r.hi = Limit::unbounded();
    return r.empty() ? Range::closed(U(lo), U(lo)) : r;
  };
  int rejected = 0, accepted = 0;
  for (int round = 0; round < 200; ++round) {
    const int dims = 1 + round % 3;
    Network tried(dims, Fixed(), kFamily), clean(dims, Fixed(), kFamily);
    std::vector<ObjectId> objects;
    for (int k = 0; k < 4; ++k) {
      objects.push_back(tried.add_object(object_name(k)));
      clean.add_object(object_name(k));
    }
    for (int step = 0; step < 12; ++step) {
      const ObjectId o = objects[rng() % objects.size()], p = objects[rng() % objects.size()];
      auto random_constraint = [&]() -> Constraint {
        const int kind = static_cast<int>(rng() % 4);
        if (kind == 0) {
          SizeConstraint s{o, {}};
          for (int a = 0; a < dims; ++a) s.length[a] = random_range();
          return {s, std::nullopt};
        }
        if (kind == 1) {
          AtConstraint s{o, {}, {}};
          for (int a = 0; a < dims; ++a) {
            if (rng() % 2) s.start[a] = random_range();
            if (rng() % 2) s.end[a] = random_range();
          }
          return {s, std::nullopt};
        }
        BoxRelation b{o, p, {}};
        for (int a = 0; a < dims; ++a) {
          if (rng() % 3 == 0) {
            const Atom atom = static_cast<Atom>(rng() % kAtomCount);
            b.axes[a] = AxisRelation::atom(atom, {random_range(), random_range(), random_range()});
          } else {
            b.axes[a] = ax(convex[rng() % convex.size()]);
          }
        }
        return {b, std::nullopt};
      };
      const Constraint c = random_constraint();
      const std::vector<std::int64_t> before = snapshot(tried);
      if (tried.add(c)) {
        ++accepted;
        ASSERT_TRUE(clean.add(c));
      } else {
        ++rejected;
        ASSERT_EQ(snapshot(tried), before);
      }
      ASSERT_EQ(snapshot(tried), snapshot(clean)) << "round " << round;
    }
  }
  EXPECT_GT(accepted, 300);
  EXPECT_GT(rejected, 300);
}

TEST(Network, RangeErrorIsTransactionalAcrossAxes) {
  Network n(2, Fixed(), kFamily);
  const Range wide = closed(-1000000000, 1000000000);
  int added = 0;
  bool thrown = false;
  ObjectId a = n.add_object("A");
  for (int k = 0; k < 1000 && !thrown; ++k) {
    // A new object each time: the guard counts each pair of points once, so only
    // new pairs add to the total.
    if (k > 0) a = n.add_object(object_name(k));
    const std::vector<std::int64_t> before = snapshot(n);
    const std::size_t edges0 = n.axis(0).edges().size(), kept = n.constraints().size();
    try {
      // Small on x, huge on y: x takes it, y runs out of exact range.
      ASSERT_TRUE(n.add(at(a, {point(0), wide}, {point(1), wide})));
      ++added;
    } catch (const RangeError&) {
      thrown = true;
      EXPECT_EQ(snapshot(n), before);
      EXPECT_EQ(n.axis(0).edges().size(), edges0);
      EXPECT_EQ(n.constraints().size(), kept);
    }
  }
  ASSERT_TRUE(thrown);
  EXPECT_GT(added, 100);
  // What does not touch y still goes in.
  EXPECT_TRUE(n.add(at(a, {closed(0, 1)}, {})));
}

// A batch of a quarter of an axis or more is counted without a trail; refused,
// the guard is counted again from what the network keeps. Either way exactly
// the batches that fit before still fit after.
TEST(Network, RefusedBatchLeavesTheGuardAsItWas) {
  const Range wide = closed(-1000000000, 1000000000);
  auto network = [] {
    Network n(2, Fixed(), kFamily);
    for (int k = 0; k < 800; ++k) n.add_object(object_name(k));
    return n;
  };
  // Small on x, huge on y, on objects from `first`: x takes every one, y runs
  // out of exact range.
  auto batch = [&](const Network& n, std::size_t count, std::size_t first) {
    std::vector<Constraint> cs;
    for (std::size_t k = first; k < first + count; ++k) {
      cs.push_back(at(n.object(k), {point(0), wide}, {point(1), wide}));
    }
    return cs;
  };
  std::size_t fit = 0;  // the most the exact range takes, one by one
  {
    Network n = network();
    try {
      for (; fit < 400; ++fit) ASSERT_TRUE(n.add(batch(n, 1, fit).back()));
    } catch (const RangeError&) {
    }
  }
  ASSERT_GT(fit, 10u);
  ASSERT_LT(fit, 400u);
  Network n = network();
  EXPECT_THROW((void)n.add_all(batch(n, fit + 1, 0)), RangeError);
  EXPECT_EQ(n.constraints().size(), 0u);
  // Refused as inconsistent: the last constraint contradicts the first.
  std::vector<Constraint> contradicted = batch(n, fit, 0);
  contradicted.push_back(at(n.object(0), {point(2)}, {}));
  EXPECT_FALSE(n.add_all(contradicted));
  // Other objects: what the refused batches counted is gone.
  EXPECT_TRUE(n.add_all(batch(n, fit, 400)));
  EXPECT_THROW((void)n.add(batch(n, 1, 0).back()), RangeError);
  EXPECT_EQ(n.constraints().size(), fit);
}

// A batch large enough to size the axes' lists first (see Network::commit):
// 10,000 unit intervals, each meeting the next, the first at 0, so interval k
// starts at k. The same batch with the first interval also at 2 is refused,
// with those two constraints as its conflict, and the network keeps nothing.
TEST(Network, LargeBatchIsSizedOnceAndRefusedWhole) {
  constexpr int kCount = 10000;
  auto network = [] {
    Network n(1, Fixed(), kFamily);
    for (int k = 0; k < kCount; ++k) n.add_object(object_name(k));
    return n;
  };
  Network n = network();
  std::vector<Constraint> cs;
  cs.push_back(at(n.object(0), {point(0)}, {}));
  for (int k = 0; k < kCount; ++k) cs.push_back(size(n.object(k), {point(1)}));
  for (int k = 0; k + 1 < kCount; ++k) {
    cs.push_back(box(n.object(k), n.object(k + 1), {ax(Relation(Atom::m))}));
  }
  ASSERT_GE(cs.size(), std::size_t{1} << 14);
  const AddResult accepted = n.add_all(cs);
  ASSERT_TRUE(accepted);
  for (int k : {0, 1, 4321, kCount - 1}) {
    EXPECT_EQ(n.range(n.object(k), 0, Side::start), point(k));
    EXPECT_EQ(n.range(n.object(k), 0, Side::end), point(k + 1));
  }
  Network fresh = network();
  cs.push_back(at(fresh.object(0), {point(2)}, {}));
  const AddResult r = fresh.add_all(cs);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.conflict(), (std::vector<ConstraintId>{r.ids().front(), r.ids().back()}));
  EXPECT_TRUE(fresh.constraints().empty());
  EXPECT_EQ(fresh.edges(0).size(), static_cast<std::size_t>(kCount));  // the positive lengths
  EXPECT_EQ(fresh.range(fresh.object(kCount - 1), 0, Side::start), Range::all());
}

// A batch on a network of 256 points or more settles its axes on two threads;
// the answer is still the one of the axes taken in order: a conflict on x
// before one on y, and before a range error on y; a range error on x before a
// conflict on y. Refused, the batch leaves both axes as they were.
TEST(Network, AxesSettledTogetherAnswerInTheirOrder) {
  constexpr int kCount = 200;  // 401 points per axis
  const Range wide = closed(-1000000000, 1000000000);
  Network n(2, Fixed(), kFamily);
  for (int k = 0; k < kCount; ++k) n.add_object(object_name(k));
  const ObjectId last = n.object(kCount - 1);
  std::vector<Constraint> chain;  // unit intervals, each meeting the next, from 0
  chain.push_back(at(n.object(0), {point(0), point(0)}, {}));
  for (int k = 0; k < kCount; ++k) chain.push_back(size(n.object(k), {point(1), point(1)}));
  for (int k = 0; k + 1 < kCount; ++k) {
    chain.push_back(
        box(n.object(k), n.object(k + 1), {ax(Relation(Atom::m)), ax(Relation(Atom::m))}));
  }
  const Constraint wrong_x = at(last, {point(5), Range::all()}, {});
  const Constraint wrong_y = at(last, {Range::all(), point(5)}, {});
  auto huge = [&](int axis) {  // past the exact range on `axis` alone
    std::vector<Constraint> cs;
    for (int k = 0; k < kCount; ++k) {
      cs.push_back(axis == 0 ? at(n.object(k), {wide, Range::all()}, {wide, Range::all()})
                             : at(n.object(k), {Range::all(), wide}, {Range::all(), wide}));
    }
    return cs;
  };
  auto batch = [&](std::vector<std::vector<Constraint>> parts) {
    std::vector<Constraint> cs = chain;
    for (auto& part : parts) cs.insert(cs.end(), part.begin(), part.end());
    return cs;
  };
  const std::size_t edges0 = n.edges(0).size(), edges1 = n.edges(1).size();
  auto untouched = [&] {
    EXPECT_TRUE(n.constraints().empty());
    EXPECT_EQ(n.edges(0).size(), edges0);
    EXPECT_EQ(n.edges(1).size(), edges1);
  };
  // Which of the batch's constraints a conflict names, by position.
  auto named = [](const AddResult& r, std::size_t k) {
    const std::vector<ConstraintId> c = r.conflict();
    return std::find(c.begin(), c.end(), r.ids()[k]) != c.end();
  };
  const std::size_t x_at = chain.size(), y_at = chain.size() + 1;
  {
    const AddResult r = n.add_all(batch({{wrong_x, wrong_y}}));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.conflict_axis(), 0);
    EXPECT_TRUE(named(r, x_at));
    EXPECT_FALSE(named(r, y_at));
    untouched();
  }
  {
    const AddResult r = n.add_all(batch({{wrong_y}}));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.conflict_axis(), 1);
    EXPECT_TRUE(named(r, chain.size()));
    untouched();
  }
  {
    const AddResult r = n.add_all(batch({{wrong_x}, huge(1)}));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.conflict_axis(), 0);
    EXPECT_TRUE(named(r, x_at));
    untouched();
  }
  EXPECT_THROW((void)n.add_all(batch({{wrong_y}, huge(0)})), RangeError);
  untouched();
  ASSERT_TRUE(n.add_all(chain));
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(n.range(last, a, Side::start), point(kCount - 1));
    EXPECT_EQ(n.range(n.object(7), a, Side::end), point(8));
  }
}

// Issue 14: copies of one `At` line at the format's number limits are counted
// once (each pair of points with its tightest edge), so they never pass the
// exact range, and where a limit is hit the error names the constraint.
TEST(Network, RepeatedBoundsStayInTheExactRange) {
  Network n;
  const ObjectId a = n.add_object("A");
  const Range wide = closed(-1000000000, 1000000000);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(n.add(at(a, {wide, wide}, {wide, wide})));
  }
  EXPECT_EQ(n.constraints().size(), 1000u);
  // The guard's total is that of one copy: four pairs per axis.
  EXPECT_EQ(n.axis(0).magnitude(), 4 * magnitude(Bound::le(Fixed(1000000000))));
  // Below the end, which is at most 1e9.
  EXPECT_EQ(n.range(a, 1, Side::start),
            (Range{Limit::closed(Fixed(-1000000000)), Limit::opened(Fixed(1000000000))}));
}

TEST(Network, RangeErrorNamesTheConstraint) {
  Network n;
  const Range wide = closed(-1000000000, 1000000000);
  std::string message;
  for (int k = 0; k < 1000 && message.empty(); ++k) {
    const ObjectId a = n.add_object(object_name(k));
    Constraint c = at(a, {wide, wide}, {wide, wide});
    c.source = SourceLocation{"big.ara", k + 1, 3, "A At[...]"};
    try {
      ASSERT_TRUE(n.add(std::move(c)));
    } catch (const RangeError& e) {
      message = e.what();
      std::string expected("big.ara:");
      expected.append(std::to_string(k + 1));
      expected.append(
          ":3: error: the bounds of the network sum past the exact range (2^60 "
          "millionths)");
      EXPECT_EQ(message, expected);
    }
  }
  ASSERT_FALSE(message.empty());
  // Built in code, without a source: the constraint by its id.
  const ObjectId b = n.add_object("B");
  try {
    (void)n.add(at(b, {wide, wide}, {wide, wide}));
    FAIL() << "no RangeError";
  } catch (const RangeError& e) {
    std::string expected("constraint ");
    expected.append(std::to_string(n.constraints().back().id.value() + 2));
    expected.append(": the bounds of the network sum past the exact range (2^60 millionths)");
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

// --- Remove, copies, ids ------------------------------------------------------

TEST(Network, Remove) {
  std::mt19937_64 rng(14);
  for (int round = 0; round < 100; ++round) {
    Network n(2, Fixed(), kFamily);
    std::vector<ObjectId> o;
    for (int k = 0; k < 3; ++k) o.push_back(n.add_object(object_name(k)));
    const std::vector<Constraint> pool{
        box(o[0], o[1], {ax(Atom::b, {closed(1, 3)}), ax(Atom::o)}),
        box(o[1], o[2], {ax(Relation(Atom::m) | Relation(Atom::o)), kAny}),
        size(o[0], {closed(2, 4), open(1, 2)}),
        size(o[2], {point(5), at_least(1)}),
        at(o[0], {closed(0, 1), point(0)}, {}),
        at(o[2], {}, {closed(10, 20), {}}),
        box(o[2], o[0], {kAny, ax(Atom::di)}),
    };
    std::vector<std::size_t> order(pool.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<ConstraintId> ids;
    for (std::size_t k : order) {
      const AddResult r = n.add(pool[k]);
      if (r) ids.push_back(r.ids()[0]);
    }
    ASSERT_FALSE(ids.empty());
    const ConstraintId gone = ids[rng() % ids.size()];
    n.remove(gone);
    EXPECT_FALSE(n.find(gone));
    Network fresh(2, Fixed(), kFamily);
    for (int k = 0; k < 3; ++k) fresh.add_object(object_name(k));
    for (const auto& e : n.constraints()) ASSERT_TRUE(fresh.add(e.constraint));
    ASSERT_EQ(snapshot(n), snapshot(fresh)) << "round " << round;
    EXPECT_THROW_MSG(n.remove(gone), InvalidConstraint,
                     "no constraint " + std::to_string(gone.value()) + " in the network");
  }
}

// Removing a pair's tightest edge makes its looser one count, of a larger
// magnitude: near the exact range, the removal is refused and changes nothing.
// A 1-D network whose bounds sum to 2^60 less 0.92e15, and object A with two
// upper bounds on its start: `tight` (0) and `loose` (1e9), which counts nothing
// while `tight` is kept.
struct NearTheRange {
  Network n{1, Fixed(), kFamily};
  ObjectId a = n.add_object("A");
  ConstraintId tight, loose;
  NearTheRange()
      : tight(add(at(a, {Range{Limit::unbounded(), Limit::closed(Fixed())}}, {}))),
        loose(add(at(a, {below_max()}, {}))) {
    const Range wide = closed(-1000000000, 1000000000);
    // 143 objects of four pairs of 2e15 + 1, four of one pair.
    for (int k = 0; k < 147; ++k) {
      const ObjectId o = n.add_object(object_name(k));
      add(k < 143 ? at(o, {wide}, {wide}) : at(o, {below_max()}, {}));
    }
  }
  static Range below_max() { return {Limit::unbounded(), Limit::closed(Fixed(1000000000))}; }
  ConstraintId add(Constraint c) {
    const AddResult r = n.add(std::move(c));
    if (!r) throw Error("refused");
    return r.ids()[0];
  }
};

TEST(Network, RemovalPastTheExactRangeIsRefused) {
  NearTheRange s;
  Network& n = s.n;
  const ObjectId a = s.a;
  const ConstraintId tight = s.tight, loose = s.loose;
  const std::vector<std::int64_t> before = snapshot(n);
  EXPECT_THROW_MSG(n.remove(tight), RangeError,
                   "constraint " + std::to_string(tight.value()) +
                       ": the bounds of the network sum past the exact range (2^60 millionths)");
  EXPECT_EQ(snapshot(n), before);
  EXPECT_EQ(n.constraints().size(), 149u);
  EXPECT_EQ(n.range(a, 0, Side::start).hi, Limit::closed(Fixed()));
  // The looser one goes: the pair keeps its tightest.
  n.remove(loose);
  EXPECT_EQ(n.constraints().size(), 148u);
  EXPECT_EQ(snapshot(n), before);
}

// A removal of several is all or none. Refused, it names the first constraint,
// in the order given, whose removal with those before it is refused, and changes
// nothing; a pair that loses every bound at once counts none, and goes.
TEST(Network, BatchRemovalPastTheExactRangeIsRefused) {
  NearTheRange s;
  Network& n = s.n;
  const ObjectId b = n.add_object("B");
  const ConstraintId small = s.add(at(b, {closed(0, 1)}, {}));
  const std::vector<std::int64_t> before = snapshot(n);
  const std::string refused =
      ": the bounds of the network sum past the exact range (2^60 millionths)";
  for (const auto& ids : {std::vector{small, s.tight}, std::vector{s.tight, small}}) {
    EXPECT_THROW_MSG(n.remove_all(ids), RangeError,
                     "constraint " + std::to_string(s.tight.value()) + refused);
    EXPECT_EQ(snapshot(n), before);
    EXPECT_EQ(n.constraints().size(), 150u);
  }
  n.remove_all(std::vector{s.tight, small, s.loose});
  EXPECT_EQ(n.constraints().size(), 147u);
  EXPECT_EQ(n.range(s.a, 0, Side::start), (Range{Limit::unbounded(), Limit::unbounded()}));
  EXPECT_EQ(n.range(b, 0, Side::start), (Range{Limit::unbounded(), Limit::unbounded()}));
}

TEST(Network, RemovedConstraintFreesItsBounds) {
  Network n(1, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  const AddResult m = n.add(box(a, b, {ax(Atom::m)}));
  ASSERT_TRUE(m);
  EXPECT_FALSE(n.add(box(a, b, {ax(Atom::b)})));
  n.remove(m.ids()[0]);
  EXPECT_TRUE(n.add(box(a, b, {ax(Atom::b)})));
  EXPECT_THROW_MSG(n.remove(m.ids()[0]), InvalidConstraint,
                   "no constraint " + std::to_string(m.ids()[0].value()) + " in the network");
}

// Objects by name, through the table's growth: every name found, in the network
// and in its copy, and names one character off (or a prefix) are not.
TEST(Network, FindsEveryObjectByName) {
  std::mt19937_64 rng(3);
  Network n(1, Fixed(), kFamily);
  std::vector<std::string> names;
  for (int k = 0; k < 2000; ++k) {
    std::string name(1, static_cast<char>('a' + rng() % 26));
    for (std::size_t len = rng() % 12; len > 0; --len) name += static_cast<char>('a' + rng() % 26);
    name += std::to_string(k);
    names.push_back(name);
    ASSERT_EQ(n.add_object(name).index(), static_cast<std::uint32_t>(k));
  }
  const Network copy = n;
  for (std::size_t k = 0; k < names.size(); ++k) {
    for (const Network* net : {static_cast<const Network*>(&n), &copy}) {
      const std::optional<ObjectId> o = net->find(names[k]);
      ASSERT_TRUE(o) << names[k];
      EXPECT_EQ(o->index(), k);
      EXPECT_FALSE(net->find(names[k] + "_"));
      EXPECT_FALSE(net->find(names[k].substr(0, names[k].size() - 1) + "_"));
    }
  }
  EXPECT_FALSE(n.find(""));
  EXPECT_THROW_MSG(n.add_object(names[7]), InvalidConstraint,
                   "object " + names[7] + " exists already");
}

TEST(Network, CopiesAreIndependent) {
  Network n(2, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  ASSERT_TRUE(n.add(box(a, b, {ax(Atom::b), ax(Atom::o)})));
  const std::vector<std::int64_t> before = snapshot(n);
  Network copy = n;
  ASSERT_TRUE(copy.add(at(a, {point(0), point(0)}, {point(1), point(1)})));
  const ObjectId c = copy.add_object("C");
  EXPECT_EQ(snapshot(n), before);
  EXPECT_EQ(n.object_count(), 2u);
  EXPECT_EQ(n.constraints().size(), 1u);
  EXPECT_FALSE(n.find("C"));
  EXPECT_EQ(copy.find("C"), c);
  ASSERT_TRUE(n.add(size(b, {point(3), point(3)})));
  EXPECT_EQ(copy.length(b, 0), Range::positive());
  EXPECT_EQ(copy.range(a, 0, Side::start), point(0));
  EXPECT_EQ(n.range(a, 0, Side::start), Range::all());
}

TEST(Network, IdsAndSources) {
  Network n(2, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  EXPECT_EQ(n.name(a), "A");
  EXPECT_EQ(n.find("B"), b);
  EXPECT_EQ(n.object(1), b);
  EXPECT_FALSE(n.find("a"));
  Constraint c = box(a, b, {ax(Atom::b), kAny});
  c.source = SourceLocation{"scene.ara", 7, 1, "A <b, *> B"};
  const AddResult r = n.add(c);
  ASSERT_TRUE(r);
  ASSERT_TRUE(n.find(r.ids()[0]));
  ASSERT_TRUE(n.find(r.ids()[0])->source);
  EXPECT_EQ(n.find(r.ids()[0])->source->line, 7);
  EXPECT_EQ(n.find(r.ids()[0])->source->text, "A <b, *> B");
  const AddResult two = n.add_all({size(a, {closed(1, 2), closed(1, 2)}), size(b, {point(1), {}})});
  ASSERT_TRUE(two);
  ASSERT_EQ(two.ids().size(), 2u);
  EXPECT_LT(r.ids()[0], two.ids()[0]);
  EXPECT_LT(two.ids()[0], two.ids()[1]);
  ASSERT_EQ(n.constraints().size(), 3u);
  EXPECT_EQ(n.constraints()[2].id, two.ids()[1]);
  EXPECT_FALSE(n.is_fixed(a));
  n.set_fixed(a);
  EXPECT_TRUE(n.is_fixed(a));
  // add_all is all or nothing.
  const std::vector<std::int64_t> before = snapshot(n);
  const AddResult bad = n.add_all({size(b, {point(1), {}}), box(a, b, {ax(Atom::bi), kAny})});
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.ids().size(), 2u);
  EXPECT_EQ(snapshot(n), before);
  EXPECT_EQ(n.constraints().size(), 3u);
}

// --- Grid semantics -------------------------------------------------------------

TEST(Network, Grid) {
  Network n(1, U(1), kFamily);
  EXPECT_EQ(n.grid(), U(1));
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  EXPECT_EQ(n.length(a, 0), at_least(1));  // x- < x+ read as x- + 1 <= x+
  ASSERT_TRUE(n.add(fix(a, {{0, 1}})));
  ASSERT_TRUE(n.add(box(a, b, {ax(Atom::b)})));
  EXPECT_EQ(n.range(b, 0, Side::start), at_least(2));
  EXPECT_EQ(n.range(b, 0, Side::end), at_least(3));
  // An open gap (0,1) has no grid point; the closed one has two.
  Network g(1, U(1)), exact(1);
  for (Network* m : {&g, &exact}) {
    const ObjectId c = m->add_object("C"), d = m->add_object("D");
    ASSERT_TRUE(m->add(size(c, {closed(1, 10)})));
    const bool ok = static_cast<bool>(m->add(box(c, d, {ax(Atom::b, {open(0, 1)})})));
    EXPECT_EQ(ok, m == &exact);
    EXPECT_TRUE(m->add(box(c, d, {ax(Atom::b, {closed(0, 1)})})));
  }
  // Meets then before stays inconsistent.
  Network h(1, U(1), kFamily);
  const ObjectId c = h.add_object("C"), d = h.add_object("D");
  ASSERT_TRUE(h.add(box(c, d, {ax(Atom::m)})));
  EXPECT_FALSE(h.add(box(c, d, {ax(Atom::b)})));
  // An interval of length below the grid cannot exist.
  EXPECT_FALSE(h.add(size(c, {open(0, 1)})));
  EXPECT_TRUE(h.add(size(c, {closed(0, 1)})));
  EXPECT_EQ(h.length(c, 0), point(1));
  EXPECT_THROW_MSG(Network(2, Fixed::from_millionths(-1)), InvalidConstraint,
                   "the grid must not be negative");
}

// --- Malformed constraints ----------------------------------------------------

TEST(Network, InvalidConstraints) {
  Network n(2, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  ASSERT_TRUE(n.add(box(a, b, {ax(Atom::o), kAny})));
  const std::vector<std::int64_t> before = snapshot(n);
  const Relation bo = Relation(Atom::b) | Relation(Atom::o);
  EXPECT_THROW_MSG(n.add(box(a, b, {kAny, ax(bo)})), InvalidConstraint,
                   "relation {b,o} is not convex; its convex closure is {b,m,o}");
  EXPECT_THROW_MSG(n.add(box(a, b, {ax(Relation(Atom::b) | Relation(Atom::bi)), kAny})),
                   InvalidConstraint, "relation {b,bi} is not convex; its convex closure is *");
  AxisRelation bounded_disjunction{
      Relation(Atom::b) | Relation(Atom::m), true, {closed(1, 2), {}, {}}};
  EXPECT_THROW_MSG(n.add(box(a, b, {bounded_disjunction, kAny})), InvalidConstraint,
                   "bounds on the disjunction {b,m} are not allowed; bounds go on a single "
                   "atomic relation");
  EXPECT_THROW_MSG(n.add(box(a, b, {ax(Relation::none()), kAny})), InvalidConstraint,
                   "the empty relation is not allowed");
  EXPECT_THROW_MSG(n.add(box(a, b, {ax(Atom::b, {closed(5, 2)}), kAny})), InvalidConstraint,
                   "gap range [5,2] is empty");
  EXPECT_THROW_MSG(n.add(box(a, b, {kAny, ax(Atom::o, {closed(1, 2), open(3, 3), {}})})),
                   InvalidConstraint, "gap range (3,3) is empty");
  EXPECT_THROW_MSG(n.add(size(a, {closed(1, 1), {Limit::closed(U(2)), Limit::opened(U(2))}})),
                   InvalidConstraint, "Size range [2,2) is empty");
  EXPECT_THROW_MSG(n.add(at(a, {}, {{}, closed(3, 1)})), InvalidConstraint,
                   "At range [3,1] is empty");
  EXPECT_THROW_MSG(n.add(at(a, {closed(0, 2000000000)}, {})), InvalidConstraint,
                   "At bound 2000000000 is out of range: at most 1e9 in magnitude");
  EXPECT_THROW_MSG(n.add(box(a, n.object(7), {kAny, kAny})), InvalidConstraint,
                   "no object 7 in the network");
  EXPECT_THROW_MSG(n.add_object("A"), InvalidConstraint, "object A exists already");
  // add_all checks everything before it changes anything.
  EXPECT_THROW(n.add_all({size(a, {closed(1, 2), {}}), box(a, b, {ax(bo), kAny})}),
               InvalidConstraint);
  EXPECT_THROW(n.metric(box(a, b, {ax(bo), kAny})), InvalidConstraint);
  EXPECT_EQ(snapshot(n), before);
  EXPECT_EQ(n.constraints().size(), 1u);
  EXPECT_EQ(n.object_count(), 2u);
  // The ids of refused constraints are not used up.
  const AddResult next = n.add(size(a, {closed(1, 2), {}}));
  ASSERT_TRUE(next);
  EXPECT_EQ(next.ids()[0].value(), 1u);
}

TEST(Network, MetricIsTaggedInternalAndChangesNothing) {
  Network n(2, Fixed(), kFamily);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  const std::vector<std::int64_t> before = snapshot(n);
  const auto edges = n.metric(box(a, b, {ax(Atom::m), kAny}));
  // A+ = B-: among the edges, both directions between A+ and B- with weight <= 0.
  const PointId a_end = n.point(a, 0, Side::end), b_start = n.point(b, 0, Side::start);
  int equalities = 0;
  for (const Edge& e : edges[0]) {
    EXPECT_EQ(e.tag, Stn::kInternal);
    if (e.bound == Bound::zero() &&
        ((e.from == a_end && e.to == b_start) || (e.from == b_start && e.to == a_end))) {
      ++equalities;
    }
  }
  EXPECT_EQ(equalities, 2);
  EXPECT_TRUE(edges[1].empty());
  EXPECT_TRUE(edges[2].empty());
  EXPECT_EQ(snapshot(n), before);
}

// A conflict is irreducible: its constraints are inconsistent together (in a
// fresh network), and dropping any one of them leaves a consistent rest.
TEST(Network, ConflictsAreIrreducible) {
  int inconsistent = 0;
  for (unsigned seed = 0; seed < 400; ++seed) {
    std::mt19937 rng(seed);
    const int n = 3 + static_cast<int>(rng() % 4);
    Network net(1, Fixed(), kFamily);
    for (int k = 0; k < n; ++k) net.add_object(object_name(k));
    std::vector<Constraint> cs;
    const Atom atoms[] = {Atom::b, Atom::m, Atom::o, Atom::d, Atom::s, Atom::f, Atom::eq};
    for (int k = 0; k < 2 * n; ++k) {
      const ObjectId a = net.object(rng() % n), b = net.object(rng() % n);
      if (rng() % 3 == 0) {
        const std::int64_t v = static_cast<std::int64_t>(rng() % 10);
        cs.push_back(at(a, {closed(v, v + 2)}, {at_least(v + 1)}));
      } else if (rng() % 2 == 0) {
        cs.push_back(box(a, b, {ax(Relation(atoms[rng() % 7]))}));
      } else {
        cs.push_back(size(a, {closed(1 + rng() % 3, 4 + rng() % 3)}));
      }
    }
    Network trial = net;
    const AddResult r = trial.add_all(cs);
    if (r) continue;
    ++inconsistent;
    std::vector<Constraint> conflict;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i])) {
        conflict.push_back(cs[i]);
      }
    }
    ASSERT_FALSE(conflict.empty());
    Network together = net;
    EXPECT_FALSE(together.add_all(conflict)) << "seed " << seed;
    for (std::size_t drop = 0; drop < conflict.size(); ++drop) {
      std::vector<Constraint> rest = conflict;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(drop));
      Network fresh = net;
      EXPECT_TRUE(fresh.add_all(rest))
          << "seed " << seed << ": constraint " << drop << " of the conflict is not needed";
    }
  }
  EXPECT_GT(inconsistent, 100);
}

}  // namespace
}  // namespace araplus

// --- Misuse of the API ----------------------------------------------------------

namespace araplus {
namespace {

TEST(NetworkApi, AnAxisTheNetworkLacksIsRefused) {
  Network n(1);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  EXPECT_THROW_MSG(n.add(box(a, b, {ax(Atom::b), ax(Atom::b)})), InvalidConstraint,
                   "a relation on the y axis, which a 1-D network does not have");
  EXPECT_THROW_MSG(n.add(size(a, {closed(1, 2), closed(1, 2)})), InvalidConstraint,
                   "a Size bound on the y axis, which a 1-D network does not have");
  EXPECT_THROW_MSG(n.add(at(a, {point(0), point(0)}, {point(1), point(1)})), InvalidConstraint,
                   "an At bound on the y axis, which a 1-D network does not have");
  Network n2(2);
  const ObjectId c = n2.add_object("C"), d = n2.add_object("D");
  EXPECT_THROW_MSG(n2.add(box(c, d, {kAny, kAny, ax(Atom::m)})), InvalidConstraint,
                   "a relation on the z axis, which a 2-D network does not have");
  EXPECT_THROW_MSG((void)n2.range(c, 2, Side::start), InvalidConstraint,
                   "no axis 2 in a 2-D network");
  EXPECT_THROW_MSG((void)n2.length(c, -1), InvalidConstraint, "no axis -1 in a 2-D network");
  // The axes it has work as before, and nothing was changed by the refusals.
  EXPECT_TRUE(n.add(box(a, b, {ax(Atom::b)})));
  EXPECT_EQ(n.constraints().size(), 1u);
  EXPECT_TRUE(n2.add(box(c, d, {ax(Atom::b), kAny})));
}

TEST(NetworkApi, AnObjectOfAnotherNetworkIsRefused) {
  Network mine, theirs;
  const ObjectId a = mine.add_object("A");
  mine.add_object("B");
  const ObjectId x = theirs.add_object("X"), y = theirs.add_object("Y");
  // The indices fit, the network does not.
  EXPECT_THROW_MSG(mine.add(box(x, y, {ax(Atom::b), kAny})), InvalidConstraint,
                   "object 0 belongs to another network");
  EXPECT_THROW_MSG(mine.add(box(a, y, {ax(Atom::b), kAny})), InvalidConstraint,
                   "object 1 belongs to another network");
  EXPECT_THROW_MSG((void)mine.name(x), InvalidConstraint, "object 0 belongs to another network");
  EXPECT_THROW_MSG((void)mine.range(x, 0, Side::end), InvalidConstraint,
                   "object 0 belongs to another network");
  EXPECT_THROW_MSG(mine.set_fixed(y), InvalidConstraint, "object 1 belongs to another network");
  EXPECT_THROW_MSG((void)mine.object(2), InvalidConstraint, "no object 2 in the network");
  EXPECT_TRUE(mine.constraints().empty());
  // A copy, and a problem's networks, share the ids.
  const Network copy = mine;
  EXPECT_EQ(copy.name(a), "A");
  Problem p;
  const ObjectId pa = p.object("A");
  EXPECT_EQ(p.network().name(pa), "A");
  EXPECT_EQ(p.network().family(), p.family);
  EXPECT_THROW_MSG((void)mine.name(pa), InvalidConstraint, "object 0 belongs to another network");
  EXPECT_THROW_MSG((void)p.id(1), InvalidConstraint, "no object 1 in the problem");
}

TEST(NetworkApi, AConflictCarriesItsConstraintsKeptAndRefused) {
  const Problem p = read_problem("A <b[10,15], *> B  # kept\nB <b, *> C\nC <b, *> A\n", "f.ara");
  Network n = p.network();
  std::vector<Constraint> first(p.constraints.begin(), p.constraints.begin() + 2);
  const AddResult kept = n.add_all(first);
  ASSERT_TRUE(kept);
  const AddResult r = n.add(p.constraints[2]);
  ASSERT_FALSE(r);
  ASSERT_EQ(r.conflict().size(), 3u);
  ASSERT_EQ(r.conflicting().size(), 3u);
  std::vector<std::int64_t> lines;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.conflicting()[i].id, r.conflict()[i]);
    ASSERT_TRUE(r.conflicting()[i].constraint.source);
    lines.push_back(r.conflicting()[i].constraint.source->line);
  }
  EXPECT_EQ(lines, (std::vector<std::int64_t>{1, 2, 3}));
  // The refused one is not in the network, which is as it was; the result has it.
  EXPECT_FALSE(n.find(r.ids()[0]));
  ASSERT_NE(r.find(r.ids()[0]), nullptr);
  EXPECT_EQ(r.find(r.ids()[0])->constraint.source->text, "C <b, *> A");
  ASSERT_TRUE(n.find(kept.ids()[0]));
  EXPECT_EQ(n.find(kept.ids()[0])->source->text, "A <b[10,15], *> B");
  EXPECT_EQ(r.find(kept.ids()[1])->constraint.source->line, 2);
}

TEST(NetworkApi, EnumsHaveNames) {
  EXPECT_EQ(to_string(Side::start), "start");
  EXPECT_EQ(to_string(Side::end), "end");
  EXPECT_EQ(to_string(Atom::bi), "bi");
  EXPECT_EQ(to_string(Atom::eq), "eq");
  EXPECT_EQ(to_string(Endpoint::b_end), "B+");
}

TEST(NetworkApi, ProblemOfANetworkKeepsIdsAndOrder) {
  Network n(1);
  const ObjectId a = n.add_object("A"), b = n.add_object("B");
  n.set_fixed(b);
  ASSERT_TRUE(n.add(box(a, b, {ax(Atom::m)})));
  const std::vector<Constraint> more{box(b, a, {ax(Atom::m)})};
  const Problem p = problem_of(n, more);
  EXPECT_EQ(p.dimensions, 1);
  EXPECT_EQ(p.names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{false, true}));
  ASSERT_EQ(p.constraints.size(), 2u);
  EXPECT_FALSE(p.network().add_all(p.constraints));  // a m b and b m a
  EXPECT_EQ(p.network().name(a), "A");
}

}  // namespace
}  // namespace araplus
