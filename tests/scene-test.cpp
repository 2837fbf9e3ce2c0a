// SPDX-License-Identifier: MIT
// Tests of the sparse path: Johnson's closure against the plain Floyd-Warshall
// loop on seeded random graphs (strict zero cycles, infinities, self-loops,
// parallel edges, negative cycles), Stn::add_batch on both paths, the bounds
// against the origin against a closed Stn, and SparseScene against Network on
// random scenes, consistent and not: the same verdict, conflict and every range.
#include "araplus/scene.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "../bench/generator.h"
#include "araplus/closure.h"
#include "araplus/network.h"
#include "araplus/reader.h"
#include "araplus/stn.h"

namespace araplus {
namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max();

Stn with_points(std::size_t n) {
  Stn s;
  s.reserve(n);
  while (s.size() < n) s.add_point();
  return s;
}

// A random edge list over `n` points: potentials p and edges w >= p_to - p_from
// (slack 0 often, so that zero cycles abound; strict only with slack), some
// infinite, parallel or self-loop edges; `break_it` adds edges at or below the
// potentials' difference, which close negative or strict zero cycles with high
// probability. `m` edges, plus the breaking ones.
std::vector<Edge> random_edges(bench::Rng& rng, const Stn& shape, std::size_t n, std::size_t m,
                               bool break_it, std::int64_t scale) {
  std::vector<std::int64_t> p(n);
  for (auto& x : p) x = rng.uniform(-scale, scale);
  std::vector<Edge> edges;
  auto pick = [&] {
    return static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 1));
  };
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = pick(), j = pick();
    const int kind = static_cast<int>(rng.uniform(0, 19));
    Bound b;
    if (kind == 0) {
      b = Bound::infinity();
    } else {
      const std::int64_t slack = rng.uniform(0, 2) == 0 ? 0 : rng.uniform(0, scale / 4 + 1);
      const bool strict = slack > 0 && rng.uniform(0, 1) == 0;
      b = Bound::of(p[j] - p[i] + slack, strict);
    }
    edges.push_back(Edge{shape.point(i), shape.point(j), b, static_cast<std::uint32_t>(k)});
  }
  if (break_it) {
    for (int t = 0; t < 2; ++t) {
      const std::size_t i = pick(), j = pick();
      const std::int64_t below = rng.uniform(0, 1);
      edges.push_back(Edge{shape.point(i), shape.point(j),
                           Bound::of(p[j] - p[i] - below, below == 0),
                           static_cast<std::uint32_t>(m + t)});
    }
  }
  return edges;
}

std::vector<std::int64_t> open_matrix(const std::vector<Edge>& edges, std::size_t n) {
  std::vector<std::int64_t> m(n * n, kInf);
  for (std::size_t i = 0; i < n; ++i) m[i * n + i] = Bound::zero().raw();
  for (const Edge& e : edges) {
    std::int64_t& d = m[e.from.index() * n + e.to.index()];
    d = std::min(d, e.bound.raw());
  }
  return m;
}

TEST(Sparse, JohnsonEqualsThePlainLoop) {
  bench::Rng rng(11);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 400; ++round) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform(0, round < 300 ? 40 : 200));
    const Stn shape = with_points(n);
    const auto degree = static_cast<std::size_t>(rng.uniform(1, 6));
    const bool break_it = rng.uniform(0, 1) == 0;
    const std::int64_t scale = rng.uniform(0, 3) == 0 ? (std::int64_t{1} << 40) : 8;
    const std::vector<Edge> edges = random_edges(rng, shape, n, degree * n, break_it, scale);
    std::vector<std::int64_t> plain = open_matrix(edges, n);
    const bool ok = close_matrix_plain(plain.data(), n, n);
    (ok ? consistent : inconsistent)++;
    const std::size_t split =
        static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(edges.size())));
    const std::span<const Edge> all(edges);
    for (unsigned threads : {1u, 2u, 3u}) {
      const std::size_t stride = n + 3;
      std::vector<std::int64_t> out(n * stride, 42);
      ASSERT_EQ(close_sparse(all.first(split), all.subspan(split), n, out.data(), stride,
                             ClosureOptions{threads}),
                ok)
          << "round " << round;
      if (!ok) continue;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
          ASSERT_EQ(out[i * stride + j], plain[i * n + j])
              << "round " << round << " entry " << i << "," << j << " threads " << threads;
        }
        for (std::size_t j = n; j < stride; ++j) ASSERT_EQ(out[i * stride + j], 42);
      }
    }
  }
  EXPECT_GT(consistent, 100);
  EXPECT_GT(inconsistent, 100);
}

