// SPDX-License-Identifier: MIT
// Tests of the label-correcting pass and the incremental potentials (the
// araplus/potentials.h) against Floyd-Warshall on PathWeight,
// on seeded random graphs with strict zero cycles, parallel edges, self-loops
// and negative cycles; and the worst shapes the pass is ordered for.
#include "araplus/potentials.h"

#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <span>
#include <vector>

namespace araplus::detail {
namespace {

using Dist = std::vector<std::vector<std::optional<PathWeight>>>;

// All pairs by Floyd-Warshall; nothing when a negative cycle exists. It stops
// at the first negative diagonal: past it, a negative cycle can double the
// entries at every round, past 128 bits on a graph of a hundred points.
std::optional<Dist> closure(const std::vector<Edge>& edges, std::size_t n) {
  Dist d(n, std::vector<std::optional<PathWeight>>(n));
  for (std::size_t i = 0; i < n; ++i) d[i][i] = PathWeight();
  for (const Edge& e : edges) {
    if (e.bound.is_infinite()) continue;
    auto& x = d[e.from.index()][e.to.index()];
    const PathWeight w = PathWeight::of(e.bound);
    if (!x || w < *x) x = w;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (!d[i][k] || !d[k][j]) continue;
        const PathWeight via = *d[i][k] + *d[k][j];
        if (!d[i][j] || via < *d[i][j]) d[i][j] = via;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (*d[i][i] < PathWeight()) return std::nullopt;
    }
  }
  return d;
}

std::vector<Edge> random_edges(std::mt19937& rng, std::size_t n, std::size_t m) {
  std::uniform_int_distribution<std::uint32_t> point(0, static_cast<std::uint32_t>(n - 1));
  std::uniform_int_distribution<int> value(-3, 8), kind(0, 9);
  std::vector<Edge> edges;
  for (std::size_t k = 0; k < m; ++k) {
    const int v = value(rng), t = kind(rng);
    const Bound b = t == 0 ? Bound::infinity() : t < 5 ? Bound::lt(Fixed(v)) : Bound::le(Fixed(v));
    edges.push_back(
        Edge{PointId::at(point(rng)), PointId::at(point(rng)), b, static_cast<std::uint32_t>(k)});
  }
  return edges;
}

// The edges of `cycle` (indices) form a closed walk of negative weight.
void expect_negative_cycle(const std::vector<Edge>& edges,
                           const std::vector<std::uint32_t>& cycle) {
  ASSERT_FALSE(cycle.empty());
  PathWeight w;
  for (std::size_t k = 0; k < cycle.size(); ++k) {
    const Edge& e = edges[cycle[k]];
    const Edge& next = edges[cycle[(k + 1) % cycle.size()]];
    EXPECT_EQ(e.to, next.from) << "not a closed walk";
    w = w + PathWeight::of(e.bound);
  }
  EXPECT_TRUE(w < PathWeight());
}

// The potentials are exactly the shortest distances from a virtual source at
// weight 0 to every point: min(0, d(u, v) over every u). Unique, so every pass
// that finds them (the plain sweeps of a small graph, the solver) gives these.
void expect_shortest_from_source(const std::vector<Wide>& h, const Dist& d) {
  ASSERT_EQ(h.size(), d.size());
  for (std::size_t v = 0; v < d.size(); ++v) {
    PathWeight best;
    for (std::size_t u = 0; u < d.size(); ++u) {
      if (d[u][v] && *d[u][v] < best) best = *d[u][v];
    }
    EXPECT_EQ(h[v], best.packed()) << "point " << v;
  }
}

TEST(Potentials, AgreeWithFloydWarshallOnRandomGraphs) {
  std::mt19937 rng(7);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 3000; ++round) {
    // The plain sweeps of up to 64 points (one word of points to scan, eight
    // sweeps) and of more (a bit array, a search for a cycle of the last
    // lowering arcs), the solver after them.
    const std::size_t n = 1 + (round % 10 == 0   ? 60 + rng() % 20
                               : round % 25 == 1 ? 100 + rng() % 60
                                                 : rng() % 12);
    const std::size_t m = rng() % (3 * n + 1);
    const std::vector<Edge> edges = random_edges(rng, n, m);
    const std::span<const Edge> parts[1] = {edges};
    const Digraph g(parts, n);
    std::vector<Wide> h;
    std::vector<std::uint32_t> cycle;
    const bool ok = potentials(g, h, &cycle);
    const auto d = closure(edges, n);
    ASSERT_EQ(ok, d.has_value()) << "round " << round;
    // The solver alone (no plain sweeps first) gives the same, the cycle too.
    std::vector<Wide> alone_h;
    std::vector<std::uint32_t> alone_cycle;
    ASSERT_EQ(solver_potentials(g, alone_h, &alone_cycle), ok) << "round " << round;
    EXPECT_EQ(ok ? alone_h : std::vector<Wide>(), ok ? h : std::vector<Wide>());
    EXPECT_EQ(ok ? std::vector<std::uint32_t>() : alone_cycle,
              ok ? std::vector<std::uint32_t>() : cycle);
    if (!ok) {
      ++inconsistent;
      expect_negative_cycle(edges, cycle);
      continue;
    }
    ++consistent;
    for (const Edge& e : edges) {
      if (e.bound.is_finite()) {
        EXPECT_LE(h[e.to.index()], h[e.from.index()] + PathWeight::of(e.bound).packed());
      }
    }
    expect_shortest_from_source(h, *d);
  }
  EXPECT_GT(consistent, 500);
  EXPECT_GT(inconsistent, 500);
}

