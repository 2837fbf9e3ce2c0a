// AnchoredStn against the Stn itself: the same origin edges added to both give
// the same answers and the same distance between every pair of points.
#include "araplus/anchored.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <random>

#include "units.h"

using namespace araplus;

namespace {

using test::M;

Bound random_bound(std::mt19937& rng, int lo, int hi) {
  std::uniform_int_distribution<int> value(lo, hi);
  return Bound::of(fixed_from_int(value(rng)), rng() % 2 == 0);
}

}  // namespace

TEST(AnchoredStn, AgreesWithIncrementalStnOnRandomOriginEdges) {
  int rejected = 0, accepted = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    const int n = 2 + static_cast<int>(rng() % 8);
    Stn base;
    for (int i = 0; i < n; ++i) base.add_point();
    // A consistent base: random edges between non-origin points, rejected ones skipped.
    for (int k = 0; k < 3 * n; ++k) {
      const PointId a = base.point(1 + rng() % n), b = base.point(1 + rng() % n);
      const Edge e{a, b, random_bound(rng, -3, 8), static_cast<std::uint32_t>(k)};
      base.add(std::span(&e, 1));
    }
    Stn full = base;
    AnchoredStn anchored(base);
    for (int k = 0; k < 2 * n; ++k) {
      const PointId p = base.point(1 + rng() % n);
      const bool into = rng() % 2 == 0;
      const Edge e = into ? Edge{p, base.origin(), random_bound(rng, -10, 4), 100u}
                          : Edge{base.origin(), p, random_bound(rng, -4, 10), 100u};
      const bool ok = anchored.add(e);
      ASSERT_EQ(ok, bool(full.add(std::span(&e, 1)))) << "seed " << seed;
      ok ? ++accepted : ++rejected;
      for (std::size_t i = 0; i < base.size(); ++i) {
        for (std::size_t j = 0; j < base.size(); ++j) {
          ASSERT_EQ(anchored.distance(base.point(i), base.point(j)),
                    full.distance(base.point(i), base.point(j)))
              << "seed " << seed << " pair " << i << "," << j;
        }
        ASSERT_EQ(anchored.range(base.point(i)), full.range(base.point(i)));
      }
    }
  }
  // Both outcomes must be exercised for the comparison to mean anything.
  EXPECT_GT(accepted, 500);
  EXPECT_GT(rejected, 200);
}

namespace {

// The base of the batch tests: points a = 1 and b = 2 with x_b - x_a <= -2.
const Edge kGap{PointId::at(1), PointId::at(2), Bound::le(fixed_from_int(-2)), 0};

// On top of kGap: x_a = 5 forces x_b <= 3, so the batch that also asks x_b > 3
// is refused whole; without its last edge it is kept.
template <class A>
void expect_batch_all_or_nothing(A& s) {
  const PointId o = PointId::at(0), a = kGap.from, b = kGap.to;
  const std::array<Edge, 3> edges{Edge{o, a, Bound::le(fixed_from_int(5)), 1},
                                  Edge{a, o, Bound::le(fixed_from_int(-5)), 1},
                                  Edge{b, o, Bound::lt(fixed_from_int(-3)), 2}};
  EXPECT_FALSE(s.add(edges));
  EXPECT_EQ(s.range(a), Range::all());
  EXPECT_EQ(s.range(b), Range::all());
  EXPECT_TRUE(s.add(std::span(edges).first(2)));
  EXPECT_EQ(s.range(a), Range::point(fixed_from_int(5)));
  EXPECT_EQ(s.range(b).hi, Limit::closed(fixed_from_int(3)));
}

}  // namespace

TEST(AnchoredStn, BatchIsAllOrNothing) {
  Stn base;
  base.add_point();
  base.add_point();
  ASSERT_TRUE(base.add(std::span(&kGap, 1)));
  AnchoredStn s(base);
  expect_batch_all_or_nothing(s);
}

