// SPDX-License-Identifier: MIT
// Tests of the edges layer: path weights, the magnitude guard per pair, negative
// cycles (a zero-sum strict cycle counts) and the deletion filter's irreducible
// conflicts, against a Floyd-Warshall oracle over (value, strict) pairs.
#include "araplus/edges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

#include "units.h"

namespace araplus {
namespace {

using test::M;

Edge edge(std::uint32_t from, std::uint32_t to, Bound b, std::uint32_t tag) {
  return Edge{PointId::at(from), PointId::at(to), b, tag};
}

// The oracle: consistency of `edges` over `n` points by the textbook closure on
// (value, strict) pairs, strictness by a flag.
bool consistent(const std::vector<Edge>& edges, std::size_t n) {
  struct Gap {
    bool inf = true;
    std::int64_t v = 0;
    bool strict = false;
    bool operator<(const Gap& o) const {
      if (inf || o.inf) return !inf && o.inf;
      return v < o.v || (v == o.v && strict && !o.strict);
    }
  };
  std::vector<std::vector<Gap>> d(n, std::vector<Gap>(n));
  for (std::size_t i = 0; i < n; ++i) d[i][i] = {false, 0, false};
  for (const Edge& e : edges) {
    if (e.bound.is_infinite()) continue;
    const Gap g{false, e.bound.value().millionths(), e.bound.strict()};
    if (g < d[e.from.index()][e.to.index()]) d[e.from.index()][e.to.index()] = g;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (d[i][k].inf || d[k][j].inf) continue;
        const Gap via{false, d[i][k].v + d[k][j].v, d[i][k].strict || d[k][j].strict};
        if (via < d[i][j]) d[i][j] = via;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (d[i][i] < Gap{false, 0, false}) return false;
  }
  return true;
}

std::vector<Edge> among(const std::vector<Edge>& edges, const std::vector<std::uint32_t>& tags) {
  std::vector<Edge> out;
  for (const Edge& e : edges) {
    if (e.tag == kInternal || std::count(tags.begin(), tags.end(), e.tag)) out.push_back(e);
  }
  return out;
}

TEST(Edges, PathWeightOrderAndPacking) {
  const Bound bounds[] = {Bound::lt(M(-3)),
                          Bound::le(M(-3)),
                          Bound::lt(M(0)),
                          Bound::le(M(0)),
                          Bound::lt(M(7)),
                          Bound::le(M(7)),
                          Bound::le(M(-1000000000000000))};
  for (Bound x : bounds) {
    EXPECT_EQ(PathWeight::of(x).raw(), x.raw()) << x.to_string();
    for (Bound y : bounds) {
      // The order of weights is the order of bounds, and addition is bound addition.
      EXPECT_EQ(PathWeight::of(x) < PathWeight::of(y), x < y);
      EXPECT_EQ((PathWeight::of(x) + PathWeight::of(y)).raw(), (x + y).raw());
    }
  }
  // Two strict edges are lighter than one at the same sum.
  const PathWeight two = PathWeight::of(Bound::lt(M(1))) + PathWeight::of(Bound::lt(M(1)));
  const PathWeight one = PathWeight::of(Bound::lt(M(2))) + PathWeight::of(Bound::le(M(0)));
  EXPECT_TRUE(two < one);
  EXPECT_EQ(two.strict(), 2);
  EXPECT_EQ(two.sum(), 2);
}

TEST(Edges, ZeroSumStrictCycleIsNegative) {
  // 0 -> 1 -> 2 -> 0 of weight 2 + 3 - 5 = 0, one edge strict; a weak loop is not.
  const std::vector<Edge> cycle{edge(0, 1, Bound::le(M(2)), 30), edge(1, 2, Bound::lt(M(3)), 10),
                                edge(2, 0, Bound::le(M(-5)), kInternal),
                                edge(0, 2, Bound::le(M(100)), 20)};
  EXPECT_EQ(negative_cycle(cycle, 3), (std::vector<std::uint32_t>{10, 30}));
  const std::vector<Edge> weak{edge(0, 1, Bound::le(M(2)), 30), edge(1, 2, Bound::le(M(3)), 10),
                               edge(2, 0, Bound::le(M(-5)), 40)};
  EXPECT_TRUE(negative_cycle(weak, 3).empty());
  const std::vector<Edge> loop{edge(1, 1, Bound::lt(M(0)), 8)};
  EXPECT_EQ(negative_cycle(loop, 3), (std::vector<std::uint32_t>{8}));
}

// The deletion filter on random inconsistent sets over 1 to 3 axes: the result
// is inconsistent on the axis it names, and without any one of its tags every
// axis is consistent.
TEST(Edges, IrreducibleConflicts) {
  std::mt19937_64 rng(21);
  int checked = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + round % 6;
    const int dims = 1 + round % 3;
    const std::uint32_t tags = 3 + static_cast<std::uint32_t>(rng() % 10);
    std::vector<std::vector<Edge>> axes(static_cast<std::size_t>(dims));
    for (auto& axis : axes) {
      for (std::uint32_t p = 1; p < n; p += 2) {  // some internal edges
        axis.push_back(edge(p, p - 1, Bound::lt(M(0)), kInternal));
      }
      for (std::uint32_t t = 0; t < tags; ++t) {  // each tag on some axes
        if (rng() % 2 == 0) continue;
        const auto from = static_cast<std::uint32_t>(rng() % n);
        const auto to = static_cast<std::uint32_t>(rng() % n);
        const std::int64_t v = static_cast<std::int64_t>(rng() % 9) - 4;
        axis.push_back(edge(from, to, Bound::of(M(v), rng() % 2 == 0), t));
      }
    }
    int first = -1;
    std::vector<std::uint32_t> cycle;
    for (int b = 0; b < dims && first < 0; ++b) {
      cycle = negative_cycle(axes[b], n);
      if (!cycle.empty()) first = b;
    }
    if (first < 0) continue;
    int axis = first;
    const std::vector<std::uint32_t> conflict = irreducible(cycle, axes, n, axis);
    ASSERT_FALSE(conflict.empty());
    ASSERT_TRUE(std::is_sorted(conflict.begin(), conflict.end()));
    ASSERT_FALSE(consistent(among(axes[axis], conflict), n)) << "round " << round;
    for (std::size_t k = 0; k < conflict.size(); ++k) {
      std::vector<std::uint32_t> fewer = conflict;
      fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(k));
      for (int b = 0; b < dims; ++b) {
        ASSERT_TRUE(consistent(among(axes[b], fewer), n)) << "round " << round;
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(Edges, MagnitudeGuardCountsEachPairOnce) {
  MagnitudeGuard g;
  std::vector<MagnitudeGuard::Change> trail;
  const Fixed big = M(std::int64_t{1} << 57);  // raw 2^58 + 1
  for (int k = 0; k < 100; ++k) g.count(edge(0, 1, Bound::le(big), 1), trail);
  EXPECT_EQ(g.total(), magnitude(Bound::le(big)));
  EXPECT_EQ(trail.size(), 1u);
  // A tighter parallel edge replaces the pair's magnitude, a looser one counts nothing.
  g.count(edge(0, 1, Bound::le(-big), 2), trail);
  EXPECT_EQ(g.total(), magnitude(Bound::le(-big)));
  g.count(edge(0, 1, Bound::le(M(0)), 3), trail);
  EXPECT_EQ(trail.size(), 2u);
  // The reverse pair is another pair.
  g.count(edge(1, 0, Bound::le(big), 4), trail);
  g.count(edge(1, 2, Bound::le(big), 5), trail);  // 3 (2^58 + 1) - 2 in all
  const std::uint64_t before = g.total();
  EXPECT_EQ(before, 3 * ((std::uint64_t{1} << 58) + 1) - 2);
  try {
    g.count(edge(2, 0, Bound::le(big), 6), trail);  // 2^60 + 2
    FAIL() << "no ExactRangeError";
  } catch (const ExactRangeError& e) {
    EXPECT_EQ(e.tag(), 6u);
    EXPECT_STREQ(e.what(), "the bounds of the network sum past the exact range (2^60 millionths)");
  }
  EXPECT_EQ(g.total(), before);
  // Reverting the trail in reverse gives every count back.
  while (!trail.empty()) {
    g.revert(trail.back());
    trail.pop_back();
  }
  EXPECT_EQ(g.total(), 0u);
}

// The guard's table grows and deletes by shifting entries back; on random
// counts and reverts its total stays that of a map of each pair's tightest.
TEST(Edges, MagnitudeGuardAgreesWithAMapOfPairs) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 20; ++round) {
    MagnitudeGuard g;
    std::vector<MagnitudeGuard::Change> trail;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::int64_t>> oracle;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> counted;  // the pair of each trail entry
    const std::uint32_t points = 2 + static_cast<std::uint32_t>(rng() % 60);
    auto total = [&] {
      std::uint64_t t = 0;
      for (const auto& [pair, raws] : oracle) {
        if (!raws.empty()) t += magnitude(Bound::from_raw(raws.back()));
      }
      return t;
    };
    for (int step = 0; step < 3000; ++step) {
      if (!trail.empty() && rng() % 3 == 0) {
        g.revert(trail.back());
        trail.pop_back();
        oracle[counted.back()].pop_back();
        counted.pop_back();
      } else {
        const auto from = static_cast<std::uint32_t>(rng() % points);
        const auto to = static_cast<std::uint32_t>(rng() % points);
        const Bound b = Bound::of(M(static_cast<std::int64_t>(rng() % 2001) - 1000), rng() % 2);
        const std::size_t before = trail.size();
        g.count(edge(from, to, b, 1), trail);
        auto& raws = oracle[{from, to}];
        if (raws.empty() || b.raw() < raws.back()) {
          ASSERT_EQ(trail.size(), before + 1);
          raws.push_back(b.raw());
          counted.emplace_back(from, to);
        } else {
          ASSERT_EQ(trail.size(), before);
        }
      }
      ASSERT_EQ(g.total(), total()) << "round " << round << " step " << step;
    }
  }
}

// The lazy guard refuses exactly the edges the guard refuses, naming the same
// tag, through batches as a Network counts them: each refused by the guard or
// taken back (an inconsistent batch) right after, undone by its change or by a
// recount, and edges removed (a recount). The plain sum passes the range in
// some rounds (then the table is built from the list); repeats keep the exact
// total within it.
TEST(Edges, LazyMagnitudeGuardRefusesWhatTheGuardRefuses) {
  // The tag of the edge `count` refuses, 0 when it refuses none.
  auto refusal = [](auto count) -> std::uint32_t {
    try {
      count();
    } catch (const ExactRangeError& e) {
      return e.tag();
    }
    return 0;
  };
  std::mt19937_64 rng(17);
  int refused = 0, exact = 0;
  for (int round = 0; round < 200; ++round) {
    LazyMagnitudeGuard lazy;
    MagnitudeGuard guard;
    std::vector<Edge> list;
    const auto points = static_cast<std::uint32_t>(2 + rng() % 5);
    const int shift = 52 + static_cast<int>(rng() % 7);  // magnitudes about 2^52..2^58
    std::uint32_t tag = 0;
    for (int step = 0; step < 60; ++step) {
      if (rng() % 8 == 0 && !list.empty()) {  // an edge removed: both counted afresh
        std::vector<Edge> rest = list;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(rng() % rest.size()));
        // A pair that loses its tightest edge counts a looser one, which can
        // pass the range: then both refuse, at the same edge.
        LazyMagnitudeGuard lazy_rest;
        MagnitudeGuard guard_rest;
        const std::uint32_t lazy_tag = refusal([&] { lazy_rest.recount(rest); });
        const std::uint32_t reference_tag = refusal([&] {
          for (const Edge& e : rest) guard_rest.count(e, nullptr);
        });
        ASSERT_EQ(lazy_tag, reference_tag) << "round " << round << " step " << step;
        if (reference_tag == 0) {
          list = std::move(rest);
          lazy = std::move(lazy_rest);
          guard = std::move(guard_rest);
        }
        continue;
      }
      std::vector<Edge> fresh;
      for (std::size_t k = 0, size = 1 + rng() % 4; k < size; ++k) {
        const auto from = static_cast<std::uint32_t>(rng() % points);
        const auto to = static_cast<std::uint32_t>(rng() % points);
        const auto v = static_cast<std::int64_t>(rng() % (std::uint64_t{1} << shift));
        fresh.push_back(edge(from, to, Bound::le(M(rng() % 2 ? v : -v)), ++tag));
      }
      const bool trail_kept = rng() % 2 == 0;  // else undone by a recount
      LazyMagnitudeGuard::Change change;
      std::vector<MagnitudeGuard::Change> trail;
      const std::uint32_t lazy_tag =
          refusal([&] { lazy.count(list, fresh, trail_kept ? &change : nullptr); });
      const std::uint32_t reference_tag = refusal([&] {
        for (const Edge& e : fresh) guard.count(e, trail);
      });
      ASSERT_EQ(lazy_tag, reference_tag) << "round " << round << " step " << step;
      if (reference_tag != 0) ++refused;
      if (reference_tag != 0 || rng() % 4 == 0) {  // refused, or taken back
        trail_kept ? lazy.revert(change) : lazy.recount(list);
        for (auto it = trail.rbegin(); it != trail.rend(); ++it) guard.revert(*it);
        continue;
      }
      list.insert(list.end(), fresh.begin(), fresh.end());
    }
    if (lazy.exact()) ++exact;
  }
  EXPECT_GT(refused, 100);
  EXPECT_GT(exact, 50);
  EXPECT_LT(exact, 190);
}

TEST(Edges, OnGrid) {
  EXPECT_EQ(on_grid(Bound::lt(M(5)), M(0)), Bound::lt(M(5)));
  EXPECT_EQ(on_grid(Bound::lt(M(5)), M(2)), Bound::le(M(3)));
  EXPECT_EQ(on_grid(Bound::le(M(5)), M(2)), Bound::le(M(5)));
  EXPECT_EQ(on_grid(Bound::infinity(), M(2)), Bound::infinity());
}

}  // namespace
}  // namespace araplus
