// SPDX-License-Identifier: MIT
// Tests of the STN: incremental and batch addition against a naive closure
// written here over (value, strict) pairs, on 1000 seeded random graphs; levels
// of the trail, remove, conflicts and the magnitude guard.
#include "araplus/stn.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "units.h"

namespace araplus {
namespace {

using test::M;

// --- The oracle: a bound as a plain pair, closed by the textbook algorithm ----

struct Gap {
  bool infinite = true;
  std::int64_t value = 0;
  bool strict = false;
};
bool operator<(const Gap& x, const Gap& y) {
  if (x.infinite || y.infinite) return !x.infinite && y.infinite;
  if (x.value != y.value) return x.value < y.value;
  return x.strict && !y.strict;
}
Gap plus(const Gap& x, const Gap& y) {
  if (x.infinite || y.infinite) return {};
  return {false, x.value + y.value, x.strict || y.strict};
}
Gap gap_of(Bound b) {
  if (b.is_infinite()) return {};
  return {false, b.value().millionths(), b.strict()};
}
bool same(const Gap& g, Bound b) {
  const Gap h = gap_of(b);
  return !(g < h) && !(h < g);
}

struct Closure {
  bool consistent = true;
  std::vector<std::vector<Gap>> d;
};

// Floyd-Warshall over every edge; inconsistent when some point reaches itself
// below `<= 0`.
Closure naive_closure(std::size_t n, const std::vector<Edge>& edges) {
  Closure c;
  c.d.assign(n, std::vector<Gap>(n));
  for (std::size_t i = 0; i < n; ++i) c.d[i][i] = {false, 0, false};
  for (const Edge& e : edges) {
    const Gap g = gap_of(e.bound);
    Gap& d = c.d[e.from.index()][e.to.index()];
    if (g < d) d = g;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const Gap via = plus(c.d[i][k], c.d[k][j]);
        if (via < c.d[i][j]) c.d[i][j] = via;
      }
    }
  }
  const Gap zero{false, 0, false};
  for (std::size_t i = 0; i < n; ++i) {
    if (c.d[i][i] < zero) c.consistent = false;
  }
  return c;
}

// The edges whose tag is in `tags`, and every internal edge.
std::vector<Edge> tagged(const std::vector<Edge>& edges, const std::vector<std::uint32_t>& tags) {
  std::vector<Edge> out;
  for (const Edge& e : edges) {
    if (e.tag == Stn::kInternal || std::count(tags.begin(), tags.end(), e.tag)) out.push_back(e);
  }
  return out;
}

// --- Helpers ------------------------------------------------------------------

std::vector<std::int64_t> snapshot(const Stn& s) {
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      out.push_back(s.distance(s.point(i), s.point(j)).raw());
    }
  }
  return out;
}

// Every distance of `s` equals the oracle's closure of `edges`.
::testing::AssertionResult matches(const Stn& s, const std::vector<Edge>& edges) {
  const Closure c = naive_closure(s.size(), edges);
  if (!c.consistent) return ::testing::AssertionFailure() << "the oracle says inconsistent";
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      const Bound b = s.distance(s.point(i), s.point(j));
      if (!same(c.d[i][j], b)) {
        return ::testing::AssertionFailure()
               << "distance(" << i << "," << j << ") is " << b.to_string() << ", oracle "
               << (c.d[i][j].infinite
                       ? std::string("inf")
                       : (c.d[i][j].strict ? "< " : "<= ") + std::to_string(c.d[i][j].value));
      }
    }
  }
  return ::testing::AssertionSuccess();
}

Stn with_points(std::size_t n) {
  Stn s;
  while (s.size() < n) s.add_point();
  return s;
}

Edge make(const Stn& s, std::size_t from, std::size_t to, Bound b, std::uint32_t tag) {
  return Edge{s.point(from), s.point(to), b, tag};
}

// A random graph: few points, small values so that cycles sum to exactly zero
// often, both strictnesses, some infinite and some internal edges.
struct Graph {
  std::size_t points;
  std::vector<Edge> edges;
};

Graph random_graph(std::mt19937_64& rng, std::size_t points) {
  Graph g{points, {}};
  std::uniform_int_distribution<std::size_t> pick(0, points - 1);
  std::uniform_int_distribution<int> count(1, static_cast<int>(3 * points));
  std::uniform_int_distribution<std::int64_t> value(-4, 6);
  std::uniform_int_distribution<int> kind(0, 19);
  const int m = count(rng);
  const Stn shape = with_points(points);
  for (int k = 0; k < m; ++k) {
    const std::size_t from = pick(rng), to = pick(rng);
    const int c = kind(rng);
    Bound b = c == 0 ? Bound::infinity() : Bound::of(M(value(rng)), c % 2 == 0);
    const std::uint32_t tag = c == 1 ? Stn::kInternal : static_cast<std::uint32_t>(k);
    g.edges.push_back(make(shape, from, to, b, tag));
    if (c == 3 && from != to) {  // the reverse edge with the negated value: equal bounds or a
                                 // zero cycle, strict or not
      g.edges.push_back(make(shape, to, from, Bound::of(-b.value(), (rng() & 1) != 0),
                             static_cast<std::uint32_t>(1000 + k)));
    }
  }
  return g;
}

