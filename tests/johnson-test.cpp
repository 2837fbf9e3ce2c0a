// SPDX-License-Identifier: MIT
// Tests of Johnson's kernel: the closure against the plain Floyd-Warshall loop
// on seeded random graphs (strict zero cycles, infinities, self-loops, parallel
// edges, negative cycles), Stn::add_batch on both paths with levels, and the
// bounds against the origin against a closed Stn.
#include "araplus/johnson.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <vector>

#include "../bench/generator.h"
#include "araplus/closure.h"
#include "araplus/stn.h"
#include "units.h"

namespace araplus {
namespace {

using test::M;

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
      b = Bound::of(M(p[j] - p[i] + slack), strict);
    }
    edges.push_back(Edge{shape.point(i), shape.point(j), b, static_cast<std::uint32_t>(k)});
  }
  if (break_it) {
    for (int t = 0; t < 2; ++t) {
      const std::size_t i = pick(), j = pick();
      const std::int64_t below = rng.uniform(0, 1);
      edges.push_back(Edge{shape.point(i), shape.point(j),
                           Bound::of(M(p[j] - p[i] - below), below == 0),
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

TEST(Johnson, JohnsonEqualsThePlainLoop) {
  bench::Rng rng(11);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 400; ++round) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform(0, round < 300 ? 40 : 200));
    const Stn shape = with_points(n);
    const auto degree = static_cast<std::size_t>(rng.uniform(1, 6));
    const bool break_it = rng.uniform(0, 1) == 0;
    const int kind = static_cast<int>(rng.uniform(0, 5));
    const std::int64_t scale = kind == 0   ? (std::int64_t{1} << 40)
                               : kind == 1 ? (std::int64_t{1} << 47)
                                           : 8;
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

TEST(Johnson, SelfLoops) {
  const Stn shape = with_points(3);
  std::vector<std::int64_t> out(9);
  const Edge fine[] = {{shape.point(1), shape.point(1), Bound::le(M(0)), 0},
                       {shape.point(1), shape.point(2), Bound::lt(M(3)), 1}};
  ASSERT_TRUE(close_sparse(fine, {}, 3, out.data(), 3));
  EXPECT_EQ(out[1 * 3 + 1], Bound::zero().raw());
  EXPECT_EQ(out[1 * 3 + 2], Bound::lt(M(3)).raw());
  EXPECT_EQ(out[2 * 3 + 1], kInf);
  const Edge strict_loop[] = {{shape.point(2), shape.point(2), Bound::lt(M(0)), 0}};
  EXPECT_FALSE(close_sparse(strict_loop, {}, 3, out.data(), 3));
  EXPECT_FALSE(origin_bounds(strict_loop, 3).consistent);
}

TEST(Johnson, TheRule) {
  EXPECT_FALSE(prefer_sparse_closure(50, 10));       // small: the dense kernel
  EXPECT_FALSE(prefer_sparse_closure(801, 4284));    // the family at n = 400
  EXPECT_TRUE(prefer_sparse_closure(2001, 10416));   // and at n = 1000
  EXPECT_FALSE(prefer_sparse_closure(2001, 40000));  // denser graphs
  EXPECT_TRUE(prefer_sparse_closure(500, 300));
}

// add_batch on large sparse graphs (the Johnson path) and on dense ones (the
// kernel), against incremental addition, with levels and rejection.
TEST(Johnson, BatchPathsAgreeWithIncremental) {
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

TEST(Johnson, OriginBoundsEqualTheClosedStn) {
  bench::Rng rng(13);
  int consistent = 0;
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform(0, 60));
    Stn s = with_points(n);
    // Large weights as well: a path of a few reduced weights then passes the
    // 64-bit keys' limit, and the Dijkstras go on with 128-bit ones.
    const std::int64_t scale = rng.uniform(0, 2) == 0 ? (std::int64_t{1} << 47) : 9;
    const std::vector<Edge> edges = random_edges(
        rng, s, n, n * static_cast<std::size_t>(rng.uniform(1, 4)), rng.uniform(0, 3) == 0, scale);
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

// Distances past what the Dijkstras' 64-bit keys hold: a chain of 200 points
// whose links are near the format's largest value (1e9 units), each way, with
// chords. A few links' reduced weights already pass 2^62 as keys, so the runs
// stop and go on with 128-bit keys; the answers stay the plain loop's.
TEST(Johnson, DistancesBeyondTheNarrowKeys) {
  bench::Rng rng(17);
  for (int round = 0; round < 20; ++round) {
    constexpr std::size_t n = 200;
    Stn s = with_points(n);
    std::vector<Edge> edges;
    std::vector<std::int64_t> at(n, 0);              // a placement the edges admit
    const std::int64_t big = std::int64_t{1} << 49;  // millionths, below 1e15
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const std::int64_t gap = rng.uniform(big / 2, big);
      at[i + 1] = at[i] + gap;
      const std::int64_t up = rng.uniform(0, big / 4), down = rng.uniform(0, big / 4);
      const auto tag = static_cast<std::uint32_t>(edges.size());
      edges.push_back(Edge{s.point(i), s.point(i + 1), Bound::le(M(gap + up)), tag});
      edges.push_back(
          Edge{s.point(i + 1), s.point(i), Bound::of(M(down - gap), down > 0), tag + 1});
    }
    for (int k = 0; k < 20; ++k) {
      const auto i = static_cast<std::size_t>(rng.uniform(0, n - 2));
      const auto j = static_cast<std::size_t>(rng.uniform(static_cast<std::int64_t>(i) + 1, n - 1));
      const std::int64_t slack = rng.uniform(0, 2) == 0 ? 0 : rng.uniform(1, big);
      if (at[j] - at[i] + slack > 1'000'000'000'000'000) continue;
      edges.push_back(Edge{s.point(i), s.point(j), Bound::le(M(at[j] - at[i] + slack)),
                           static_cast<std::uint32_t>(edges.size())});
    }
    std::vector<std::int64_t> plain = open_matrix(edges, n);
    ASSERT_TRUE(close_matrix_plain(plain.data(), n, n));
    for (unsigned threads : {1u, 2u}) {
      std::vector<std::int64_t> out(n * n, 42);
      ASSERT_TRUE(close_sparse(edges, {}, n, out.data(), n, ClosureOptions{threads}));
      ASSERT_EQ(out, plain) << "round " << round << " threads " << threads;
    }
    const OriginBounds b = origin_bounds(edges, n);
    ASSERT_TRUE(b.consistent);
    for (std::size_t p = 0; p < n; ++p) {
      ASSERT_EQ(b.up[p].raw(), plain[p]) << round << " " << p;
      ASSERT_EQ(b.down[p].raw(), plain[p * n]) << round << " " << p;
    }
  }
}

// Arcs whose keys pass the 64-bit limit as they are built: with 3,000 points
// a key shifts its sum by 14 bits to make room for strict counts, so a slack
// near the format's largest value (1e9 units) is past 2^62, and both
// Dijkstras take 128-bit keys from the start. Against Bellman-Ford from the
// origin on path weights.
TEST(Johnson, OriginBoundsWithArcsPastTheNarrowKeys) {
  bench::Rng rng(19);
  constexpr std::size_t n = 3000;
  auto point = [](std::size_t i) { return PointId::at(static_cast<std::uint32_t>(i)); };
  for (int round = 0; round < 4; ++round) {
    std::vector<Edge> es;
    std::vector<std::int64_t> at(n);
    for (auto& x : at) x = rng.uniform(-1000, 1000);
    for (std::size_t k = 0; k < 3 * n; ++k) {
      const auto i = static_cast<std::size_t>(rng.uniform(0, n - 1));
      const auto j = static_cast<std::size_t>(rng.uniform(0, n - 1));
      const std::int64_t slack =
          rng.uniform(0, 19) == 0 ? rng.uniform(1, 999'000'000'000'000) : rng.uniform(0, 3);
      es.push_back(Edge{point(i), point(j), Bound::of(M(at[j] - at[i] + slack), slack % 2 == 1),
                        static_cast<std::uint32_t>(k)});
    }
    const OriginBounds b = origin_bounds(es, n);
    ASSERT_TRUE(b.consistent);
    // Bellman-Ford from the origin forward (up) and backward (down).
    for (const bool forward : {true, false}) {
      std::vector<std::optional<PathWeight>> d(n);
      d[0] = PathWeight();
      for (bool changed = true; changed;) {
        changed = false;
        for (const Edge& e : es) {
          const std::size_t u = (forward ? e.from : e.to).index();
          const std::size_t v = (forward ? e.to : e.from).index();
          if (!d[u]) continue;
          const PathWeight via = *d[u] + PathWeight::of(e.bound);
          if (!d[v] || via < *d[v]) {
            d[v] = via;
            changed = true;
          }
        }
      }
      for (std::size_t p = 0; p < n; ++p) {
        const Bound want = d[p] ? Bound::from_raw(d[p]->raw()) : Bound::infinity();
        ASSERT_EQ(forward ? b.up[p] : b.down[p], want) << round << " " << p;
      }
    }
  }
}

}  // namespace
}  // namespace araplus