// The points 0, n - 1, 1, n - 2, ...: a path that turns back at every step.
std::vector<std::uint32_t> turning_order(std::size_t n) {
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < n / 2; ++i) {
    order.push_back(i);
    order.push_back(static_cast<std::uint32_t>(n - 1 - i));
  }
  return order;
}

// A path that turns back at every step (0 -> 39 -> 1 -> 38 -> ...) gains one
// point a sweep: past the sweeps' limit, so the solver takes over, with the
// same unique potentials; and closed into a negative cycle, the cycle.
TEST(Potentials, APathAgainstTheSweepsOrderGoesToTheSolver) {
  const std::size_t n = 40;
  const std::vector<std::uint32_t> order = turning_order(n);
  std::vector<Edge> edges;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    edges.push_back(Edge{PointId::at(order[k]), PointId::at(order[k + 1]), Bound::le(Fixed(-1)),
                         static_cast<std::uint32_t>(k)});
  }
  {
    const std::span<const Edge> parts[1] = {edges};
    std::vector<Wide> h;
    ASSERT_TRUE(potentials(Digraph(parts, n), h));
    expect_shortest_from_source(h, *closure(edges, n));
    EXPECT_EQ(h[order.back()], PathWeight::of(Bound::le(Fixed(-39))).packed());
  }
  edges.push_back(Edge{PointId::at(order.back()), PointId::at(order.front()), Bound::le(Fixed(38)),
                       static_cast<std::uint32_t>(n)});
  const std::span<const Edge> parts[1] = {edges};
  std::vector<Wide> h;
  std::vector<std::uint32_t> cycle;
  ASSERT_FALSE(potentials(Digraph(parts, n), h, &cycle));
  EXPECT_EQ(cycle.size(), n);
  expect_negative_cycle(edges, cycle);
}

// The same on graphs past the stack's 1,024 points, against the solver alone
// (Floyd-Warshall would take too long): the potentials, or the cycle.
TEST(Potentials, LargeGraphsAsTheSolverAlone) {
  std::mt19937 rng(11);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 40; ++round) {
    const std::size_t n = 1000 + rng() % 1500;
    // Sparse enough that about half are consistent: value(-3, 8) over 1.2 n edges.
    const std::vector<Edge> edges = random_edges(rng, n, n + n / 5 + rng() % (n / 10));
    const std::span<const Edge> parts[1] = {edges};
    const Digraph g(parts, n);
    std::vector<Wide> h, alone_h;
    std::vector<std::uint32_t> cycle, alone_cycle;
    const bool ok = potentials(g, h, &cycle);
    ASSERT_EQ(solver_potentials(g, alone_h, &alone_cycle), ok) << "round " << round;
    if (ok) {
      ++consistent;
      EXPECT_EQ(h, alone_h) << "round " << round;
    } else {
      ++inconsistent;
      EXPECT_EQ(cycle, alone_cycle) << "round " << round;
      expect_negative_cycle(edges, cycle);
    }
  }
  EXPECT_GT(consistent, 5);
  EXPECT_GT(inconsistent, 5);
}