TEST(Stn, Basics) {
  Stn s;
  EXPECT_EQ(s.size(), 1u);
  EXPECT_EQ(s.origin().index(), 0u);
  EXPECT_EQ(s.distance(s.origin(), s.origin()), Bound::zero());
  const PointId p = s.add_point();
  EXPECT_EQ(p.index(), 1u);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.distance(s.origin(), p), Bound::infinity());
  EXPECT_EQ(s.range(p), Range::all());
  const Edge e[] = {{s.origin(), p, Bound::le(M(5)), 1}, {p, s.origin(), Bound::lt(M(-2)), 2}};
  ASSERT_TRUE(s.add(e));
  EXPECT_EQ(s.range(p), (Range{Limit::opened(M(2)), Limit::closed(M(5))}));
  EXPECT_EQ(s.distance(p, s.origin()), Bound::lt(M(-2)));
  EXPECT_EQ(s.edges().size(), 2u);
  // Growing past the initial capacity keeps every distance.
  for (int k = 0; k < 40; ++k) s.add_point();
  EXPECT_EQ(s.range(p), (Range{Limit::opened(M(2)), Limit::closed(M(5))}));
  EXPECT_EQ(s.distance(s.point(41), s.point(41)), Bound::zero());
  EXPECT_EQ(s.distance(s.point(41), p), Bound::infinity());
}

TEST(Stn, StrictZeroCycleIsInconsistent) {
  for (bool batch : {false, true}) {
    Stn s = with_points(3);
    const Edge e[] = {make(s, 1, 2, Bound::le(M(0)), 7), make(s, 2, 1, Bound::lt(M(0)), 9)};
    const Status st = batch ? s.add_batch(e) : s.add(e);
    EXPECT_FALSE(st);
    EXPECT_EQ(st.conflict(), (std::vector<std::uint32_t>{7, 9}));
    EXPECT_TRUE(s.edges().empty());
    EXPECT_EQ(s.distance(s.point(1), s.point(2)), Bound::infinity());
  }
  Stn s = with_points(3);
  const Edge e[] = {make(s, 1, 2, Bound::le(M(3)), 7), make(s, 2, 1, Bound::le(M(-3)), 9)};
  ASSERT_TRUE(s.add(e));  // equal bounds: x2 = x1 + 3
  EXPECT_EQ(s.distance(s.point(1), s.point(2)), Bound::le(M(3)));
  EXPECT_EQ(s.distance(s.point(2), s.point(1)), Bound::le(M(-3)));
}

// Incremental, one call per edge, against the oracle on the accepted prefix.
TEST(Stn, RandomIncrementalMatchesNaiveClosure) {
  std::mt19937_64 rng(1);
  int accepted = 0, rejected = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 1 + round % 7;
    const Graph g = random_graph(rng, n);
    Stn s = with_points(n);
    std::vector<Edge> kept;
    for (const Edge& e : g.edges) {
      const std::vector<std::int64_t> before = snapshot(s);
      std::vector<Edge> trial = kept;
      trial.push_back(e);
      const Closure c = naive_closure(n, trial);
      const Status st = s.add(std::span(&e, 1));
      ASSERT_EQ(static_cast<bool>(st), c.consistent) << "round " << round;
      if (st) {
        kept = trial;
        ++accepted;
        ASSERT_TRUE(matches(s, kept)) << "round " << round;
      } else {
        ++rejected;
        ASSERT_EQ(snapshot(s), before) << "round " << round;
        ASSERT_EQ(s.edges().size(), kept.size());
        for (std::uint32_t t : st.conflict()) ASSERT_NE(t, Stn::kInternal);
        ASSERT_TRUE(std::is_sorted(st.conflict().begin(), st.conflict().end()));
        ASSERT_FALSE(naive_closure(n, tagged(trial, st.conflict())).consistent)
            << "round " << round;
      }
    }
  }
  // Both outcomes are common in the sample.
  EXPECT_GT(accepted, 2000);
  EXPECT_GT(rejected, 1000);
}

// All edges in one `add` and in one `add_batch`: the same answer as the oracle,
// the same matrix, and nothing changed on a rejection.
TEST(Stn, RandomAddAndBatchAgree) {
  std::mt19937_64 rng(2);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + round % 8;
    // A consistent base of a few edges first, so the batch lands on a non-trivial matrix.
    const Graph base = random_graph(rng, n);
    Stn inc = with_points(n);
    std::vector<Edge> kept;
    for (const Edge& e : base.edges) {
      if (inc.add(std::span(&e, 1))) kept.push_back(e);
      if (kept.size() >= 3) break;
    }
    Stn bat = inc;
    const Graph g = random_graph(rng, n);
    std::vector<Edge> all = kept;
    all.insert(all.end(), g.edges.begin(), g.edges.end());
    const Closure c = naive_closure(n, all);
    const std::vector<std::int64_t> before = snapshot(inc);
    const Status si = inc.add(g.edges);
    const Status sb = bat.add_batch(g.edges);
    ASSERT_EQ(static_cast<bool>(si), c.consistent) << "round " << round;
    ASSERT_EQ(static_cast<bool>(sb), c.consistent) << "round " << round;
    if (c.consistent) {
      ++consistent;
      ASSERT_TRUE(matches(inc, all)) << "round " << round;
      ASSERT_EQ(snapshot(inc), snapshot(bat)) << "round " << round;
      ASSERT_EQ(inc.edges().size(), all.size());
      ASSERT_EQ(bat.edges().size(), all.size());
    } else {
      ++inconsistent;
      ASSERT_EQ(snapshot(inc), before) << "round " << round;
      ASSERT_EQ(snapshot(bat), before) << "round " << round;
      ASSERT_EQ(inc.edges().size(), kept.size());
      ASSERT_EQ(bat.edges().size(), kept.size());
      for (const Status* st : {&si, &sb}) {
        // (Empty only when internal edges alone close the cycle.)
        for (std::uint32_t t : st->conflict()) ASSERT_NE(t, Stn::kInternal);
        ASSERT_FALSE(naive_closure(n, tagged(all, st->conflict())).consistent) << "round " << round;
      }
    }
  }
  EXPECT_GT(consistent, 200);
  EXPECT_GT(inconsistent, 200);
}

