// SPDX-License-Identifier: MIT
// Every conflict with its amount: planted independent errors are all found, each
// irreducible, each amount the least relaxation that z3 finds; and the words.
#include "araplus/conflicts.h"

#include <gtest/gtest.h>
#include <z3++.h>

#include <random>
#include <string>

#include "araplus/reader.h"

using namespace araplus;

namespace {

Problem parse(const std::string& text) { return read_problem(text, "test.ara"); }

bool consistent(const Problem& p, const std::vector<Constraint>& cs) {
  Network net = p.network();
  return bool(net.add_all(cs));
}

// The least total relaxation of the bounds of `constraints` (on every axis) that
// makes them consistent, by linear optimisation over the reals: each difference
// edge `x_to - x_from <= w` becomes `<= w + r_e`, r_e >= 0, strict read as weak
// (the least relaxation is an infimum), minimise the sum.
std::int64_t least_relaxation(const Problem& p, const std::vector<std::size_t>& constraints) {
  z3::context ctx;
  z3::optimize opt(ctx);
  const Network net = p.network();
  z3::expr total = ctx.real_val("0");
  int n = 0;
  for (int a = 0; a < p.dimensions; ++a) {
    std::vector<z3::expr> v;
    for (std::size_t i = 0; i < net.axis(a).size(); ++i) {
      v.push_back(ctx.real_const(("v" + std::to_string(a) + "_" + std::to_string(i)).c_str()));
    }
    opt.add(v[0] == 0);
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      opt.add(v[endpoint(p.id(i), Side::end).index()] >= v[endpoint(p.id(i), Side::start).index()]);
    }
    for (std::size_t c : constraints) {
      const auto metric = net.metric(p.constraints[c]);
      for (const Edge& e : metric[a]) {
        if (e.bound.is_infinite()) continue;
        z3::expr r = ctx.real_const(("r" + std::to_string(n++)).c_str());
        opt.add(r >= 0);
        opt.add(v[e.to.index()] - v[e.from.index()] <=
                ctx.int_val(static_cast<int64_t>(e.bound.value().millionths())) + r);
        total = total + r;
      }
    }
  }
  const z3::optimize::handle h = opt.minimize(total);
  if (opt.check() != z3::sat) throw std::runtime_error("z3: not sat");
  const z3::expr value = opt.lower(h);
  std::int64_t num = 0, den = 0;
  if (!Z3_get_numeral_rational_int64(ctx, value, &num, &den) || den != 1) {
    throw std::runtime_error("z3: not an integer: " + value.to_string());
  }
  return num;
}

}  // namespace

TEST(Conflicts, ConsistentHasNone) {
  EXPECT_TRUE(find_conflicts(parse("dimensions 1\nA At[0,0][2,2]\n")).empty());
}

TEST(Conflicts, TheWordsOfTheIssue) {
  const Problem p = parse(
      "dimensions 1\nBowl At[50,50][60,60]\nPlate At[40,40][50,50]\nBowl <bi[6,inf)> Plate\n");
  const auto cs = find_conflicts(p);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].constraints, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(cs[0].axis, 0);
  EXPECT_EQ(cs[0].amount, Fixed(6));
  EXPECT_FALSE(cs[0].strict);
  EXPECT_EQ(cs[0].blamed.constraint, 0u);  // an observation, the first
  EXPECT_EQ(cs[0].blamed.shortfall, Fixed(6));
  EXPECT_EQ(cs[0].words, "Bowl.x- must be at least 56; it is observed at 50: 6 short");
}

TEST(Conflicts, WordsForAnUpperBoundASizeAndAStrictGap) {
  {  // at most: the other At, then the gap's upper bound
    const Problem p =
        parse("dimensions 1\nB At[50,50][60,60]\nA At[30,30][40,40]\nB <bi[0,4]> A\n");
    const auto cs = find_conflicts(p);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].amount, Fixed(6));
    EXPECT_EQ(cs[0].words, "B.x- must be at most 44; it is observed at 50: 6 over");
  }
  {  // a Size alone with no observation in the cycle... but the At is preferred
    const Problem p = parse("dimensions 1\naxis t\nA Size[2,3]\nA At[0,0][5,5]\n");
    const auto cs = find_conflicts(p);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].amount, Fixed(2));
    EXPECT_EQ(cs[0].words, "A.t- must be at least 2; it is observed at 0: 2 short");
  }
  {  // a strict gap of zero: more than 0
    const Problem p = parse("dimensions 1\nA At[0,0][2,2]\nB At[2,2][4,4]\nA <b> B\n");
    const auto cs = find_conflicts(p);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].amount, Fixed());
    EXPECT_TRUE(cs[0].strict);
    EXPECT_EQ(cs[0].words, "A.x+ must be less than 2; it is observed at 2: more than 0 over");
  }
  {  // relations only: their difference
    const Problem p = parse("dimensions 1\nA <b[1,2]> B\nB <b[1,2]> C\nA <di> C\nA Size[1,3]\n");
    const auto cs = find_conflicts(p);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].constraints, (std::vector<std::size_t>{0, 1, 2}));
    EXPECT_EQ(cs[0].amount.millionths(), least_relaxation(p, cs[0].constraints));
    EXPECT_EQ(cs[0].words,
              "B.x- - A.x+ must be less than -1; line 2 needs at least 1: more than 2 over");
  }
  {  // a length: the Size before the relation
    const Problem p = parse("dimensions 1\nA Size[1,2]\nA <di> B\nB Size[3,4]\n");
    const auto cs = find_conflicts(p);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].amount, Fixed(1));
    EXPECT_EQ(cs[0].words,
              "A's length on x must be more than 3; its Size allows at most 2: more than 1 short");
  }
}