// Levels: random pushes, origin edges (accepted and rejected) and pops; each pop
// gives back every distance and range as at its push, against a copy; a
// rejection names the tag of the bound it ran into, or kInternal for the base.
TEST(AnchoredStn, LevelsRestoreEveryBound) {
  int pops = 0, named = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    const int n = 2 + static_cast<int>(rng() % 8);
    Stn base;
    for (int i = 0; i < n; ++i) base.add_point();
    for (int k = 0; k < 2 * n; ++k) {
      const PointId a = base.point(1 + rng() % n), b = base.point(1 + rng() % n);
      const Edge e{a, b, random_bound(rng, -3, 8), static_cast<std::uint32_t>(k)};
      base.add(std::span(&e, 1));
    }
    AnchoredStn s(base);
    std::vector<AnchoredStn> copies;
    for (int step = 0; step < 40; ++step) {
      const unsigned what = rng() % 4;
      if (what == 0) {
        copies.push_back(s);
        s.push_level();
      } else if (what == 1 && !copies.empty()) {
        s.pop_level();
        for (std::size_t i = 0; i < base.size(); ++i) {
          ASSERT_EQ(s.range(base.point(i)), copies.back().range(base.point(i)));
          for (std::size_t j = 0; j < base.size(); ++j) {
            ASSERT_EQ(s.distance(base.point(i), base.point(j)),
                      copies.back().distance(base.point(i), base.point(j)));
          }
        }
        copies.pop_back();
        ++pops;
      } else {
        const PointId p = base.point(1 + rng() % n);
        const auto tag = static_cast<std::uint32_t>(step);
        const Edge e = rng() % 2 == 0 ? Edge{p, base.origin(), random_bound(rng, -10, 4), tag}
                                      : Edge{base.origin(), p, random_bound(rng, -4, 10), tag};
        std::uint32_t blocker = 12345;
        if (!s.add(e, &blocker)) {
          ASSERT_TRUE(blocker == kInternal || blocker < tag) << "seed " << seed;
          named += blocker != kInternal;
        }
      }
    }
    EXPECT_EQ(s.levels(), copies.size());
  }
  EXPECT_GT(pops, 1000);
  EXPECT_GT(named, 100);
}

// A refused edge names the bound it ran into: an upper bound refused by a lower
// one gives the lower one's tag and the other way round, for bounds of edges
// added earlier (at a level, and after it through another point) and of the
// base (kInternal), while the other bound of the same point has another tag.
TEST(AnchoredStn, RefusalNamesTheBoundItRanInto) {
  const PointId o = PointId::at(0), a = kGap.from, b = kGap.to;
  const auto le = [](int v) { return Bound::le(fixed_from_int(v)); };
  Stn base;
  base.add_point();
  base.add_point();
  // x_b - x_a <= -2, x_a >= 1, x_b >= -50, x_b <= 50.
  const std::array<Edge, 4> edges{kGap, Edge{a, o, le(-1), 0}, Edge{b, o, le(50), 0},
                                  Edge{o, b, le(50), 0}};
  ASSERT_TRUE(base.add(edges));
  AnchoredStn s(base);
  // The tag the refusal of `e` names; 12345 when `e` is accepted.
  const auto blocker_of = [&s](const Edge& e) {
    std::uint32_t blocker = 12345;
    return s.add(e, &blocker) ? 12345u : blocker;
  };

  s.push_level();
  ASSERT_TRUE(s.add(Edge{o, a, le(5), 1}));          // x_a <= 5, so x_b <= 3
  EXPECT_EQ(blocker_of(Edge{b, o, le(-4), 2}), 1u);  // x_b >= 4: by x_b <= 3 (from tag 1)
  ASSERT_TRUE(s.add(Edge{a, o, le(-3), 3}));         // x_a >= 3
  EXPECT_EQ(blocker_of(Edge{o, a, le(2), 4}), 3u);   // x_a <= 2: by x_a >= 3
  EXPECT_EQ(blocker_of(Edge{a, o, le(-6), 5}), 1u);  // x_a >= 6: by x_a <= 5
  s.pop_level();

  ASSERT_TRUE(s.add(Edge{o, a, le(40), 6}));                 // x_a <= 40, so x_b <= 38
  EXPECT_EQ(blocker_of(Edge{o, a, le(0), 7}), kInternal);    // x_a <= 0: by the base's x_a >= 1
  EXPECT_EQ(blocker_of(Edge{b, o, le(-39), 8}), 6u);         // x_b >= 39: by x_b <= 38 (tag 6)
  EXPECT_EQ(blocker_of(Edge{o, b, le(-60), 9}), kInternal);  // x_b <= -60: by x_b >= -50
  ASSERT_TRUE(s.add(Edge{b, o, le(-30), 10}));               // x_b >= 30
  EXPECT_EQ(blocker_of(Edge{o, b, le(20), 11}), 10u);        // x_b <= 20: by x_b >= 30
}