// After a rejection, later additions behave as if it had never been tried.
TEST(Stn, RejectedAddLeavesNoTrace) {
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + round % 6;
    const Graph g = random_graph(rng, n);
    Stn tried = with_points(n), clean = with_points(n);
    for (const Edge& e : g.edges) {
      const bool ok_tried = static_cast<bool>(tried.add(std::span(&e, 1)));
      if (ok_tried) {
        ASSERT_TRUE(clean.add(std::span(&e, 1)));
      } else {
        ++checked;
      }
      ASSERT_EQ(snapshot(tried), snapshot(clean)) << "round " << round;
    }
    // And for a rejected batch.
    const Graph h = random_graph(rng, n);
    if (!tried.add_batch(h.edges)) {
      ASSERT_EQ(snapshot(tried), snapshot(clean));
      ASSERT_EQ(tried.edges().size(), clean.edges().size());
    }
  }
  EXPECT_GT(checked, 500);
}

// With no level open, groups of edges added one group at a time: a group
// refused part way (its last edges unrecorded, earlier rows kept whole or entry
// by entry) leaves every distance as it was, and each answer is the oracle's,
// the conflict that of a fresh network given the same edges.
TEST(Stn, GroupsWithNoLevelRewindExactly) {
  std::mt19937_64 rng(17);
  int rejected = 0, accepted = 0;
  for (int round = 0; round < 1500; ++round) {
    const std::size_t n = 1 + round % 14;
    const Graph g = random_graph(rng, n);
    Stn s(n);
    std::vector<Edge> kept;
    std::size_t k = 0;
    while (k < g.edges.size()) {
      const std::size_t m = std::min<std::size_t>(1 + rng() % 6, g.edges.size() - k);
      const std::vector<Edge> group(g.edges.begin() + k, g.edges.begin() + k + m);
      k += m;
      std::vector<Edge> trial = kept;
      trial.insert(trial.end(), group.begin(), group.end());
      const std::vector<std::int64_t> before = snapshot(s);
      const Status st = s.add(group);
      ASSERT_EQ(static_cast<bool>(st), naive_closure(n, trial).consistent) << "round " << round;
      if (st) {
        kept = trial;
        ++accepted;
      } else {
        ++rejected;
        ASSERT_EQ(snapshot(s), before) << "round " << round;
        Stn fresh(n);
        const Status expected = fresh.add(trial);
        ASSERT_FALSE(expected);
        ASSERT_EQ(st.conflict(), expected.conflict()) << "round " << round;
      }
      ASSERT_TRUE(matches(s, kept)) << "round " << round;
      ASSERT_EQ(s.edges().size(), kept.size());
      ASSERT_EQ(s.levels(), 0u);
    }
  }
  EXPECT_GT(rejected, 1000);
  EXPECT_GT(accepted, 2000);
}

// `Stn(n)` is `Stn()` grown to n points: the same distances, and the same
// answers to whatever follows, new points included.
TEST(Stn, SizedConstructorIsGrownDefault) {
  std::mt19937_64 rng(19);
  for (int round = 0; round < 400; ++round) {
    const std::size_t n = round % 20;
    Stn sized(n);
    Stn grown;
    grown.reserve(n);
    while (grown.size() < n) grown.add_point();
    ASSERT_EQ(sized.size(), std::max<std::size_t>(n, 1));
    ASSERT_EQ(snapshot(sized), snapshot(grown)) << "round " << round;
    const Graph g = random_graph(rng, sized.size());
    const std::size_t half = g.edges.size() / 2;
    const std::span<const Edge> all(g.edges);
    for (const std::span<const Edge> part : {all.first(half), all.subspan(half)}) {
      const bool batch = rng() % 2 == 0;
      const Status a = batch ? sized.add_batch(part) : sized.add(part);
      const Status b = batch ? grown.add_batch(part) : grown.add(part);
      ASSERT_EQ(static_cast<bool>(a), static_cast<bool>(b)) << "round " << round;
      ASSERT_EQ(a.conflict(), b.conflict()) << "round " << round;
    }
    sized.add_point();
    grown.add_point();
    ASSERT_EQ(snapshot(sized), snapshot(grown)) << "round " << round;
  }
}