// Every point before every later one in a path that turns back at every step,
// each arc -1: each sweep settles one more point and lowers every one after it
// again, so the sweeps run past their budget (a slow graph, quadratic in
// sweeps) and the solver takes over; the potentials are the exact -k of the
// k-th point of the path either way.
TEST(Potentials, ACompleteOrderAgainstTheSweepsGoesToTheSolver) {
  const std::size_t n = 200;
  const std::vector<std::uint32_t> order = turning_order(n);
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      edges.push_back(Edge{PointId::at(order[i]), PointId::at(order[j]), Bound::le(Fixed(-1)),
                           static_cast<std::uint32_t>(edges.size())});
    }
  }
  const std::span<const Edge> parts[1] = {edges};
  std::vector<Wide> h;
  ASSERT_TRUE(potentials(Digraph(parts, n), h));
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(h[order[k]], PathWeight::of(Bound::le(Fixed(-static_cast<int>(k)))).packed())
        << "point " << order[k];
  }
}

TEST(Potentials, ChainsAndBoundedChainsSettle) {
  // A chain of strict edges backwards (one pass in topological order) and one
  // with bounds both ways (one component): the exact potentials.
  const std::size_t n = 20000;
  std::vector<Edge> edges;
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    edges.push_back(Edge{PointId::at(i + 1), PointId::at(i), Bound::lt(Fixed()), i});
    edges.push_back(Edge{PointId::at(i), PointId::at(i + 1), Bound::le(Fixed(2)), i});
  }
  const std::span<const Edge> parts[1] = {edges};
  std::vector<Wide> h;
  ASSERT_TRUE(potentials(Digraph(parts, n), h));
  EXPECT_EQ(h[0], PathWeight::of(Bound::lt(Fixed())).packed() * static_cast<Wide>(n - 1));
  edges.push_back(Edge{PointId::at(0), PointId::at(n - 1), Bound::lt(Fixed()), 0});
  const std::span<const Edge> closed[1] = {edges};
  std::vector<std::uint32_t> cycle;
  ASSERT_FALSE(potentials(Digraph(closed, n), h, &cycle));
  expect_negative_cycle(edges, cycle);
}

TEST(Digraph, PickedEdgesAsTheirCopy) {
  // The edges picked in place give the graph of the picked edges copied: the
  // same arcs in the same order, the same potentials, the same cycle.
  std::mt19937 rng(17);
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 2 + rng() % 10, m = 1 + rng() % (3 * n);
    const std::vector<Edge> edges = random_edges(rng, n, m);
    std::vector<std::uint32_t> pick;
    for (std::size_t k = 0; k < 2 * m; ++k) {
      if (rng() % 3 == 0) pick.push_back(static_cast<std::uint32_t>(rng() % m));
    }
    std::vector<Edge> copied;
    for (const std::uint32_t i : pick) copied.push_back(edges[i]);
    const std::span<const Edge> parts[1] = {copied};
    const Digraph a(parts, n), b(edges, pick, n);
    EXPECT_EQ(a.first, b.first);
    EXPECT_EQ(a.head, b.head);
    EXPECT_TRUE(a.weight == b.weight);
    EXPECT_EQ(a.edge, b.edge);
    EXPECT_EQ(a.negative_loop, b.negative_loop);
    std::vector<Wide> ha, hb;
    std::vector<std::uint32_t> ca, cb;
    ASSERT_EQ(potentials(a, ha, &ca), potentials(b, hb, &cb));
    EXPECT_TRUE(ha == hb);
    EXPECT_EQ(ca, cb);
  }
}