TEST(Sparse, SelfLoops) {
  const Stn shape = with_points(3);
  std::vector<std::int64_t> out(9);
  const Edge fine[] = {{shape.point(1), shape.point(1), Bound::le(0), 0},
                       {shape.point(1), shape.point(2), Bound::lt(3), 1}};
  ASSERT_TRUE(close_sparse(fine, {}, 3, out.data(), 3));
  EXPECT_EQ(out[1 * 3 + 1], Bound::zero().raw());
  EXPECT_EQ(out[1 * 3 + 2], Bound::lt(3).raw());
  EXPECT_EQ(out[2 * 3 + 1], kInf);
  const Edge strict_loop[] = {{shape.point(2), shape.point(2), Bound::lt(0), 0}};
  EXPECT_FALSE(close_sparse(strict_loop, {}, 3, out.data(), 3));
  EXPECT_FALSE(origin_bounds(strict_loop, 3).consistent);
}

TEST(Sparse, TheRule) {
  EXPECT_FALSE(prefer_sparse_closure(50, 10));       // small: the dense kernel
  EXPECT_FALSE(prefer_sparse_closure(801, 4284));    // the family at n = 400
  EXPECT_TRUE(prefer_sparse_closure(2001, 10416));   // and at n = 1000
  EXPECT_FALSE(prefer_sparse_closure(2001, 40000));  // denser graphs
  EXPECT_TRUE(prefer_sparse_closure(500, 300));
  EXPECT_FALSE(use_sparse_check(kSparseObjects));
  EXPECT_TRUE(use_sparse_check(kSparseObjects + 1));
}

// add_batch on large sparse graphs (the Johnson path) and on dense ones (the
// kernel), against incremental addition, with undo and rejection.
TEST(Sparse, BatchPathsAgreeWithIncremental) {
  bench::Rng rng(12);
  int sparse = 0, dense = 0, rejected = 0;
  for (int round = 0; round < 16; ++round) {
    const bool go_sparse = round % 2 == 0;
    const std::size_t n =
        static_cast<std::size_t>(go_sparse ? rng.uniform(400, 600) : rng.uniform(96, 200));
    Stn inc = with_points(n);
    const std::vector<Edge> base = random_edges(rng, inc, n, n / 8, false, 1000);
    ASSERT_TRUE(inc.add(base));
    Stn bat = inc;
    const std::size_t m = go_sparse ? n / 4 + static_cast<std::size_t>(rng.uniform(0, 100))
                                    : n * static_cast<std::size_t>(rng.uniform(1, 8));
    const std::vector<Edge> more = random_edges(rng, inc, n, m, round % 3 == 0, 1000);
    std::size_t finite = 0;
    for (const Edge& e : base) finite += e.bound.is_finite();
    for (const Edge& e : more) finite += e.bound.is_finite();
    ASSERT_EQ(prefer_sparse_closure(n, finite), go_sparse) << round;
    (go_sparse ? sparse : dense)++;
    std::vector<std::int64_t> before(n * n), after_inc(n * n), after_bat(n * n);
    auto snapshot = [n](const Stn& s, std::vector<std::int64_t>& out) {
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j)
          out[i * n + j] = s.distance(s.point(i), s.point(j)).raw();
      }
    };
    snapshot(inc, before);
    inc.push_level();
    bat.push_level();
    const Status si = inc.add(more);
    const Status sb = bat.add_batch(more);
    ASSERT_EQ(static_cast<bool>(si), static_cast<bool>(sb)) << round;
    snapshot(inc, after_inc);
    snapshot(bat, after_bat);
    ASSERT_EQ(after_inc, after_bat) << round;
    if (!sb) {
      ++rejected;
      ASSERT_EQ(after_bat, before) << round;
      ASSERT_EQ(bat.edges().size(), base.size());
      continue;
    }
    inc.pop_level();
    bat.pop_level();
    snapshot(inc, after_inc);
    snapshot(bat, after_bat);
    ASSERT_EQ(after_inc, before) << round;
    ASSERT_EQ(after_bat, before) << round;
    ASSERT_EQ(bat.edges().size(), base.size());
  }
  EXPECT_EQ(sparse, 8);
  EXPECT_EQ(dense, 8);
  EXPECT_GT(rejected, 2);
}