// Bounds too large for the unchecked sum (past 2^61 raw) take Bound's checked
// one: the same bounds, and a RangeError where the sum does not fit.
TEST(AnchoredStn, FarBoundsTakeTheCheckedSum) {
  const PointId o = PointId::at(0), a = kGap.from, b = kGap.to;
  Stn base;
  base.add_point();
  base.add_point();
  ASSERT_TRUE(base.add(std::span(&kGap, 1)));
  const Fixed far = Fixed::from_millionths(std::int64_t{1} << 61);  // raw 2^62 + 1
  AnchoredStn s(base);
  ASSERT_TRUE(s.add(Edge{o, a, Bound::le(far), 1}));
  EXPECT_EQ(s.range(a).hi, Limit::closed(far));
  EXPECT_EQ(s.range(b).hi, Limit::closed(far - fixed_from_int(2)));
  ASSERT_TRUE(s.add(Edge{b, o, Bound::lt(far), 2}));  // x_b > -far
  EXPECT_EQ(s.range(a).lo, Limit::opened(-far + fixed_from_int(2)));
  // The largest finite bound plus d(b, a) = 5 does not fit.
  const Edge back{b, a, Bound::le(fixed_from_int(5)), 0};
  ASSERT_TRUE(base.add(std::span(&back, 1)));
  AnchoredStn t(base);
  const Bound largest = Bound::from_raw(std::numeric_limits<std::int64_t>::max() - 1);
  EXPECT_THROW(t.add(Edge{o, b, largest, 3}), RangeError);
}

// AnchoredEdges against the closed Stn: the same origin edges added to both give
// the same verdicts, ranges and pairwise distances, on bases of random edges
// (some touching the origin, some strict) from tiny to a few hundred points,
// chains among them so that an added bound runs far.
TEST(AnchoredEdges, AgreesWithTheClosedStnOnRandomOriginEdges) {
  int rejected = 0, accepted = 0, separations = 0;
  for (unsigned seed = 0; seed < 400; ++seed) {
    std::mt19937 rng(seed);
    const int n =
        seed % 10 == 0 ? 100 + static_cast<int>(rng() % 200) : 2 + static_cast<int>(rng() % 12);
    Stn base;
    for (int i = 0; i < n; ++i) base.add_point();
    for (int k = 0; k < 3 * n; ++k) {
      const bool chain = k < n - 1 && rng() % 2 == 0;
      const PointId a = chain ? base.point(1 + k) : base.point(rng() % (n + 1));
      const PointId b = chain ? base.point(2 + k) : base.point(rng() % (n + 1));
      const Edge e{a, b, random_bound(rng, -3, 8), static_cast<std::uint32_t>(k)};
      base.add(std::span(&e, 1));
    }
    std::optional<AnchoredEdges> sparse = AnchoredEdges::of(base.edges(), base.size());
    ASSERT_TRUE(sparse) << "seed " << seed;
    // The largest forced separation, by the matrix's every pair.
    Fixed separation;
    for (std::size_t q = 1; q < base.size(); ++q) {
      for (std::size_t p = 1; p < base.size(); ++p) {
        const Bound b = base.distance(base.point(q), base.point(p));
        if (p != q && b.is_finite()) separation = std::max(separation, -b.value());
      }
    }
    ASSERT_EQ(sparse->largest_separation(), separation) << "seed " << seed;
    separations += separation > Fixed();
    Stn full = base;
    // Every third base framed first (every point bounded both ways, far out),
    // so that distances take the A* search; the others stay partly unbounded.
    if (seed % 3 == 0) {
      std::vector<Edge> frame;
      for (std::size_t i = 1; i < base.size(); ++i) {
        frame.push_back(Edge{base.origin(), base.point(i), Bound::le(fixed_from_int(100000)), 7u});
        frame.push_back(Edge{base.point(i), base.origin(), Bound::le(fixed_from_int(100000)), 7u});
      }
      ASSERT_TRUE(sparse->add(frame));
      ASSERT_TRUE(full.add(frame));
    }
    const int adds = n > 20 ? 12 : 2 * n;
    for (int k = 0; k < adds; ++k) {
      // One edge, or a batch of a few (all or none), as the frames come.
      std::vector<Edge> batch;
      for (int b = rng() % 3 == 0 ? 2 + static_cast<int>(rng() % 3) : 1; b > 0; --b) {
        const PointId p = base.point(1 + rng() % n);
        const bool into = rng() % 2 == 0;
        batch.push_back(into ? Edge{p, base.origin(), random_bound(rng, -10, 4), 100u}
                             : Edge{base.origin(), p, random_bound(rng, -4, 10), 100u});
      }
      const bool ok = batch.size() == 1 ? sparse->add(batch[0]) : sparse->add(batch);
      ASSERT_EQ(ok, bool(full.add(batch))) << "seed " << seed;
      ok ? ++accepted : ++rejected;
      for (std::size_t i = 0; i < base.size(); ++i) {
        ASSERT_EQ(sparse->range(base.point(i)), full.range(base.point(i))) << "seed " << seed;
      }
      for (int t = 0; t < 20; ++t) {
        const PointId i = base.point(rng() % base.size()), j = base.point(rng() % base.size());
        ASSERT_EQ(sparse->distance(i, j), full.distance(i, j))
            << "seed " << seed << " pair " << i.index() << "," << j.index();
      }
    }
  }
  EXPECT_GT(accepted, 1500);
  EXPECT_GT(rejected, 500);
  EXPECT_GT(separations, 100);
}