// Long sequences of small groups of edges, mixing add, add_batch and undo, so
// that rejected groups have changed rows before their cycle shows up.
TEST(Stn, RandomSequencesOfGroups) {
  std::mt19937_64 rng(7);
  int rejected = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + round % 7;
    const Graph g = random_graph(rng, n);
    Stn s = with_points(n);
    std::vector<Edge> kept, previous;
    bool can_undo = false;
    std::size_t k = 0;
    while (k < g.edges.size()) {
      if (can_undo && rng() % 5 == 0) {
        s.pop_level();
        kept = previous;
        can_undo = false;
        ASSERT_TRUE(matches(s, kept)) << "round " << round;
        continue;
      }
      const std::size_t m = std::min<std::size_t>(1 + rng() % 4, g.edges.size() - k);
      const std::vector<Edge> group(g.edges.begin() + k, g.edges.begin() + k + m);
      k += m;
      std::vector<Edge> trial = kept;
      trial.insert(trial.end(), group.begin(), group.end());
      const bool expected = naive_closure(n, trial).consistent;
      if (can_undo) s.commit_level();
      s.push_level();
      const Status st = rng() % 2 ? s.add(group) : s.add_batch(group);
      ASSERT_EQ(static_cast<bool>(st), expected) << "round " << round;
      if (st) {
        previous = kept;
        kept = trial;
        can_undo = true;
      } else {
        ++rejected;
        s.pop_level();
        can_undo = false;
      }
      ASSERT_TRUE(matches(s, kept)) << "round " << round;
      ASSERT_EQ(s.edges().size(), kept.size());
    }
  }
  EXPECT_GT(rejected, 1000);
}

TEST(Stn, Undo) {
  std::mt19937_64 rng(4);
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 2 + round % 6;
    const Graph g = random_graph(rng, n);
    Stn s = with_points(n);
    for (const Edge& e : g.edges) {
      const std::vector<std::int64_t> before = snapshot(s);
      const std::size_t edges = s.edges().size();
      const bool batch = (rng() & 1) != 0;
      s.push_level();
      const Status st = batch ? s.add_batch(std::span(&e, 1)) : s.add(std::span(&e, 1));
      if (!st) {
        s.pop_level();
        ASSERT_EQ(snapshot(s), before) << "round " << round;
        continue;
      }
      if (rng() % 3 == 0) {
        s.pop_level();
        ASSERT_EQ(snapshot(s), before) << "round " << round;
        ASSERT_EQ(s.edges().size(), edges);
        ASSERT_EQ(s.levels(), 0u);
        // And the undone edge can be added again.
        ASSERT_TRUE(s.add(std::span(&e, 1)));
      } else {
        s.commit_level();
      }
    }
  }
  // Undo of a multi-edge add, and no undo after add_point.
  Stn s = with_points(4);
  const Edge e[] = {make(s, 0, 1, Bound::le(M(4)), 1), make(s, 1, 2, Bound::lt(M(1)), 2),
                    make(s, 2, 3, Bound::le(M(-1)), 3)};
  const std::vector<std::int64_t> before = snapshot(s);
  s.push_level();
  ASSERT_TRUE(s.add(e));
  EXPECT_EQ(s.distance(s.point(0), s.point(3)), Bound::lt(M(4)));
  s.pop_level();
  EXPECT_EQ(snapshot(s), before);
  EXPECT_TRUE(s.edges().empty());
  // A level also takes back the points added since its push.
  s.push_level();
  ASSERT_TRUE(s.add(e));
  s.add_point();
  EXPECT_EQ(s.size(), 5u);
  s.pop_level();
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(snapshot(s), before);
  // Without a level, a committed addition stays.
  ASSERT_TRUE(s.add(e));
  s.add_point();
  const std::vector<std::int64_t> grown = snapshot(s);
  EXPECT_EQ(s.levels(), 0u);
  EXPECT_EQ(snapshot(s), grown);
}