TEST(Sparse, OriginBoundsEqualTheClosedStn) {
  bench::Rng rng(13);
  int consistent = 0;
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform(0, 60));
    Stn s = with_points(n);
    const std::vector<Edge> edges = random_edges(
        rng, s, n, n * static_cast<std::size_t>(rng.uniform(1, 4)), rng.uniform(0, 3) == 0, 9);
    const OriginBounds b = origin_bounds(edges, n);
    const bool ok = static_cast<bool>(s.add_batch(edges));
    ASSERT_EQ(b.consistent, ok) << round;
    if (!ok) {
      EXPECT_TRUE(b.up.empty());
      continue;
    }
    ++consistent;
    for (std::size_t p = 0; p < n; ++p) {
      ASSERT_EQ(b.up[p], s.distance(s.origin(), s.point(p))) << round << " " << p;
      ASSERT_EQ(b.down[p], s.distance(s.point(p), s.origin())) << round << " " << p;
      ASSERT_EQ(b.range(p), s.range(s.point(p)));
    }
  }
  EXPECT_GT(consistent, 100);
}

// --- SparseScene against Network ------------------------------------------------

// A random scene of the family, with extra constraints that often
// contradict it: Ats at random places, random convex relations, tight sizes.
Problem random_problem(bench::Rng& rng, std::size_t n, int dimensions, bool perturb,
                       std::size_t constraints_kept) {
  Problem p = bench::random_scene(n, rng.next()).problem;
  if (constraints_kept < p.constraints.size()) {
    p.constraints.erase(p.constraints.begin() + static_cast<std::ptrdiff_t>(constraints_kept),
                        p.constraints.end());
  }
  if (dimensions != 2) {
    p.dimensions = dimensions;
    for (Constraint& c : p.constraints) {  // the third axis a copy of the first
      if (auto* r = std::get_if<BoxRelation>(&c.what)) r->axes[2] = r->axes[0];
      if (auto* s = std::get_if<SizeConstraint>(&c.what)) s->length[2] = s->length[0];
      if (auto* a = std::get_if<AtConstraint>(&c.what)) {
        a->start[2] = a->start[0];
        a->end[2] = a->end[0];
      }
    }
  }
  auto object = [&] {
    return p.id(static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 1)));
  };
  if (perturb) {
    const int extra = static_cast<int>(rng.uniform(1, 4));
    for (int k = 0; k < extra; ++k) {
      const int kind = static_cast<int>(rng.uniform(0, 2));
      if (kind == 0) {
        AtConstraint at{object(), {}, {}};
        for (int a = 0; a < dimensions; ++a) {
          const std::int64_t x = rng.uniform(0, 1000);
          at.start[a] = Range::closed(fixed_from_int(x), fixed_from_int(x + 2));
        }
        p.constraints.push_back(Constraint{at, std::nullopt});
      } else if (kind == 1) {
        BoxRelation r{object(), object(), {}};
        for (int a = 0; a < dimensions; ++a) {
          Relation rel = Relation::from_bits(static_cast<std::uint16_t>(rng.uniform(1, 8191)));
          r.axes[a] = AxisRelation::of(rel.convex_closure());
        }
        p.constraints.push_back(Constraint{r, std::nullopt});
      } else {
        SizeConstraint s{object(), {}};
        for (int a = 0; a < dimensions; ++a) {
          const std::int64_t x = rng.uniform(5, 60);
          s.length[a] = Range::closed(fixed_from_int(x), fixed_from_int(x));
        }
        p.constraints.push_back(Constraint{s, std::nullopt});
      }
    }
  }
  return p;
}

