// SPDX-License-Identifier: MIT
// Tests of the sparse path: SparseScene against Network on random scenes,
// consistent and not (the same verdict, conflict and every range), the same
// errors, and the exact-range limit of issue 14 on both paths.
#include "araplus/scene.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../bench/generator.h"
#include "araplus/network.h"
#include "araplus/reader.h"
#include "units.h"

namespace araplus {
namespace {

using test::M;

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

TEST(Scene, AgreesWithNetworkOnRandomScenes) {
  bench::Rng rng(14);
  int consistent = 0, inconsistent = 0;
  for (int round = 0; round < 120; ++round) {
    const std::size_t n = 2 + static_cast<std::size_t>(rng.uniform(0, 60));
    const int dimensions = round % 5 == 0 ? 3 : 2;
    // Sometimes few constraints, so that the Network propagates one at a time.
    const std::size_t kept =
        round % 4 == 0 ? static_cast<std::size_t>(rng.uniform(0, 6)) : 1u << 20;
    const Problem p = random_problem(rng, n, dimensions, round % 3 != 0, kept);
    const Fixed grid = round % 7 == 0 ? Fixed(0.5) : Fixed();
    ASSERT_TRUE(same_answers(p, grid)) << "round " << round;
    (p.network(grid).add_all(p.constraints) ? consistent : inconsistent)++;
  }
  EXPECT_GT(consistent, 30);
  EXPECT_GT(inconsistent, 30);
}

TEST(Scene, ThrowsLikeNetwork) {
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

// Which path `ara check` takes.
TEST(Scene, TheRule) {
  EXPECT_FALSE(use_sparse_check(kSparseObjects));
  EXPECT_TRUE(use_sparse_check(kSparseObjects + 1));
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
            (Range{Limit::closed(Fixed(-1000000000)), Limit::opened(Fixed(1000000000))}));
}

// Where the limit is hit (distinct pairs of points, each at the number limit),
// both paths refuse with the place of the constraint that passed it.
TEST(Scene, ExactRangeErrorNamesTheLine) {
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