// The trail: 1000 random sequences of pushes, additions (one by one and in
// batches, accepted and rejected, now and then a new point) and pops; each pop
// must give back exactly the network of its push (every distance, the edge list,
// the size and the magnitude), checked against a copy taken at the push.
TEST(Stn, LevelsRestoreEveryDistance) {
  std::mt19937_64 rng(11);
  int pops = 0, rejected = 0, batches = 0, deepest = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + round % 9;
    Graph g = random_graph(rng, n);
    for (int more = 0; more < 3; ++more) {
      const Graph h = random_graph(rng, n);
      g.edges.insert(g.edges.end(), h.edges.begin(), h.edges.end());
    }
    Stn s = with_points(n);
    std::vector<Stn> copies;  // copies[k]: the network when level k was pushed
    std::vector<std::vector<Edge>> kept{{}};
    std::size_t k = 0;
    for (int step = 0; step < 60; ++step) {
      const int what = static_cast<int>(rng() % 8);
      if (what <= 1) {
        copies.push_back(s);
        kept.push_back(kept.back());
        s.push_level();
        deepest = std::max(deepest, static_cast<int>(s.levels()));
      } else if (what == 2 && !copies.empty()) {
        // Back to any level: pop until that one is gone.
        const std::size_t to = rng() % copies.size();
        while (copies.size() > to) {
          s.pop_level();
          const Stn& c = copies.back();
          ASSERT_EQ(s.size(), c.size()) << "round " << round;
          ASSERT_EQ(snapshot(s), snapshot(c)) << "round " << round;
          ASSERT_EQ(s.magnitude(), c.magnitude());
          ASSERT_EQ(s.edges().size(), c.edges().size());
          for (std::size_t e = 0; e < s.edges().size(); ++e) {
            ASSERT_EQ(s.edges()[e].tag, c.edges()[e].tag);
            ASSERT_EQ(s.edges()[e].bound, c.edges()[e].bound);
          }
          copies.pop_back();
          kept.pop_back();
          ++pops;
        }
        ASSERT_EQ(s.levels(), copies.size());
      } else if (what == 3 && !copies.empty() && rng() % 2 == 0) {
        s.commit_level();  // the changes join the enclosing level
        copies.pop_back();
        const std::vector<Edge> inner = kept.back();
        kept.pop_back();
        kept.back() = inner;
      } else if (what == 4 && s.size() < 12) {
        s.add_point();
      } else if (k < g.edges.size()) {
        const std::size_t m = std::min<std::size_t>(1 + rng() % 5, g.edges.size() - k);
        const std::vector<Edge> group(g.edges.begin() + k, g.edges.begin() + k + m);
        k += m;
        std::vector<Edge> trial = kept.back();
        trial.insert(trial.end(), group.begin(), group.end());
        const bool batch = rng() % 2 == 0;
        batches += batch;
        const std::vector<std::int64_t> before = snapshot(s);
        const Status st = batch ? s.add_batch(group) : s.add(group);
        ASSERT_EQ(static_cast<bool>(st), naive_closure(s.size(), trial).consistent)
            << "round " << round;
        if (st) {
          kept.back() = trial;
        } else {
          ++rejected;
          ASSERT_EQ(snapshot(s), before);
        }
        ASSERT_TRUE(matches(s, kept.back())) << "round " << round;
      }
    }
  }
  EXPECT_GT(pops, 5000);
  EXPECT_GT(rejected, 1000);
  EXPECT_GT(batches, 5000);
  EXPECT_GE(deepest, 8);
}

// A level around a batch closure keeps the old matrix whole, around a large one
// too (both kernels), and levels nest through batches and single additions.
TEST(Stn, LevelsAroundBatches) {
  std::mt19937_64 rng(12);
  const std::size_t n = 120;
  Stn s = with_points(n);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<Stn> copies;
  std::uint32_t tag = 0;
  for (int depth = 0; depth < 6; ++depth) {
    copies.push_back(s);
    s.push_level();
    std::vector<Edge> group;
    for (int e = 0; e < (depth % 2 == 0 ? 300 : 3); ++e) {
      const std::int64_t v = static_cast<std::int64_t>(rng() % 50);
      group.push_back(make(s, pick(rng), pick(rng), Bound::le(M(v)), tag++));
    }
    ASSERT_TRUE(depth % 2 == 0 ? s.add_batch(group) : s.add(group));
  }
  while (!copies.empty()) {
    s.pop_level();
    ASSERT_EQ(snapshot(s), snapshot(copies.back()));
    ASSERT_EQ(s.edges().size(), copies.back().edges().size());
    copies.pop_back();
  }
  EXPECT_TRUE(s.edges().empty());
}

TEST(Stn, Remove) {
  std::mt19937_64 rng(5);
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 2 + round % 6;
    const Graph g = random_graph(rng, n);
    Stn s = with_points(n);
    std::vector<Edge> kept;
    for (const Edge& e : g.edges) {
      if (s.add(std::span(&e, 1))) kept.push_back(e);
    }
    while (!kept.empty()) {
      const std::uint32_t tag = kept[rng() % kept.size()].tag;
      s.remove(tag);
      std::erase_if(kept, [tag](const Edge& e) { return e.tag == tag; });
      ASSERT_TRUE(matches(s, kept)) << "round " << round;
      ASSERT_EQ(s.edges().size(), kept.size());
    }
    ASSERT_EQ(snapshot(s), snapshot(with_points(n)));
  }
  // Removing a tag that is not there changes nothing.
  Stn s = with_points(2);
  const Edge e = make(s, 0, 1, Bound::le(M(3)), 4);
  ASSERT_TRUE(s.add(std::span(&e, 1)));
  s.remove(5);
  EXPECT_EQ(s.distance(s.origin(), s.point(1)), Bound::le(M(3)));
}