TEST(AnchoredEdges, BatchIsAllOrNothing) {
  std::optional<AnchoredEdges> s = AnchoredEdges::of(std::span(&kGap, 1), 3);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->largest_separation(), fixed_from_int(2));
  expect_batch_all_or_nothing(*s);
  EXPECT_EQ(s->distance(kGap.from, kGap.to), Bound::le(fixed_from_int(-2)));
  EXPECT_EQ(s->distance(kGap.to, kGap.from), Bound::infinity());
}

TEST(AnchoredEdges, InconsistentEdgesHaveNone) {
  const std::array<Edge, 2> cycle{
      Edge{PointId::at(1), PointId::at(2), Bound::le(fixed_from_int(3)), 0},
      Edge{PointId::at(2), PointId::at(1), Bound::lt(fixed_from_int(-3)), 1}};
  EXPECT_FALSE(AnchoredEdges::of(cycle, 3));
  EXPECT_TRUE(AnchoredEdges::of(std::span(cycle).first(1), 3));
}

// The lazy bounds of AnchoredEdges against the closed Stn, as the centring uses
// them: fixes (a point or two pinned, all or nothing), some refused, on chains
// that carry each fix far, with few queries between them (a range here, a
// distance there), so that queued labels wait across many additions.
TEST(AnchoredEdges, LazyBoundsAgreeWithTheClosedStnUnderFixesAndFewQueries) {
  int rejected = 0, accepted = 0, queries = 0;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(seed);
    const int n = 10 + static_cast<int>(rng() % 120);
    Stn base;
    for (int i = 0; i < n; ++i) base.add_point();
    // A chain one way or the other (strict or not gaps), plus a few random edges.
    const bool forward = rng() % 2 == 0;
    for (int k = 1; k < n; ++k) {
      const PointId a = base.point(forward ? k : k + 1), b = base.point(forward ? k + 1 : k);
      const Edge e{b, a, random_bound(rng, -3, 0), static_cast<std::uint32_t>(k)};
      base.add(std::span(&e, 1));
    }
    for (int k = 0; k < n / 4; ++k) {
      const PointId a = base.point(1 + rng() % n), b = base.point(1 + rng() % n);
      const Edge e{a, b, random_bound(rng, -2, 12), static_cast<std::uint32_t>(n + k)};
      base.add(std::span(&e, 1));
    }
    std::optional<AnchoredEdges> sparse = AnchoredEdges::of(base.edges(), base.size());
    ASSERT_TRUE(sparse) << "seed " << seed;
    Stn full = base;
    if (seed % 2 == 0) {  // framed: distances by A*
      std::vector<Edge> frame;
      for (std::size_t i = 1; i < base.size(); ++i) {
        frame.push_back(Edge{base.origin(), base.point(i), Bound::le(fixed_from_int(1000)), 7u});
        frame.push_back(Edge{base.point(i), base.origin(), Bound::le(fixed_from_int(1000)), 7u});
      }
      ASSERT_TRUE(sparse->add(frame));
      ASSERT_TRUE(full.add(frame));
    }
    // A value for p: inside its range (an end, or the middle), now and then outside.
    const auto value_for = [&](PointId p) {
      const Range r = full.range(p);
      const Fixed lo = r.lo.infinite ? r.hi.value - fixed_from_int(5) : r.lo.value;
      const Fixed hi = r.hi.infinite ? lo + fixed_from_int(5) : r.hi.value;
      switch (rng() % 6) {
        case 0:
          return lo;
        case 1:
          return hi;
        case 2:
          return lo - fixed_from_int(1);
        default:
          return Fixed::from_millionths((lo.millionths() + hi.millionths()) / 2);
      }
    };
    const auto pin = [&](std::vector<Edge>& batch, PointId p, Fixed v) {
      batch.push_back(Edge{base.origin(), p, Bound::le(v), 100u});
      batch.push_back(Edge{p, base.origin(), Bound::le(-v), 100u});
    };
    for (int k = 0; k < n; ++k) {
      std::vector<Edge> batch;
      const PointId p = base.point(1 + rng() % n);
      pin(batch, p, value_for(p));
      if (rng() % 2 == 0) {
        const PointId q = base.point(1 + rng() % n);
        pin(batch, q, value_for(q));
      }
      if (rng() % 4 == 0) batch.erase(batch.end() - 1 - rng() % 2);  // one side only
      const bool ok = batch.size() == 1 ? sparse->add(batch[0]) : sparse->add(batch);
      ASSERT_EQ(ok, bool(full.add(batch))) << "seed " << seed << " step " << k;
      ok ? ++accepted : ++rejected;
      if (rng() % 2 == 0) {  // toward or from the point just fixed, through waiting labels
        const std::size_t off = 2 + rng() % 4, at = p.index();
        const std::size_t a = rng() % 2 == 0 ? at + off : (at > off ? at - off : 0);
        const PointId i = base.point(std::min(a, base.size() - 1));
        ASSERT_EQ(sparse->distance(i, p), full.distance(i, p)) << "seed " << seed << " step " << k;
        ASSERT_EQ(sparse->distance(p, i), full.distance(p, i)) << "seed " << seed << " step " << k;
      }
      if (rng() % 3 == 0) {
        const PointId i = base.point(rng() % base.size());
        ASSERT_EQ(sparse->range(i), full.range(i)) << "seed " << seed << " step " << k;
        ++queries;
      }
      if (rng() % 2 == 0) {
        // Often a few links apart on the chain, where a path may beat the origin's.
        const std::size_t a = rng() % base.size();
        const std::size_t b =
            rng() % 2 == 0 ? rng() % base.size() : std::min(base.size() - 1, a + 1 + rng() % 4);
        const PointId i = base.point(rng() % 2 == 0 ? a : b),
                      j = base.point(i == base.point(a) ? b : a);
        ASSERT_EQ(sparse->distance(i, j), full.distance(i, j)) << "seed " << seed << " step " << k;
        ++queries;
      }
    }
    for (std::size_t i = 0; i < base.size(); ++i) {
      ASSERT_EQ(sparse->range(base.point(i)), full.range(base.point(i))) << "seed " << seed;
    }
  }
  EXPECT_GT(accepted, 3000);
  EXPECT_GT(rejected, 3000);
  EXPECT_GT(queries, 5000);
}
