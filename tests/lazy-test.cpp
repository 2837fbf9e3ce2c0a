// SPDX-License-Identifier: MIT
// Tests of the Network's two ways of answering (issue 11): lazily, from the
// potentials and Dijkstras, and from the closed matrices (built before the
// constraints came, then kept closed); on random scenes, consistent and not,
// with pairwise questions between incremental additions, and at the exact-range
// limit of issue 14.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "../bench/generator.h"
#include "araplus/network.h"
#include "araplus/reader.h"
#include "araplus/solve.h"
#include "araplus/stn.h"
#include "units.h"

namespace araplus {
namespace {

using test::M;

// --- Lazy against closed ---------------------------------------------------------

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

// A network of `p` whose matrices are closed from the start (and kept closed).
Network closed_network(const Problem& p, Fixed grid) {
  Network net = p.network(grid);
  for (int a = 0; a < p.dimensions; ++a) (void)net.axis(a);
  return net;
}

// Each kept constraint's tag to its place among the network's kept ones
// (kInternal as it is): the same in networks that keep the same constraints in
// the same order, whatever their ids.
std::unordered_map<std::uint32_t, std::uint32_t> places(const Network& net) {
  std::unordered_map<std::uint32_t, std::uint32_t> out{{kInternal, kInternal}};
  const auto kept = net.constraints();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    out.emplace(kept[i].id.value(), static_cast<std::uint32_t>(i));
  }
  return out;
}

// The matrix of every axis rebuilt from the lazy network's edges by the
// dense kernel, against the network's own answers.
::testing::AssertionResult same_as_matrix(const Network& lazy, const Network& closed) {
  const auto lazy_places = places(lazy), closed_places = places(closed);
  for (int a = 0; a < lazy.dimensions(); ++a) {
    if (lazy.is_closed(a)) return ::testing::AssertionFailure() << "axis " << a << " was closed";
    if (!std::equal(lazy.edges(a).begin(), lazy.edges(a).end(), closed.axis(a).edges().begin(),
                    closed.axis(a).edges().end(), [&](const Edge& x, const Edge& y) {
                      // .at: an edge kept by no constraint fails the test by throwing.
                      return x.from == y.from && x.to == y.to && x.bound == y.bound &&
                             lazy_places.at(x.tag) == closed_places.at(y.tag);
                    })) {
      return ::testing::AssertionFailure() << "edges differ on axis " << a;
    }
    for (std::size_t i = 0; i < lazy.object_count(); ++i) {
      const ObjectId o = lazy.object(i), c = closed.object(i);
      for (Side s : {Side::start, Side::end}) {
        if (lazy.range(o, a, s) != closed.range(c, a, s)) {
          return ::testing::AssertionFailure()
                 << "range of object " << i << " axis " << a << ": "
                 << lazy.range(o, a, s).to_string() << " vs " << closed.range(c, a, s).to_string();
        }
      }
      if (lazy.length(o, a) != closed.length(c, a)) {
        return ::testing::AssertionFailure() << "length of object " << i << " axis " << a;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_answers(const Problem& p, Fixed grid, bool batch) {
  Network lazy = p.network(grid), closed = closed_network(p, grid);
  std::vector<AddResult> lazy_results, closed_results;
  if (batch) {
    lazy_results.push_back(lazy.add_all(p.constraints));
    closed_results.push_back(closed.add_all(p.constraints));
  } else {
    for (const Constraint& c : p.constraints) {
      lazy_results.push_back(lazy.add(c));
      closed_results.push_back(closed.add(c));
    }
  }
  for (std::size_t k = 0; k < lazy_results.size(); ++k) {
    const AddResult &x = lazy_results[k], &y = closed_results[k];
    if (bool(x) != bool(y)) return ::testing::AssertionFailure() << "verdicts differ at " << k;
    if (!std::equal(x.ids().begin(), x.ids().end(), y.ids().begin(), y.ids().end())) {
      return ::testing::AssertionFailure() << "ids differ at " << k;
    }
    if (x.conflict() != y.conflict() || x.conflict_axis() != y.conflict_axis()) {
      return ::testing::AssertionFailure() << "conflicts differ at " << k;
    }
  }
  for (int a = 0; a < p.dimensions; ++a) {
    // The closed matrix is the closure of its edges: rebuilt by the dense kernel alone.
    Stn fresh;
    for (std::size_t q = 1; q < closed.axis(a).size(); ++q) fresh.add_point();
    if (!fresh.add_batch(closed.axis(a).edges())) {
      return ::testing::AssertionFailure() << "the closed axis " << a << " is inconsistent";
    }
    for (std::size_t q = 0; q < fresh.size(); ++q) {
      for (std::size_t r = 0; r < fresh.size(); ++r) {
        if (fresh.distance(fresh.point(q), fresh.point(r)) !=
            closed.axis(a).distance(fresh.point(q), fresh.point(r))) {
          return ::testing::AssertionFailure() << "the kept matrix is not closed on axis " << a;
        }
      }
    }
  }
  return same_as_matrix(lazy, closed);
}

// Issue 11: 1,000 random networks, added as one batch and one by one, in 1-3 D.
TEST(Lazy, AgreesWithTheClosedMatricesOnRandomScenes) {
  bench::Rng rng(14);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 1000; ++round) {
    const std::size_t n = 2 + static_cast<std::size_t>(rng.uniform(0, 30));
    const int dimensions = round % 5 == 0 ? 3 : 2;
    // Sometimes few constraints, so that a batch propagates one at a time.
    const std::size_t kept =
        round % 4 == 0 ? static_cast<std::size_t>(rng.uniform(0, 6)) : 1u << 20;
    const Problem p = random_problem(rng, n, dimensions, round % 3 != 0, kept);
    const Fixed grid = round % 7 == 0 ? Fixed(0.5) : Fixed();
    ASSERT_TRUE(same_answers(p, grid, round % 2 == 0)) << "round " << round;
    (p.network(grid).add_all(p.constraints) ? consistent : inconsistent)++;
  }
  EXPECT_GT(consistent, 250);
  EXPECT_GT(inconsistent, 250);
}

// Pairwise and origin questions between incremental additions, removals and a
// closure half way: every answer equals the closed network's.
TEST(Lazy, QuestionsBetweenAdditionsAndRemovals) {
  bench::Rng rng(11);
  for (int round = 0; round < 60; ++round) {
    const std::size_t n = 3 + static_cast<std::size_t>(rng.uniform(0, 20));
    const Problem p = random_problem(rng, n, 2, true, 1u << 20);
    Network lazy = p.network(), closed = closed_network(p, Fixed());
    std::vector<ConstraintId> kept;
    for (std::size_t k = 0; k < p.constraints.size(); ++k) {
      const AddResult x = lazy.add(p.constraints[k]);
      ASSERT_EQ(bool(x), bool(closed.add(p.constraints[k])));
      if (x) kept.push_back(x.ids()[0]);
      const ObjectId o = lazy.object(static_cast<std::size_t>(rng.uniform(0, n - 1)));
      const int a = static_cast<int>(rng.uniform(0, 1));
      ASSERT_EQ(lazy.length(o, a), closed.length(closed.object(o.index()), a));
      ASSERT_EQ(lazy.range(o, a, Side::end), closed.range(closed.object(o.index()), a, Side::end));
      if (!kept.empty() && rng.uniform(0, 9) == 0) {  // a removal drops the matrices
        const std::size_t i = static_cast<std::size_t>(rng.uniform(0, kept.size() - 1));
        lazy.remove(kept[i]);
        closed.remove(kept[i]);
        kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
        for (int b = 0; b < 2; ++b) (void)closed.axis(b);
      }
      if (k == p.constraints.size() / 2) {  // a copy closed half way agrees on
        Network copy = lazy;
        (void)copy.axis(0);
        ASSERT_TRUE(copy.is_closed(0));
        ASSERT_FALSE(lazy.is_closed(0));
        ASSERT_EQ(copy.range(o, 0, Side::start), lazy.range(o, 0, Side::start));
      }
    }
    ASSERT_TRUE(same_as_matrix(lazy, closed)) << "round " << round;
  }
}

// Whether the network's potentials satisfy every edge it keeps.
::testing::AssertionResult potentials_hold(const Network& net) {
  for (int a = 0; a < net.dimensions(); ++a) {
    const std::span<const Wide> h = net.potentials(a);
    for (const Edge& e : net.edges(a)) {
      if (e.bound.is_infinite()) continue;
      if (h[e.to.index()] > h[e.from.index()] + PathWeight::of(e.bound).packed()) {
        return ::testing::AssertionFailure() << "an edge of axis " << a << " is violated";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// A network built afresh from `net`'s kept constraints, closed.
Network rebuilt(const Problem& p, const Network& net) {
  Network fresh = closed_network(p, Fixed());
  std::vector<Constraint> kept;
  for (const auto& e : net.constraints()) kept.push_back(e.constraint);
  if (!fresh.add_all(std::move(kept))) throw Error("a kept constraint is refused afresh");
  return fresh;
}

// A frame loop: a base kept, each frame's batch added, asked about, and taken
// back out by remove_all, which keeps the potentials (no pass). After every
// step the answers are those of a network built afresh from what is kept and
// closed, and the potentials still satisfy every edge kept; a later addition
// is refused or taken as afresh.
TEST(Lazy, FramesAddedAndRemovedAnswerAsAfresh) {
  bench::Rng rng(23);
  std::mt19937_64 shuffler(23);
  int refused = 0, taken = 0, on_edges = 0;
  for (int round = 0; round < 80; ++round) {
    // One round in twenty large enough that solve searches the edges.
    const std::size_t n = round % 20 == 0 ? 200 : 3 + static_cast<std::size_t>(rng.uniform(0, 20));
    const Problem p = random_problem(rng, n, 2, true, 1u << 20);
    Network net = p.network();
    const std::size_t half = p.constraints.size() / 2;
    for (std::size_t k = 0; k < half; ++k) (void)net.add(p.constraints[k]);
    for (int frame = 0; frame < (n > 100 ? 3 : 6); ++frame) {
      std::vector<Constraint> batch;
      for (std::size_t k = half; k < p.constraints.size(); ++k) {
        if (rng.uniform(0, 2) == 0) batch.push_back(p.constraints[k]);
      }
      if (batch.empty()) batch.push_back(p.constraints.back());
      // Even frames as one batch, odd ones one constraint.
      const AddResult r = frame % 2 == 0 ? net.add_all(batch) : net.add(batch[0]);
      (r ? taken : refused)++;
      ASSERT_TRUE(same_as_matrix(net, rebuilt(p, net))) << "round " << round << " frame " << frame;
      std::vector<ConstraintId> ids;
      if (r) ids.assign(r.ids().begin(), r.ids().end());
      // Sometimes a base constraint goes too, and an id given twice counts once.
      if (rng.uniform(0, 3) == 0 && net.constraints().size() > ids.size()) {
        ids.push_back(net.constraints()[0].id);
        ids.push_back(net.constraints()[0].id);
      }
      std::shuffle(ids.begin(), ids.end(), shuffler);
      const std::size_t before = net.constraints().size();
      net.remove_all(ids);
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      ASSERT_EQ(net.constraints().size(), before - ids.size());
      for (const ConstraintId id : ids) ASSERT_FALSE(net.find(id));
      ASSERT_TRUE(potentials_hold(net)) << "round " << round << " frame " << frame;
      ASSERT_TRUE(same_as_matrix(net, rebuilt(p, net))) << "round " << round << " frame " << frame;
      // The placements too, which search on the potentials kept (on a copy:
      // solve may close a small network's axes).
      Network fresh = p.network();
      for (const auto& e : net.constraints()) ASSERT_TRUE(fresh.add(e.constraint));  // lazily
      on_edges += solves_on_edges(net, 0);
      for (const Method m : {Method::lower, Method::centered}) {
        const Solution x = solve(Network(net), m), y = solve(fresh, m);
        ASSERT_EQ(x.boxes.size(), y.boxes.size());
        for (std::size_t i = 0; i < x.boxes.size(); ++i) {
          ASSERT_EQ(x.boxes[i].start, y.boxes[i].start) << "round " << round << " frame " << frame;
          ASSERT_EQ(x.boxes[i].end, y.boxes[i].end) << "round " << round << " frame " << frame;
        }
        ASSERT_EQ(x.notes, y.notes) << "round " << round << " frame " << frame;
      }
    }
  }
  EXPECT_GT(taken, 100);
  EXPECT_GT(refused, 50);
  EXPECT_GE(on_edges, 10);
}

// remove_all refuses an id not kept, naming it, and changes nothing.
TEST(Lazy, RemoveAllOfAnIdNotKeptChangesNothing) {
  bench::Rng rng(5);
  const Problem p = random_problem(rng, 10, 2, false, 1u << 20);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  ASSERT_TRUE(r);
  const ConstraintId gone = r.ids()[3];
  net.remove(gone);
  const std::vector<ConstraintId> ids{r.ids()[1], gone, r.ids()[5]};
  try {
    net.remove_all(ids);
    FAIL() << "no InvalidConstraint";
  } catch (const InvalidConstraint& e) {
    EXPECT_EQ(std::string(e.what()),
              "no constraint " + std::to_string(gone.value()) + " in the network");
  }
  EXPECT_EQ(net.constraints().size(), p.constraints.size() - 1);
  ASSERT_TRUE(net.find(r.ids()[1]));
  ASSERT_TRUE(same_as_matrix(net, rebuilt(p, net)));
}

// Issue 14: 145 copies of one `At` line with every number at the format's limit
// are answered, lazily and from the closed matrices alike.
TEST(Lazy, RepeatedAtLinesAtTheNumberLimitAreAnswered) {
  std::string text = "A <b, *> B\n";
  for (int k = 0; k < 145; ++k) {
    text += "A At[-1e9,1e9][-1e9,1e9][-1e9,1e9][-1e9,1e9]\n";
  }
  const Problem p = read_problem(text, "repeat.ara");
  ASSERT_EQ(p.constraints.size(), 146u);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  ASSERT_TRUE(r);
  Network closed = closed_network(p, Fixed());
  ASSERT_TRUE(closed.add_all(p.constraints));
  const ObjectId a = p.id(0);
  for (int axis = 0; axis < 2; ++axis) {
    for (Side s : {Side::start, Side::end}) {
      EXPECT_EQ(closed.range(a, axis, s), net.range(a, axis, s));
    }
  }
  EXPECT_EQ(net.range(a, 0, Side::start),
            (Range{Limit::closed(Fixed(-1000000000)), Limit::opened(Fixed(1000000000))}));
}

// Where the limit is hit (distinct pairs of points, each at the number limit),
// both ways refuse with the place of the constraint that passed it.
TEST(Lazy, ExactRangeErrorNamesTheLine) {
  std::string text;
  for (int k = 0; k < 400; ++k) {
    text.append("O").append(std::to_string(k));
    text.append(" At[-1e9,1e9][-1e9,1e9][-1e9,1e9][-1e9,1e9]\n");
  }
  const Problem p = read_problem(text, "many.ara");
  std::string dense, sparse;
  try {
    (void)p.network().add_all(p.constraints);
  } catch (const RangeError& e) {
    dense = e.what();
  }
  try {
    (void)closed_network(p, Fixed()).add_all(p.constraints);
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