TEST(Stn, NegativeCycleOnEdges) {
  std::mt19937_64 rng(6);
  int found = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 1 + round % 8;
    const Graph g = random_graph(rng, n);
    const Closure c = naive_closure(n, g.edges);
    const std::vector<std::uint32_t> tags = negative_cycle(g.edges, n);
    if (c.consistent) {
      ASSERT_TRUE(tags.empty()) << "round " << round;
      continue;
    }
    ++found;
    ASSERT_TRUE(std::is_sorted(tags.begin(), tags.end()));
    ASSERT_EQ(std::set<std::uint32_t>(tags.begin(), tags.end()).size(), tags.size());
    for (std::uint32_t t : tags) ASSERT_NE(t, Stn::kInternal);
    ASSERT_FALSE(naive_closure(n, tagged(g.edges, tags)).consistent) << "round " << round;
  }
  EXPECT_GT(found, 300);

  // An exact cycle: 0 -> 1 -> 2 -> 0 of weight 2 + 3 - 5 = 0, one edge strict.
  const Stn s = with_points(3);
  const std::vector<Edge> cycle{
      make(s, 0, 1, Bound::le(M(2)), 30), make(s, 1, 2, Bound::lt(M(3)), 10),
      make(s, 2, 0, Bound::le(M(-5)), Stn::kInternal), make(s, 0, 2, Bound::le(M(100)), 20)};
  EXPECT_EQ(negative_cycle(cycle, 3), (std::vector<std::uint32_t>{10, 30}));
  const std::vector<Edge> weak{make(s, 0, 1, Bound::le(M(2)), 30),
                               make(s, 1, 2, Bound::le(M(3)), 10),
                               make(s, 2, 0, Bound::le(M(-5)), 40)};
  EXPECT_TRUE(negative_cycle(weak, 3).empty());
  // A self-loop below zero is a cycle of its own.
  const std::vector<Edge> loop{make(s, 1, 1, Bound::lt(M(0)), 8)};
  EXPECT_EQ(negative_cycle(loop, 3), (std::vector<std::uint32_t>{8}));
}

TEST(Stn, MagnitudeGuard) {
  Stn s = with_points(3);
  const Fixed big = M(std::int64_t{1} << 57);  // raw 2^58 + 1
  const Edge first = make(s, 0, 1, Bound::le(big), 1);
  ASSERT_TRUE(s.add(std::span(&first, 1)));
  const Edge second = make(s, 1, 2, Bound::le(big), 2);
  ASSERT_TRUE(s.add_batch(std::span(&second, 1)));
  const Edge third = make(s, 2, 0, Bound::le(M(-(std::int64_t{1} << 57) / 4)), 3);
  ASSERT_TRUE(s.add(std::span(&third, 1)));  // the total is now 2^59 + 2^56 + 1
  const std::vector<std::int64_t> before = snapshot(s);
  const Edge too_much[] = {make(s, 0, 2, Bound::le(big), 4),
                           make(s, 2, 1, Bound::lt(-big), 5)};  // 2^59 more: past 2^60
  for (bool batch : {false, true}) {
    try {
      batch ? s.add_batch(too_much) : s.add(too_much);
      ADD_FAILURE() << "no RangeError";
    } catch (const RangeError& e) {
      EXPECT_EQ(std::string(e.what()),
                "the bounds of the network sum past the exact range (2^60 millionths)");
    }
    EXPECT_EQ(snapshot(s), before);
    EXPECT_EQ(s.edges().size(), 3u);
  }
  // The refused edges were not counted: an edge that fits still fits.
  const Edge fits = make(s, 0, 2, Bound::le(big), 6);  // the total is now 3 * 2^58 + 2^56 + 2
  EXPECT_TRUE(s.add(std::span(&fits, 1)));
  // Infinite edges count nothing.
  const Edge none = make(s, 1, 0, Bound::infinity(), 7);
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(s.add(std::span(&none, 1)));
  // Removal gives the magnitude back: 2^59 more would not fit without it.
  s.remove(1);
  s.remove(2);
  s.remove(6);
  const Edge again[] = {make(s, 0, 1, Bound::le(big), 8), make(s, 1, 2, Bound::le(big), 9)};
  EXPECT_TRUE(s.add(again));
  // A single edge past the limit.
  Stn t = with_points(2);
  const Edge huge = make(t, 0, 1, Bound::le(M(std::int64_t{1} << 60)), 1);
  EXPECT_THROW(t.add(std::span(&huge, 1)), RangeError);
  EXPECT_THROW(t.add_batch(std::span(&huge, 1)), RangeError);
  EXPECT_EQ(t.distance(t.origin(), t.point(1)), Bound::infinity());
  EXPECT_TRUE(t.edges().empty());
}

// Removing a pair's tightest edge makes its looser one count: past the exact
// range, the removal throws and changes nothing.
TEST(Stn, RemovalPastTheExactRangeChangesNothing) {
  Stn s = with_points(3);
  const Fixed big = M(std::int64_t{1} << 57);  // raw 2^58 + 1
  const Edge edges[] = {make(s, 0, 1, Bound::le(big), 1), make(s, 1, 2, Bound::le(big), 2),
                        make(s, 2, 0, Bound::le(big), 3), make(s, 0, 2, Bound::le(M(0)), 4),
                        make(s, 0, 2, Bound::le(big), 5)};  // 3 (2^58 + 1) + 1: within 2^60
  ASSERT_TRUE(s.add(edges));
  const std::vector<std::int64_t> before = snapshot(s);
  try {
    s.remove(4);  // then (0, 2) counts 2^58 + 1: 2^60 + 4
    ADD_FAILURE() << "no ExactRangeError";
  } catch (const ExactRangeError& e) {
    EXPECT_EQ(e.tag(), 5u);
  }
  EXPECT_EQ(snapshot(s), before);
  EXPECT_EQ(s.edges().size(), 5u);
  EXPECT_EQ(s.magnitude(), 3 * ((std::uint64_t{1} << 58) + 1) + 1);
  s.remove(5);  // the looser one: nothing changes in the count
  EXPECT_EQ(s.magnitude(), 3 * ((std::uint64_t{1} << 58) + 1) + 1);
}