TEST(Conflicts, TheLimitCapsTheCount) {
  const Problem p = parse(
      "dimensions 1\nA At[0,0][2,2]\nA Size[3,4]\nB At[10,10][12,12]\nB Size[3,4]\n"
      "C At[20,20][22,22]\nC Size[3,4]\n");
  EXPECT_EQ(find_conflicts(p).size(), 3u);
  EXPECT_EQ(find_conflicts(p, {2, Fixed()}).size(), 2u);
  EXPECT_EQ(find_conflicts(p, {1, Fixed()}).size(), 1u);
}

TEST(Conflicts, PlantedIndependentErrorsAreAllFoundIrreducibleAndMeasuredExactly) {
  std::mt19937 rng(2013);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  int by_count[5] = {0, 0, 0, 0, 0}, multi = 0;
  for (int round = 0; round < 120; ++round) {
    const int dims = 1 + round % 2, planted = 1 + round % 4;
    std::string s = "dimensions " + std::to_string(dims) + "\n";
    auto at = [&](const std::string& o, int x1, int x2) {
      s += o + " At[" + std::to_string(x1) + "," + std::to_string(x1) + "]";
      if (dims == 2) s += "[0,0]";
      s += "[" + std::to_string(x2) + "," + std::to_string(x2) + "]";
      if (dims == 2) s += "[5,5]";
      s += "\n";
    };
    for (int g = 0; g < planted; ++g) {
      const std::string a = "A" + std::to_string(g), b = "B" + std::to_string(g),
                        c = "C" + std::to_string(g);
      const int base = 100 * g, wa = uniform(2, 5), gap = uniform(2, 9), wb = uniform(2, 5);
      at(a, base, base + wa);
      at(b, base + wa + gap, base + wa + gap + wb);
      const std::string any = dims == 2 ? ", *" : "";
      switch (uniform(0, 3)) {
        case 0:  // the gap is too small for the rule
          s += a + " <b[" + std::to_string(gap + uniform(1, 4)) + ",inf)" + any + "> " + b + "\n";
          break;
        case 1:  // too large
          s += a + " <b[0," + std::to_string(gap - uniform(1, 2)) + "]" + any + "> " + b + "\n";
          break;
        case 2:  // a size the rule refuses
          s += a + " Size[" + std::to_string(wa + uniform(1, 3)) + ",20]" +
               (dims == 2 ? "[1,9]" : "") + "\n";
          break;
        default: {  // a chain through a third object, loose observations
          const int wc = uniform(1, 3);
          s += c + " Size[" + std::to_string(wc) + "," + std::to_string(wc + 1) + "]" +
               (dims == 2 ? "[1,9]" : "") + "\n";
          s += a + " <b[1,inf)" + any + "> " + c + "\n";
          s += c + " <b[" + std::to_string(gap) + ",inf)" + any + "> " + b + "\n";
          ++multi;
        }
      }
    }
    const Problem p = parse(s);
    SCOPED_TRACE(s);
    const auto found = find_conflicts(p);
    ASSERT_EQ(found.size(), static_cast<std::size_t>(planted));
    {  // The same from the first conflict of the caller's own check.
      Network net = p.network();
      const AddResult r = net.add_all(p.constraints);
      ASSERT_FALSE(r);
      std::vector<std::size_t> first;
      for (std::size_t i = 0; i < r.ids().size(); ++i) {
        if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i])) {
          first.push_back(i);
        }
      }
      const auto again = find_conflicts(p, first, r.conflict_axis());
      ASSERT_EQ(again.size(), found.size());
      for (std::size_t i = 0; i < found.size(); ++i) {
        EXPECT_EQ(again[i].constraints, found[i].constraints);
        EXPECT_EQ(again[i].amount, found[i].amount);
        EXPECT_EQ(again[i].words, found[i].words);
      }
    }
    ++by_count[planted];
    std::vector<char> used(p.constraints.size(), 0);
    for (const ConflictAmount& c : found) {
      // Disjoint, inconsistent, irreducible.
      std::vector<Constraint> cs;
      for (std::size_t i : c.constraints) {
        EXPECT_FALSE(used[i]);
        used[i] = 1;
        cs.push_back(p.constraints[i]);
      }
      EXPECT_FALSE(consistent(p, cs));
      for (std::size_t drop = 0; drop < cs.size(); ++drop) {
        std::vector<Constraint> rest = cs;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(drop));
        EXPECT_TRUE(consistent(p, rest)) << "without " << drop;
      }
      EXPECT_EQ(c.amount.millionths(), least_relaxation(p, c.constraints));
      EXPECT_FALSE(c.words.empty());
      EXPECT_LE(c.amount, c.blamed.shortfall);
    }
  }
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(by_count[k], 30);
  EXPECT_GT(multi, 10);
}