::testing::AssertionResult same_answers(const Problem& p, Fixed grid) {
  Network net = p.network(grid);
  const AddResult dense = net.add_all(p.constraints);
  const SparseScene sparse(p, grid);
  const AddResult& r = sparse.result();
  if (bool(dense) != bool(r)) return ::testing::AssertionFailure() << "verdicts differ";
  if (!std::equal(dense.ids().begin(), dense.ids().end(), r.ids().begin(), r.ids().end())) {
    return ::testing::AssertionFailure() << "ids differ";
  }
  if (dense.conflict() != r.conflict() || dense.conflict_axis() != r.conflict_axis()) {
    return ::testing::AssertionFailure() << "conflicts differ";
  }
  if (!dense) return ::testing::AssertionSuccess();
  for (int a = 0; a < p.dimensions; ++a) {
    if (net.axis(a).edges().size() != sparse.edges(a).size()) {
      return ::testing::AssertionFailure() << "edge counts differ on axis " << a;
    }
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      for (Side s : {Side::start, Side::end}) {
        if (net.range(p.id(i), a, s) != sparse.range(p.id(i), a, s)) {
          return ::testing::AssertionFailure() << "range of object " << i << " axis " << a << ": "
                                               << net.range(p.id(i), a, s).to_string() << " vs "
                                               << sparse.range(p.id(i), a, s).to_string();
        }
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Sparse, SceneAgreesWithNetworkOnRandomScenes) {
  bench::Rng rng(14);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 120; ++round) {
    const std::size_t n = 2 + static_cast<std::size_t>(rng.uniform(0, 60));
    const int dimensions = round % 5 == 0 ? 3 : 2;
    // Sometimes few constraints, so that the Network propagates one at a time.
    const std::size_t kept =
        round % 4 == 0 ? static_cast<std::size_t>(rng.uniform(0, 6)) : 1u << 20;
    const Problem p = random_problem(rng, n, dimensions, round % 3 != 0, kept);
    const Fixed grid = round % 7 == 0 ? kScale / 2 : 0;
    ASSERT_TRUE(same_answers(p, grid)) << "round " << round;
    (p.network(grid).add_all(p.constraints) ? consistent : inconsistent)++;
  }
  EXPECT_GT(consistent, 30);
  EXPECT_GT(inconsistent, 30);
}

TEST(Sparse, SceneThrowsLikeNetwork) {
  Problem p;
  p.dimensions = 1;
  const ObjectId a = p.object("a");
  SizeConstraint s{a, {}};
  s.length[0] = Range{Limit::closed(fixed_from_int(5)), Limit::closed(fixed_from_int(3))};
  p.constraints.push_back(Constraint{s, std::nullopt});
  std::string dense, sparse;
  try {
    p.network().add_all(p.constraints);
  } catch (const InvalidConstraint& e) {
    dense = e.what();
  }
  try {
    SparseScene scene(p);
  } catch (const InvalidConstraint& e) {
    sparse = e.what();
  }
  EXPECT_EQ(sparse, "Size range [5,3] is empty");
  EXPECT_EQ(sparse, dense);
}

// Issue 14: 145 copies of one `At` line with every number at the format's limit
// are answered, on the dense and on the sparse path alike.
TEST(Scene, RepeatedAtLinesAtTheNumberLimitAreAnswered) {
  std::string text = "A <b, *> B\n";
  for (int k = 0; k < 145; ++k) {
    text += "A At[-1e9,1e9][-1e9,1e9][-1e9,1e9][-1e9,1e9]\n";
  }
  const Problem p = read_problem(text, "repeat.ara");
  ASSERT_EQ(p.constraints.size(), 146u);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  ASSERT_TRUE(r);
  const SparseScene scene(p);
  ASSERT_TRUE(scene);
  const ObjectId a = p.id(0);
  for (int axis = 0; axis < 2; ++axis) {
    for (Side s : {Side::start, Side::end}) {
      EXPECT_EQ(scene.range(a, axis, s), net.range(a, axis, s));
    }
  }
  EXPECT_EQ(net.range(a, 0, Side::start),
            (Range{Limit::closed(-1000000000 * kScale), Limit::opened(1000000000 * kScale)}));
}

// Where the limit is hit (distinct pairs of points, each at the number limit),
// both paths refuse with the place of the constraint that passed it.
TEST(Scene, ExactRangeErrorNamesTheLine) {
  std::string text;
  for (int k = 0; k < 400; ++k) {
    text += "O" + std::to_string(k) + " At[-1e9,1e9][-1e9,1e9][-1e9,1e9][-1e9,1e9]\n";
  }
  const Problem p = read_problem(text, "many.ara");
  std::string dense, sparse;
  try {
    (void)p.network().add_all(p.constraints);
  } catch (const RangeError& e) {
    dense = e.what();
  }
  try {
    const SparseScene scene(p);
  } catch (const RangeError& e) {
    sparse = e.what();
  }
  // Four pairs per axis of 2e15 + 1 each: 144 objects fit in 2^60, the 145th passes it.
  EXPECT_EQ(dense,
            "many.ara:145:1: error: the bounds of the network sum past the exact range (2^60 "
            "millionths)");
  EXPECT_EQ(sparse, dense);
}

}  // namespace
}  // namespace araplus