// The guard's verdicts near the range: random sequences of additions (one by
// one and in batches), pushes, pops, commits and removals on a few points, with
// bounds of 2^60 / 2 to / 8 in magnitude and many repeated pairs, so that the
// plain sum of the edges' magnitudes passes 2^60 long before the exact total
// does. Each refusal (and its tag) and each magnitude must be those of an
// exact MagnitudeGuard over the same edges, kept here with its own trail.
TEST(Stn, GuardNearTheRangeMatchesTheExactGuard) {
  std::mt19937_64 rng(29);
  struct Exact {
    MagnitudeGuard guard;
    std::vector<MagnitudeGuard::Change> trail;
    std::vector<std::size_t> levels;
    void rewind(std::size_t to) {
      while (trail.size() > to) {
        guard.revert(trail.back());
        trail.pop_back();
      }
    }
  };
  int refused = 0, past_plain = 0, removals = 0, pops = 0;
  std::uint32_t next_tag = 0;
  for (int round = 0; round < 400; ++round) {
    const std::size_t n = 2 + round % 5;
    Stn s = with_points(n);
    Exact x;
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    auto edge = [&] {
      if (!s.edges().empty() && rng() % 3 == 0) {  // a pair again, as tight or looser
        Edge e = s.edges()[rng() % s.edges().size()];
        if (e.bound.is_finite() && rng() % 2 == 0) e.bound = e.bound + Bound::le(M(rng() % 3));
        e.tag = next_tag++;
        return e;
      }
      const std::int64_t big = (std::int64_t{1} << 59) / static_cast<std::int64_t>(2 + rng() % 7);
      const std::int64_t v =
          rng() % 5 == 0 ? -big / 64 : big - static_cast<std::int64_t>(rng() % 3);
      return make(s, pick(rng), pick(rng), Bound::of(M(v), rng() % 2 == 0), next_tag++);
    };
    for (int step = 0; step < 40; ++step) {
      const int what = static_cast<int>(rng() % 10);
      if (what == 0) {
        s.push_level();
        x.levels.push_back(x.trail.size());
      } else if (what == 1 && s.levels() > 0) {
        s.pop_level();
        x.rewind(x.levels.back());
        x.levels.pop_back();
        ++pops;
      } else if (what == 2 && s.levels() > 0) {
        s.commit_level();
        x.levels.pop_back();
      } else if (what == 3 && s.levels() == 0 && !s.edges().empty()) {
        const std::uint32_t tag = s.edges()[rng() % s.edges().size()].tag;
        MagnitudeGuard rest;
        std::optional<std::uint32_t> expected;
        try {
          for (const Edge& e : s.edges()) {
            if (e.tag != tag) rest.count(e, nullptr);
          }
        } catch (const ExactRangeError& e) {
          expected = e.tag();
        }
        std::optional<std::uint32_t> got;
        try {
          s.remove(tag);
        } catch (const ExactRangeError& e) {
          got = e.tag();
        }
        ASSERT_EQ(got, expected) << "round " << round << " step " << step;
        if (!expected) x.guard = rest;
        x.trail.clear();
        ++removals;
      } else {
        std::vector<Edge> batch;
        for (std::size_t k = 1 + rng() % 4; k > 0; --k) batch.push_back(edge());
        const std::size_t start = x.trail.size();
        std::optional<std::uint32_t> expected;
        try {
          for (const Edge& e : batch) x.guard.count(e, x.trail);
        } catch (const ExactRangeError& e) {
          expected = e.tag();
        }
        std::optional<std::uint32_t> got;
        bool ok = false;
        try {
          ok = static_cast<bool>(rng() % 2 == 0 ? s.add(batch) : s.add_batch(batch));
        } catch (const ExactRangeError& e) {
          got = e.tag();
        }
        ASSERT_EQ(got, expected) << "round " << round << " step " << step;
        if (expected || !ok) x.rewind(start);
        refused += expected ? 1 : 0;
      }
      ASSERT_EQ(s.magnitude(), x.guard.total()) << "round " << round << " step " << step;
      std::uint64_t plain = 0;
      for (const Edge& e : s.edges()) plain += magnitude(e.bound);
      past_plain += plain > kMaxMagnitudeSum ? 1 : 0;
    }
  }
  // Every case is met often.
  EXPECT_GT(refused, 200);
  EXPECT_GT(past_plain, 2000);
  EXPECT_GT(removals, 200);
  EXPECT_GT(pops, 200);
}