TEST(IncrementalPotentials, AgreeWithARebuildOnRandomSequences) {
  std::mt19937 rng(11);
  for (int round = 0; round < 400; ++round) {
    const std::size_t n = 2 + rng() % 10, m = 1 + rng() % (3 * n);
    const std::vector<Edge> edges = random_edges(rng, n, m);
    IncrementalPotentials p(edges, n);
    std::vector<char> active(m, 0);
    for (int step = 0; step < 60; ++step) {
      const std::uint32_t i = static_cast<std::uint32_t>(rng() % m);
      if (active[i] && rng() % 2 == 0) {
        p.remove(i);
        active[i] = 0;
        continue;
      }
      if (active[i]) continue;
      std::vector<Edge> with;
      for (std::uint32_t k = 0; k < m; ++k) {
        if (active[k] || k == i) with.push_back(edges[k]);
      }
      const bool expected = closure(with, n).has_value();
      ASSERT_EQ(p.add(i), expected) << "round " << round << " step " << step;
      if (!expected) {
        expect_negative_cycle(edges, p.cycle());
        for (std::uint32_t k : p.cycle()) EXPECT_TRUE(active[k] || k == i);
        continue;
      }
      active[i] = 1;
      // Every distance over the active edges, by Dijkstra on the potentials.
      std::vector<Edge> now;
      for (std::uint32_t k = 0; k < m; ++k) {
        if (active[k]) now.push_back(edges[k]);
      }
      const auto d = closure(now, n);
      ASSERT_TRUE(d);
      for (std::uint32_t s = 0; s < n; ++s) {
        for (std::uint32_t t = 0; t < n; ++t) {
          Wide got = 0;
          const bool reached = p.distance(s, t, got);
          ASSERT_EQ(reached, (*d)[s][t].has_value());
          if (reached) {
            EXPECT_TRUE(got == (*d)[s][t]->packed());
          }
        }
      }
    }
  }
}

TEST(AllBut, LeavesExactlyTheEdgesAsked) {
  std::mt19937 rng(5);
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 2 + rng() % 8, m = 1 + rng() % (2 * n);
    const std::vector<Edge> edges = random_edges(rng, n, m);
    IncrementalPotentials p(edges, n);
    AllBut all_but(p, m);
    std::vector<char> dropped(m, 0);
    for (int step = 0; step < 20; ++step) {
      if (rng() % 5 == 0) {
        const std::uint32_t k = static_cast<std::uint32_t>(rng() % m);
        all_but.drop(k);
        dropped[k] = 1;
      }
      std::vector<std::uint32_t> out;
      for (std::uint32_t k = 0; k < m; ++k) {
        if (rng() % 4 == 0) out.push_back(k);
      }
      std::vector<Edge> wanted;
      for (std::uint32_t k = 0; k < m; ++k) {
        if (!dropped[k] && std::find(out.begin(), out.end(), k) == out.end()) {
          wanted.push_back(edges[k]);
        }
      }
      const bool expected = closure(wanted, n).has_value();
      ASSERT_EQ(all_but.make(out), expected) << "round " << round << " step " << step;
      if (!expected) continue;
      for (std::uint32_t k = 0; k < m; ++k) {
        const bool in = !dropped[k] && std::find(out.begin(), out.end(), k) == out.end();
        EXPECT_EQ(p.active(k), in) << k;
      }
    }
  }
}

// A batch by the solver alone (`solver_potentials`) leaves every step as the
// default pass does: the same verdicts, cycles, potentials and active edges,
// on pools large enough for make's batches.
TEST(AllBut, ABatchByTheSolverAloneIsTheSame) {
  std::mt19937 rng(9);
  int batches_refused = 0;
  for (int round = 0; round < 300; ++round) {
    const std::size_t n = 2 + rng() % 12, m = 17 + rng() % 30;
    const std::vector<Edge> edges = random_edges(rng, n, m);
    IncrementalPotentials p(edges, n), q(edges, n);
    AllBut by_default(p, m), alone(q, m);
    for (int step = 0; step < 6; ++step) {
      std::vector<std::uint32_t> out;
      for (std::uint32_t k = 0; k < m; ++k) {
        if (rng() % (step == 0 ? 2 : 20) == 0) out.push_back(k);
      }
      const bool ok = by_default.make(out);
      ASSERT_EQ(alone.make(out, solver_potentials), ok) << "round " << round;
      if (!ok) {
        EXPECT_EQ(q.cycle(), p.cycle()) << "round " << round;
        if (step == 0) ++batches_refused;
      }
      ASSERT_EQ(std::vector<Wide>(q.potentials().begin(), q.potentials().end()),
                std::vector<Wide>(p.potentials().begin(), p.potentials().end()));
      for (std::uint32_t k = 0; k < m; ++k) EXPECT_EQ(q.active(k), p.active(k)) << k;
    }
  }
  EXPECT_GT(batches_refused, 30);
}

}  // namespace
}  // namespace araplus::detail