// A batch whose edges all touch the origin (the fast path of `add`) against
// the same edges added one at a time (each by itself propagated): on random
// closed networks, with levels open or not, bounds near the magnitude guard
// now and then, points past 64 (scratch on the heap) too. Every distance, the
// Status and its conflict, the edge list, the magnitude and every exception
// must be the same; a refused batch changes nothing; each pop restores its push.
TEST(Stn, OriginBatchesMatchEdgeByEdge) {
  std::mt19937_64 rng(29);
  int accepted = 0, refused = 0, thrown = 0, pops = 0;
  const auto same_network = [](const Stn& a, const Stn& b) {
    if (snapshot(a) != snapshot(b) || a.magnitude() != b.magnitude()) return false;
    return std::equal(a.edges().begin(), a.edges().end(), b.edges().begin(), b.edges().end(),
                      [](const Edge& x, const Edge& y) {
                        return x.from == y.from && x.to == y.to && x.bound == y.bound &&
                               x.tag == y.tag;
                      });
  };
  for (int round = 0; round < 1500; ++round) {
    const std::size_t n = round % 50 == 49 ? 65 + round % 20 : 1 + round % 16;
    // Near the guard: values of 2^53 millionths, so that some ten pairs pass 2^60.
    const std::int64_t scale = round % 4 == 3 ? std::int64_t{1} << 53 : 1;
    Stn s = with_points(n);
    const Graph g = random_graph(rng, n);
    for (Edge e : g.edges) {
      if (e.bound.is_finite())
        e.bound = Bound::of(M(e.bound.value().millionths() * scale), e.bound.strict());
      try {
        (void)s.add(std::span(&e, 1));
      } catch (const ExactRangeError&) {
      }
    }
    std::vector<Stn> copies;
    for (int step = 0; step < 12; ++step) {
      const int what = static_cast<int>(rng() % 6);
      if (what == 0) {
        copies.push_back(s);
        s.push_level();
        continue;
      }
      if (what == 1 && !copies.empty()) {
        s.pop_level();
        ASSERT_TRUE(same_network(s, copies.back())) << "round " << round;
        copies.pop_back();
        ++pops;
        continue;
      }
      // Bounds around the distances already there: tight, zero cycles, refusals.
      std::vector<Edge> batch;
      // Enough edges for the points that the pass through the origin pays.
      const std::size_t size = (n + 3) / 4 + 1 + rng() % 7;
      for (std::size_t k = 0; k < size; ++k) {
        const std::size_t p = rng() % n;
        const bool into = rng() % 2 == 0;
        const Bound back =
            into ? s.distance(s.origin(), s.point(p)) : s.distance(s.point(p), s.origin());
        const std::int64_t base =
            back.is_finite() && rng() % 4 != 0 ? -back.value().millionths() : 0;
        const std::int64_t v = base + (static_cast<std::int64_t>(rng() % 9) - 3) * scale;
        Bound b = Bound::of(M(v), rng() % 2 == 0);
        if (rng() % 16 == 0) b = Bound::infinity();
        const std::uint32_t tag =
            rng() % 5 == 0 ? Stn::kInternal : static_cast<std::uint32_t>(100 + step * 10 + k);
        batch.push_back(into ? make(s, p, 0, b, tag) : make(s, 0, p, b, tag));
      }
      const Stn before = s;
      // Today's verdicts: the guard's for the whole batch first (as add_batch
      // counts it), then the edges one by one.
      std::optional<std::uint32_t> range_tag;
      try {
        Stn t = s;
        (void)t.add_batch(batch);
      } catch (const ExactRangeError& e) {
        range_tag = e.tag();
      }
      Stn one = s;
      Status expected;
      if (!range_tag) {
        for (const Edge& e : batch) {
          expected = one.add(std::span(&e, 1));
          if (!expected) break;
        }
      }
      try {
        const Status st = s.add(batch);
        ASSERT_FALSE(range_tag) << "round " << round;
        ASSERT_EQ(static_cast<bool>(st), static_cast<bool>(expected)) << "round " << round;
        ASSERT_EQ(st.conflict(), expected.conflict()) << "round " << round;
        ASSERT_TRUE(same_network(s, st ? one : before)) << "round " << round;
        ++(st ? accepted : refused);
      } catch (const ExactRangeError& e) {
        ASSERT_TRUE(range_tag) << "round " << round;
        ASSERT_EQ(e.tag(), *range_tag);
        ASSERT_TRUE(same_network(s, before)) << "round " << round;
        ++thrown;
      }
    }
    while (!copies.empty()) {
      s.pop_level();
      ASSERT_TRUE(same_network(s, copies.back())) << "round " << round;
      copies.pop_back();
    }
  }
  EXPECT_GT(accepted, 2000);
  EXPECT_GT(refused, 3000);
  EXPECT_GT(thrown, 100);
  EXPECT_GT(pops, 1000);
}

TEST(Stn, CopiesAreDeep) {
  Stn s = with_points(3);
  const Edge e = make(s, 0, 1, Bound::le(M(3)), 1);
  ASSERT_TRUE(s.add(std::span(&e, 1)));
  Stn t = s;
  const Edge f = make(t, 1, 2, Bound::lt(M(2)), 2);
  ASSERT_TRUE(t.add(std::span(&f, 1)));
  EXPECT_EQ(t.distance(t.origin(), t.point(2)), Bound::lt(M(5)));
  EXPECT_EQ(s.distance(s.origin(), s.point(2)), Bound::infinity());
  EXPECT_EQ(s.edges().size(), 1u);
}

}  // namespace
}  // namespace araplus
