// SPDX-License-Identifier: MIT
// Rigidity (both definitions), the culprit search against the reference
// enumeration, and the recovery recommendation on the paper's scene.
#include "araplus/recover.h"

#include <gtest/gtest.h>
#include <z3++.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "araplus/reader.h"
#include "expect-throw.h"
#include "recover-scenes.h"

using namespace araplus;

namespace {

const std::string kTableSetting = ARAPLUS_SOURCE_DIR "/examples/table-setting.ara";

std::vector<std::string> names(const Problem& p, std::span<const ObjectId> ids) {
  std::vector<std::string> out;
  for (ObjectId o : ids) out.push_back(p.names[o.index()]);
  return out;
}

using Strings = std::vector<std::string>;

Problem parse(const std::string& text) { return read_problem(text, "test.ara"); }

}  // namespace

// --- Rigidity -----------------------------------------------------------------

TEST(Rigidity, Names) {
  EXPECT_EQ(parse_rigidity("pairwise"), Rigidity::pairwise);
  EXPECT_EQ(parse_rigidity("reference"), Rigidity::reference);
  EXPECT_EQ(to_string(Rigidity::reference), "reference");
  try {
    parse_rigidity("rms");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown rigidity 'rms': expected pairwise or reference");
  }
}

TEST(Rigidity, HandComputedValues) {
  // One fixed interval: its two endpoints are rigid.
  {
    Problem p = parse("dimensions 1\nA At[0,0][2,2]\n");
    Network net = p.network();
    ASSERT_TRUE(net.add_all(p.constraints));
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::pairwise), 1.0);
    // N = 4: origin, horizon and the two endpoints, all rigid.
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::reference), std::sqrt(2.0 / 20.0 * 4.0));
  }
  // A free interval of length 2 to 4: the pair (A-, A+) has width 2, and neither
  // point is bounded against the origin.
  {
    Problem p = parse("dimensions 1\nA Size[2,4]\n");
    Network net = p.network();
    ASSERT_TRUE(net.add_all(p.constraints));
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::pairwise), 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::reference), std::sqrt(2.0 / 20.0 * 2.0));
  }
  // Two axes: the mean. x: A- in [0,1], A+ in [3,3.5]: pair widths
  // dmax - dmin = (3.5 - 0) - (3 - 1) = 1.5. y: nothing, so the pair counts 0.5
  // (A+ - A- > 0 only bounds one side: unbounded, 0).
  {
    Problem p = parse("A At[0,1][-inf,inf][3,3.5][-inf,inf]\n");
    Network net = p.network();
    ASSERT_TRUE(net.add_all(p.constraints));
    EXPECT_DOUBLE_EQ(axis_rigidity(net.axis(0), Rigidity::pairwise), 1.0 / 2.5);
    EXPECT_DOUBLE_EQ(axis_rigidity(net.axis(1), Rigidity::pairwise), 0.0);
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::pairwise), 0.2);
    const double rx = std::sqrt(2.0 / 20.0 * (2.0 + 1.0 / 4.0 + 1.0 / 2.25));
    const double ry = std::sqrt(2.0 / 20.0 * 2.0);
    EXPECT_DOUBLE_EQ(rigidity(net, Rigidity::reference), (rx + ry) / 2.0);
  }
  // No objects: no pairs.
  Network empty(2);
  EXPECT_EQ(rigidity(empty, Rigidity::pairwise), 0.0);
}

TEST(Rigidity, PairRigidityIsSymmetricAndOneOnTheDiagonal) {
  Problem p = parse("dimensions 1\nA Size[2,4]\nB <b[1,5]> A\n");
  Network net = p.network();
  ASSERT_TRUE(net.add_all(p.constraints));
  const Stn& x = net.axis(0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(pair_rigidity(x, x.point(i), x.point(i)), 1.0);
    for (std::size_t j = 0; j < x.size(); ++j) {
      EXPECT_EQ(pair_rigidity(x, x.point(i), x.point(j)), pair_rigidity(x, x.point(j), x.point(i)));
    }
  }
  // B+ to A-: gap in [1,5].
  const PointId bp = net.point(*p.find("B"), 0, Side::end);
  const PointId am = net.point(*p.find("A"), 0, Side::start);
  EXPECT_DOUBLE_EQ(pair_rigidity(x, bp, am), 1.0 / 5.0);
}

// dmax and dmin of every pair of endpoints by linear optimisation over the same
// difference constraints (each constraint's metric translation and every
// interval's positive length), with strict inequalities relaxed to weak ones:
// the supremum over a non-empty set cut by strict inequalities is the maximum over
// its closure. Unbounded is reported as nothing.
namespace {

std::optional<std::int64_t> optimise(z3::context& ctx, const std::vector<z3::expr>& constraints,
                                     const z3::expr& objective, bool maximise) {
  z3::optimize opt(ctx);
  for (const z3::expr& c : constraints) opt.add(c);
  const z3::optimize::handle h = maximise ? opt.maximize(objective) : opt.minimize(objective);
  if (opt.check() != z3::sat) throw std::runtime_error("z3: not sat");
  const z3::expr v = maximise ? opt.upper(h) : opt.lower(h);
  if (!v.is_numeral()) return std::nullopt;  // oo or -oo
  std::int64_t num = 0, den = 0;
  if (!Z3_get_numeral_rational_int64(ctx, v, &num, &den) || den != 1) {
    throw std::runtime_error("z3: optimum is not an integer: " + v.to_string());
  }
  return num;
}

}  // namespace

TEST(Rigidity, PairwiseMatchesLinearOptimisationOnRandomNetworks) {
  std::mt19937 rng(20130101);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto range = [&]() {
    const int l = uniform(-10, 10), u = l + uniform(0, 12);
    Range r = Range::closed(fixed_from_int(l), fixed_from_int(u));
    if (uniform(0, 3) == 0) r.hi = Limit::unbounded();
    if (uniform(0, 3) == 0) r.lo = Limit::unbounded();
    if (uniform(0, 2) == 0 && !r.lo.infinite && u > l) r.lo.open = true;
    return r;
  };
  int checked = 0, loose = 0;
  for (int round = 0; round < 30; ++round) {
    const int dims = 1 + round % 2;
    const int objects = uniform(2, 4);
    const Fixed grid = round % 4 == 3 ? fixed_from_int(1) : Fixed();
    Problem p;
    p.dimensions = dims;
    for (int i = 0; i < objects; ++i) p.object(std::string("o").append(std::to_string(i)));
    Network net = p.network(grid);
    for (int c = 0; c < 3 * objects; ++c) {
      const ObjectId a = p.id(uniform(0, objects - 1));
      auto make = [&]() -> Constraint {
        switch (uniform(0, 2)) {
          case 0: {
            const ObjectId b = p.id((a.index() + uniform(1, objects - 1)) % objects);
            BoxRelation r{a, b, {}};
            for (int x = 0; x < dims; ++x) {
              const Atom atom = static_cast<Atom>(uniform(0, kAtomCount - 1));
              if (uniform(0, 1)) {
                r.axes[x] = AxisRelation::atom(atom, {range(), range(), range()});
                for (Range& s : r.axes[x].slots) {  // gaps are positive
                  if (s.lo.infinite || s.lo.value < Fixed()) s.lo = Limit::closed(Fixed());
                  if (!s.hi.infinite && s.hi.value <= s.lo.value)
                    s.hi = s.lo = Limit::closed(s.lo.value);
                }
              } else {
                const Atom other = static_cast<Atom>(uniform(0, kAtomCount - 1));
                r.axes[x] = AxisRelation::of((Relation(atom) | Relation(other)).convex_closure());
              }
            }
            return Constraint{r, std::nullopt};
          }
          case 1: {
            SizeConstraint s{a, {}};
            for (int x = 0; x < dims; ++x) {
              s.length[x] =
                  Range::closed(fixed_from_int(uniform(1, 3)), fixed_from_int(uniform(3, 9)));
              if (uniform(0, 2) == 0) s.length[x].hi = Limit::unbounded();
            }
            return Constraint{s, std::nullopt};
          }
          default: {
            AtConstraint at{a, {}, {}};
            for (int x = 0; x < dims; ++x) {
              at.start[x] = range();
              at.end[x] = range();
            }
            return Constraint{at, std::nullopt};
          }
        }
      };
      net.add(make());  // rejected ones change nothing
    }
    for (int x = 0; x < dims; ++x) {
      z3::context ctx;
      std::vector<z3::expr> points, constraints;
      for (std::size_t i = 0; i < net.axis(x).size(); ++i) {
        points.push_back(ctx.real_const(std::string("p").append(std::to_string(i)).c_str()));
      }
      auto impose = [&](const Edge& e) {  // x_to - x_from <= c (strict relaxed)
        constraints.push_back(points[e.to.index()] - points[e.from.index()] <=
                              ctx.int_val(static_cast<int64_t>(e.bound.value().millionths())));
      };
      constraints.push_back(points[0] == 0);
      for (const ConstraintEntry& entry : net.constraints()) {
        const auto metric = net.metric(entry.constraint);
        for (const Edge& e : metric[x]) impose(e);
      }
      for (int i = 0; i < objects; ++i) {  // positive length, as the grid reads it
        const PointId s = net.point(p.id(i), x, Side::start), e = net.point(p.id(i), x, Side::end);
        impose(Edge{e, s, Bound::le(-grid), 0});
      }
      const std::size_t endpoints = 2 * objects;
      double sum = 0;
      for (std::size_t i = 1; i <= endpoints; ++i) {
        for (std::size_t j = i + 1; j <= endpoints; ++j) {
          const z3::expr diff = points[j] - points[i];
          const auto hi = optimise(ctx, constraints, diff, true);
          const auto lo = optimise(ctx, constraints, diff, false);
          const Stn& axis = net.axis(x);
          const Bound up = axis.distance(axis.point(i), axis.point(j));
          const Bound down = axis.distance(axis.point(j), axis.point(i));
          ASSERT_EQ(hi.has_value(), up.is_finite());
          ASSERT_EQ(lo.has_value(), down.is_finite());
          if (hi) {
            EXPECT_EQ(*hi, up.value().millionths());
          }
          if (lo) {
            EXPECT_EQ(*lo, -down.value().millionths());
          }
          const double r = hi && lo ? 1.0 / (1.0 + static_cast<double>(*hi - *lo) / kScale) : 0.0;
          EXPECT_DOUBLE_EQ(pair_rigidity(axis, axis.point(i), axis.point(j)), r);
          sum += r * r;
          ++checked;
          if (r > 0 && r < 1) ++loose;  // bounded both ways, not rigid
        }
      }
      const double expected = std::sqrt(sum / (endpoints * (endpoints - 1) / 2.0));
      EXPECT_NEAR(axis_rigidity(net.axis(x), Rigidity::pairwise), expected, 1e-12);
    }
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(loose, 200);
}

// --- The paper's scene ------------------------------------------------------------

TEST(Recover, TableSettingReferenceRigidityReproducesTheAuthorsNumbers) {
  const Problem p = read_problem_file(kTableSetting);
  const Culprits c = find_culprits(p, {Rigidity::reference, fixed_from_int(1)});
  ASSERT_EQ(c.outcome, Culprits::Outcome::recovered);
  EXPECT_EQ(names(p, c.movable), (Strings{"fork", "knife"}));
  ASSERT_EQ(c.candidates.size(), 2u);
  EXPECT_EQ(names(p, c.candidates[0].remove), Strings{"fork"});
  EXPECT_EQ(names(p, c.candidates[1].remove), Strings{"knife"});
  EXPECT_NEAR(c.candidates[0].rigidity, 0.272078, 5e-7);
  EXPECT_NEAR(c.candidates[1].rigidity, 0.271767, 5e-7);
  EXPECT_EQ(names(p, c.culprits()), Strings{"knife"});
}

TEST(Recover, TableSettingChoosesTheKnifeInEveryMode) {
  const Problem p = read_problem_file(kTableSetting);
  for (Rigidity kind : {Rigidity::pairwise, Rigidity::reference}) {
    for (Fixed grid : {Fixed{0}, fixed_from_int(1)}) {
      const RecoverOptions o{kind, grid};
      const Culprits c = find_culprits(p, o);
      ASSERT_EQ(c.outcome, Culprits::Outcome::recovered);
      ASSERT_EQ(c.candidates.size(), 2u);
      EXPECT_LT(c.candidates[1].rigidity, c.candidates[0].rigidity);
      EXPECT_EQ(names(p, c.culprits()), Strings{"knife"});
      const Culprits r = find_culprits_reference(p, o);
      EXPECT_EQ(r.candidates[0].rigidity, c.candidates[0].rigidity);
      EXPECT_EQ(r.candidates[1].rigidity, c.candidates[1].rigidity);
    }
  }
  // Exact strictness, reference rigidity: slightly different from the grid's.
  const Culprits exact = find_culprits(p, {Rigidity::reference, Fixed()});
  EXPECT_NEAR(exact.candidates[0].rigidity, 0.272051, 5e-7);
  EXPECT_NEAR(exact.candidates[1].rigidity, 0.271734, 5e-7);
}

TEST(Recover, TableSettingConflictIsTheKnifeAndForkObservations) {
  const Problem p = read_problem_file(kTableSetting);
  const Culprits c = find_culprits(p);
  ASSERT_FALSE(c.conflict.empty());
  std::vector<int> lines;
  for (std::size_t i : c.conflict) lines.push_back(p.constraints[i].source->line);
  // Both observations are in it, since dropping either one repairs the scene.
  EXPECT_NE(std::find(lines.begin(), lines.end(), 23), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), 24), lines.end());
}

TEST(Recover, TableSettingRecommendationMovesTheKnifeToAnAdmissiblePlace) {
  const Problem p = read_problem_file(kTableSetting);
  const ObjectId knife = *p.find("knife");
  for (Fixed grid : {Fixed{0}, fixed_from_int(1)}) {
    const Recovery r = recommend_recovery(p, {Rigidity::pairwise, grid});
    ASSERT_EQ(r.moves.size(), 1u);
    const Move& m = r.moves[0];
    EXPECT_EQ(m.object, knife);
    EXPECT_EQ(m.from.start[0], fixed_from_int(40));
    EXPECT_EQ(m.from.start[1], fixed_from_int(10));
    EXPECT_EQ(m.from.end[0], fixed_from_int(46));
    EXPECT_EQ(m.from.end[1], fixed_from_int(29));
    for (int a = 0; a < 2; ++a) {
      EXPECT_TRUE(m.region.lower[a].contains(m.to.start[a]));
      EXPECT_TRUE(m.region.upper[a].contains(m.to.end[a]));
    }
    // The knife goes right of where it was (the fork stays, so there is room).
    EXPECT_GT(m.to.start[0], m.from.start[0]);
    // The repaired network admits the knife there, and the cup where the same
    // solution puts it.
    Network net = r.repaired;
    for (const char* name : {"knife", "Cup"}) {
      const ObjectId o = *p.find(name);
      const Box& b = r.solution.boxes[o.index()];
      AtConstraint at{o, {}, {}};
      for (int a = 0; a < 2; ++a) {
        at.start[a] = Range::point(b.start[a]);
        at.end[a] = Range::point(b.end[a]);
      }
      EXPECT_TRUE(net.add(Constraint{at, std::nullopt})) << name;
    }
    // The repaired network is the problem without the knife's observation.
    EXPECT_EQ(net.constraints().size(), p.constraints.size() - 1 + 2);
  }
}

// --- Outcomes and rules ---------------------------------------------------------------

TEST(Recover, ConsistentProblemNeedsNothing) {
  const Problem p = parse("dimensions 1\nA At[0,0][2,2]\nB At[5,5][6,6]\nA <b> B\n");
  for (const Culprits& c : {find_culprits(p), find_culprits_reference(p)}) {
    EXPECT_EQ(c.outcome, Culprits::Outcome::consistent);
    EXPECT_EQ(names(p, c.movable), (Strings{"A", "B"}));
    EXPECT_TRUE(c.culprits().empty());
    EXPECT_TRUE(c.candidates.empty());
    EXPECT_TRUE(c.conflict.empty());
  }
  const Recovery r = recommend_recovery(p);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.solution.boxes.size(), 2u);
}

TEST(Recover, ImpossibleWhenTheRulesAloneConflict) {
  // B is fixed, so its observation stays; the rules and B's At conflict whatever A does.
  const Problem p =
      parse("dimensions 1\nA At[0,0][2,2]\nB At[5,5][6,6]\nB fixed\nB Size[3,4]\nA <b> B\n");
  for (const Culprits& c : {find_culprits(p), find_culprits_reference(p)}) {
    EXPECT_EQ(c.outcome, Culprits::Outcome::impossible);
    EXPECT_EQ(names(p, c.movable), Strings{"A"});
    EXPECT_TRUE(c.culprits().empty());
    // Lines 3 (B At) and 5 (B Size), constraints 1 and 2 (`fixed` is not one).
    EXPECT_EQ(c.conflict, (std::vector<std::size_t>{1, 2}));
    EXPECT_EQ(c.conflict_axis, 0);
  }
  const Recovery r = recommend_recovery(p);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_TRUE(r.solution.boxes.empty());
}

TEST(Recover, MalformedConstraintsThrowBeforeAnything) {
  Problem p;
  p.dimensions = 1;
  p.object("A");
  Problem other;  // an id of another problem, whose index does not fit either
  for (const char* name : {"P", "Q", "R", "S"}) other.object(name);
  AtConstraint at{other.id(3), {Range::point(Fixed())}, {Range::point(Fixed(1))}};
  p.constraints.push_back(Constraint{at, std::nullopt});
  EXPECT_THROW(find_culprits(p), InvalidConstraint);
  EXPECT_THROW(find_culprits_reference(p), InvalidConstraint);
  EXPECT_THROW(recommend_recovery(p), InvalidConstraint);
}

TEST(Recover, FixedObjectsAreNeverCandidates) {
  // A and B overlap but must be apart; B is fixed, so only A can move.
  const Problem p = parse("dimensions 1\nB At[0,0][4,4]\nB fixed\nA At[2,2][6,6]\nA <bi[1,2]> B\n");
  const Culprits c = find_culprits(p);
  EXPECT_EQ(names(p, c.movable), Strings{"A"});
  EXPECT_EQ(names(p, c.culprits()), Strings{"A"});
}

TEST(Recover, TiesGoToTheFirstSetInNameOrder) {
  // y meets z but they are observed 1 apart: dropping either frees one endpoint
  // and leaves the same rigidity. z is declared first; y still comes first.
  const Problem p = parse("dimensions 1\nz At[3,3][5,5]\ny At[0,0][2,2]\ny <m> z\n");
  for (Rigidity kind : {Rigidity::pairwise, Rigidity::reference}) {
    const Culprits c = find_culprits(p, {kind, Fixed()});
    ASSERT_EQ(c.candidates.size(), 2u);
    EXPECT_EQ(names(p, c.candidates[0].remove), Strings{"y"});
    EXPECT_EQ(names(p, c.candidates[1].remove), Strings{"z"});
    EXPECT_EQ(c.candidates[0].rigidity, c.candidates[1].rigidity);
    EXPECT_EQ(names(p, c.culprits()), Strings{"y"});
  }
  EXPECT_DOUBLE_EQ(find_culprits(p).candidates[0].rigidity, std::sqrt(3.0 / 6.0));
}

TEST(Recover, InconsistentSetsAreFilteredBeforeTheArgmin) {
  // a and b collide; c is unrelated. Without c's At, c is free, the least rigid
  // network of size 1, but still inconsistent: the paper's pseudocode (argmin,
  // then test) would pick {c} and fail. Here only {a} and {b} are candidates.
  const Problem p =
      parse("dimensions 1\na At[0,0][2,2]\nb At[1,1][3,3]\nc At[10,10][11,11]\na <b> b\n");
  const Culprits c = find_culprits(p);
  ASSERT_EQ(c.outcome, Culprits::Outcome::recovered);
  ASSERT_EQ(c.candidates.size(), 2u);
  EXPECT_EQ(names(p, c.candidates[0].remove), Strings{"a"});
  EXPECT_EQ(names(p, c.candidates[1].remove), Strings{"b"});
}

TEST(Recover, AnObjectWithSeveralAtsMovesAsAWhole) {
  // Two observations of A (x and y separately); A collides with B on x only.
  const Problem p = parse(
      "A At[0,0][-inf,inf][2,2][-inf,inf]\nA At[-inf,inf][0,0][-inf,inf][2,2]\n"
      "B At[1,1][0,0][3,3][2,2]\nB fixed\nA <b, *> B\n");
  const Culprits c = find_culprits(p);
  ASSERT_EQ(c.candidates.size(), 1u);
  EXPECT_EQ(names(p, c.culprits()), Strings{"A"});
  EXPECT_EQ(without_at(p, c.culprits()).size(), 2u);
  const Recovery r = recommend_recovery(p);
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].from.start[0], Fixed());  // the first At's x, the middle of (-inf,inf) on y
  EXPECT_EQ(r.moves[0].from.start[1], Fixed());
}

TEST(Recover, WithoutAtKeepsEverythingElseInOrder) {
  const Problem p = read_problem_file(kTableSetting);
  const ObjectId fork = *p.find("fork");
  const auto cs = without_at(p, std::span(&fork, 1));
  ASSERT_EQ(cs.size(), p.constraints.size() - 1);
  std::size_t j = 0;
  for (const Constraint& c : p.constraints) {
    if (c.source->line == 23) continue;
    EXPECT_EQ(cs[j++].source->line, c.source->line);
  }
}

// --- Fast search against the reference enumeration ------------------------------------

namespace {

void expect_same(const Problem& p, const Culprits& fast, const Culprits& ref) {
  ASSERT_EQ(fast.outcome, ref.outcome);
  EXPECT_EQ(fast.movable, ref.movable);
  EXPECT_EQ(fast.conflict, ref.conflict);
  ASSERT_EQ(fast.candidates.size(), ref.candidates.size());
  for (std::size_t i = 0; i < fast.candidates.size(); ++i) {
    EXPECT_EQ(names(p, fast.candidates[i].remove), names(p, ref.candidates[i].remove));
    EXPECT_EQ(fast.candidates[i].rigidity, ref.candidates[i].rigidity);  // bit for bit
  }
  EXPECT_EQ(fast.chosen, ref.chosen);
  EXPECT_EQ(names(p, fast.culprits()), names(p, ref.culprits()));
}

}  // namespace

TEST(Recover, FastSearchEqualsReferenceOnRandomScenes) {
  int sizes[4] = {0, 0, 0, 0};  // scenes by culprit-set size
  int several = 0;              // scenes with more than one candidate
  for (std::uint32_t seed = 1; seed <= 400; ++seed) {
    const int objects = 5 + static_cast<int>(seed % 8);  // 5..12
    const int displaced = 1 + static_cast<int>(seed / 8 % 3);
    const Problem p = read_problem(scenes::random_scene(objects, displaced, seed), "scene.ara");
    const RecoverOptions o{seed % 2 ? Rigidity::pairwise : Rigidity::reference,
                           seed % 3 == 0 ? fixed_from_int(1) : Fixed()};
    const Culprits ref = find_culprits_reference(p, o);
    const std::size_t k = ref.culprits().size();
    if (ref.outcome != Culprits::Outcome::recovered || k > 3) continue;
    ++sizes[k];
    if (ref.candidates.size() > 1) ++several;
    SCOPED_TRACE(std::string("seed ").append(std::to_string(seed)));
    expect_same(p, find_culprits(p, o), ref);
  }
  // The family covers what it should.
  EXPECT_GT(sizes[1], 40);
  EXPECT_GT(sizes[2], 40);
  EXPECT_GT(sizes[3], 20);
  EXPECT_GT(several, 20);
}

// Given the check the caller made, the recovery is the one it makes itself,
// box for box; a check of another problem is refused.
TEST(Recover, TheCallersCheckIsTakenAsItIs) {
  int recovered = 0;
  for (std::uint32_t seed = 1; seed <= 120; ++seed) {
    const Problem p = read_problem(
        scenes::random_scene(5 + static_cast<int>(seed % 6), 1 + static_cast<int>(seed % 3), seed),
        "scene.ara");
    RecoverOptions o{seed % 2 ? Rigidity::pairwise : Rigidity::reference,
                     seed % 3 == 0 ? fixed_from_int(1) : Fixed()};
    o.place = seed % 4 == 0 ? Place::centred : Place::nearest;
    const AddResult checked = p.network(o.grid).add_all(p.constraints);
    const Recovery given = recommend_recovery(p, checked, o);
    const Recovery own = recommend_recovery(p, o);
    SCOPED_TRACE(std::string("seed ").append(std::to_string(seed)));
    expect_same(p, given.search, own.search);
    EXPECT_EQ(given.search.conflict_axis, own.search.conflict_axis);
    ASSERT_EQ(given.solution.boxes.size(), own.solution.boxes.size());
    for (std::size_t i = 0; i < own.solution.boxes.size(); ++i) {
      EXPECT_EQ(given.solution.boxes[i].start, own.solution.boxes[i].start);
      EXPECT_EQ(given.solution.boxes[i].end, own.solution.boxes[i].end);
    }
    ASSERT_EQ(given.moves.size(), own.moves.size());
    EXPECT_EQ(given.displacement, own.displacement);
    EXPECT_EQ(given.repaired.constraints().size(), own.repaired.constraints().size());
    if (own.search.outcome == Culprits::Outcome::recovered) ++recovered;
  }
  EXPECT_GT(recovered, 60);
  const Problem consistent = read_problem("A Size[1,2][1,2]\nA At[0,0][0,0][1,1][1,1]\n", "a.ara");
  const Recovery r =
      recommend_recovery(consistent, consistent.network().add_all(consistent.constraints));
  EXPECT_EQ(r.search.outcome, Culprits::Outcome::consistent);
  EXPECT_EQ(r.repaired.constraints().size(), 2u);
  const Problem other = read_problem("A Size[1,2][1,2]\n", "b.ara");
  EXPECT_THROW_MSG(
      (void)recommend_recovery(consistent, other.network().add_all(other.constraints)),
      InvalidConstraint,
      "the check given is of another problem (constraints checked: 1; in the problem: 2)");
}

// A candidate whose own `At` contradicts the knowledge is a group of its own,
// and one before it in name order that fits is in no group: it stays, though
// with it in the network the other's edges close a cycle too.
TEST(Recover, ACandidateThatCannotStayGroupsNoOneElse) {
  const Problem p = parse(
      "objects Anchor, Bolt, Table\n"
      "Anchor <d, d> Table\n"
      "Bolt <d, d> Table\n"
      "Table At[0,0][0,0][10,10][10,10]\n"
      "Table fixed\n"
      "Anchor At[1,1][1,1][2,2][2,2]\n"
      "Bolt At[20,20][20,20][21,21][21,21]\n");
  for (const std::size_t limit : {std::size_t{1000}, std::size_t{1}}) {
    RecoverOptions o;
    o.max_candidates = limit;
    const Culprits c = find_culprits(p, o);
    ASSERT_EQ(c.outcome, Culprits::Outcome::recovered);
    EXPECT_EQ(names(p, c.culprits()), Strings{"Bolt"});
    ASSERT_EQ(c.groups.size(), 1u);
    EXPECT_EQ(names(p, c.groups[0].objects), Strings{"Bolt"});
    EXPECT_EQ(c.candidate_count(), "1");
  }
}

// The culprit sets as a product of independent groups are exactly the
// reference's sets: one set of each group, united, every combination once.
TEST(Recover, IndependentGroupsMultiplyToTheReferenceSets) {
  int products = 0, refused = 0;
  for (std::uint32_t seed = 1; seed <= 400; ++seed) {
    const int objects = 5 + static_cast<int>(seed % 8);
    const int displaced = 1 + static_cast<int>(seed / 8 % 3);
    const Problem p = read_problem(scenes::random_scene(objects, displaced, seed), "scene.ara");
    RecoverOptions o;
    const Culprits ref = find_culprits_reference(p, o);
    if (ref.outcome != Culprits::Outcome::recovered || ref.culprits().size() > 3) continue;
    SCOPED_TRACE(std::string("seed ").append(std::to_string(seed)));
    const Culprits listed = find_culprits(p, o);
    ASSERT_FALSE(listed.groups.empty());
    EXPECT_EQ(listed.candidate_count(), std::to_string(ref.candidates.size()));
    o.max_candidates = 2;
    if (ref.candidates.size() <= 2) continue;
    const bool too_many =
        std::any_of(listed.groups.begin(), listed.groups.end(),
                    [](const CulpritGroup& g) { return g.candidates.size() > 2; });
    Culprits c;
    try {
      c = find_culprits(p, o);
    } catch (const SearchLimitError&) {  // a group with more sets than the limit
      ++refused;
      EXPECT_TRUE(too_many);
      continue;
    }
    EXPECT_FALSE(too_many);
    ++products;
    EXPECT_TRUE(c.candidates.empty());
    ASSERT_GT(c.groups.size(), 1u);
    std::vector<Strings> product{{}};
    for (const CulpritGroup& g : c.groups) {
      std::vector<Strings> next;
      for (const Strings& so_far : product) {
        for (const Candidate& k : g.candidates) {
          Strings u = so_far;
          for (const std::string& n : names(p, k.remove)) u.push_back(n);
          std::sort(u.begin(), u.end());
          next.push_back(u);
        }
      }
      product = std::move(next);
    }
    std::sort(product.begin(), product.end());
    std::vector<Strings> expected;
    for (const Candidate& k : ref.candidates) expected.push_back(names(p, k.remove));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(product, expected);
    EXPECT_EQ(c.candidate_count(), std::to_string(ref.candidates.size()));
    Strings chosen;
    for (const CulpritGroup& g : c.groups) {
      for (const std::string& n : names(p, g.candidates[g.chosen].remove)) chosen.push_back(n);
    }
    std::sort(chosen.begin(), chosen.end());
    EXPECT_EQ(names(p, c.culprits()), chosen);
  }
  EXPECT_GT(products, 5);
  EXPECT_GT(refused, 5);
}

TEST(Recover, RepairedNetworkIsTheProblemWithoutTheCulpritsAts) {
  // `repaired` is built from the search's base plus the kept `At`s; its closure
  // and its centred solution must be those of the problem without the culprits'
  // `At`s closed from scratch.
  int recovered = 0;
  for (std::uint32_t seed = 1; seed <= 120; ++seed) {
    const int objects = 5 + static_cast<int>(seed % 8);
    const int displaced = 1 + static_cast<int>(seed / 8 % 3);
    const Problem p = read_problem(scenes::random_scene(objects, displaced, seed), "scene.ara");
    const RecoverOptions o{Rigidity::pairwise, seed % 3 == 0 ? fixed_from_int(1) : Fixed(),
                           Place::centred};
    const Recovery r = recommend_recovery(p, o);
    if (r.search.outcome == Culprits::Outcome::impossible) continue;
    SCOPED_TRACE(std::string("seed ").append(std::to_string(seed)));
    Network scratch = p.network(o.grid);
    ASSERT_TRUE(scratch.add_all(without_at(p, r.search.culprits())));
    ASSERT_EQ(r.repaired.constraints().size(), scratch.constraints().size());
    for (int a = 0; a < p.dimensions; ++a) {
      const Stn& x = r.repaired.axis(a);
      const Stn& y = scratch.axis(a);
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        for (std::size_t j = 0; j < x.size(); ++j) {
          ASSERT_EQ(x.distance(x.point(i), x.point(j)), y.distance(y.point(i), y.point(j)));
        }
      }
    }
    const Solution s = solve(scratch, Method::centered);
    ASSERT_EQ(r.solution.boxes.size(), s.boxes.size());
    for (std::size_t i = 0; i < s.boxes.size(); ++i) {
      EXPECT_EQ(r.solution.boxes[i].start, s.boxes[i].start);
      EXPECT_EQ(r.solution.boxes[i].end, s.boxes[i].end);
    }
    if (r.search.outcome == Culprits::Outcome::recovered) ++recovered;
  }
  EXPECT_GT(recovered, 40);
}

namespace araplus {
namespace {

// Recovery on a network built in code: the refused constraints are given
// beside it, and the answer is that of the same problem read from text.
TEST(Recover, OnANetworkAndTheConstraintsItRefused) {
  const Problem whole = read_problem_file(kTableSetting);
  Network net = whole.network();
  std::vector<Constraint> refused;
  for (const Constraint& c : whole.constraints) {
    if (!net.add(c)) refused.push_back(c);
  }
  ASSERT_FALSE(refused.empty());
  const Recovery from_net = recommend_recovery(net, refused);
  const Recovery from_text = recommend_recovery(whole);
  ASSERT_EQ(from_net.search.outcome, Culprits::Outcome::recovered);
  EXPECT_EQ(to_string(from_net.search.outcome), "recovered");
  ASSERT_EQ(from_net.search.culprits().size(), 1u);
  EXPECT_EQ(net.name(from_net.search.culprits()[0]), "knife");
  EXPECT_EQ(from_net.search.culprits()[0], from_text.search.culprits()[0]);
  ASSERT_EQ(from_net.search.candidates.size(), from_text.search.candidates.size());
  for (std::size_t i = 0; i < from_net.search.candidates.size(); ++i) {
    EXPECT_EQ(from_net.search.candidates[i].rigidity, from_text.search.candidates[i].rigidity);
  }
  EXPECT_EQ(from_net.moves[0].to.start[0], from_text.moves[0].to.start[0]);
  EXPECT_EQ(to_string(Culprits::Outcome::consistent), "consistent");
  EXPECT_EQ(to_string(Culprits::Outcome::impossible), "impossible");
  EXPECT_EQ(find_culprits(net, {}).outcome, Culprits::Outcome::consistent);
}

}  // namespace
}  // namespace araplus

// --- Nearest placement against z3 ---------------------------------------------------

namespace {

// A random displaced scene in `dims` dimensions: a fixed table, a row of objects
// along x with Size rules and gaps, each observed exactly (some off by one
// millionth or half a unit); `displaced` of them observed shifted on one axis,
// some also with a size the rules do not admit.
Problem displaced_scene(std::mt19937& rng, int dims, int displaced) {
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto units = [&](int u) {
    const int r = uniform(0, 5);
    return Fixed::from_millionths(std::int64_t{u} * kScale + (r == 0 ? 1 : r == 1 ? 500000 : 0));
  };
  Problem p;
  p.dimensions = dims;
  const int n = uniform(3, 6);
  const ObjectId table = p.object("table");
  std::vector<ObjectId> os;
  for (int i = 0; i < n; ++i) os.push_back(p.object("o" + std::to_string(i)));
  struct B {
    std::array<Fixed, 3> lo, hi;
  };
  std::vector<B> truth(n);
  int x = 10;
  for (int i = 0; i < n; ++i) {
    const int w = uniform(3, 6);
    truth[i].lo[0] = units(x);
    truth[i].hi[0] = truth[i].lo[0] + Fixed(w);
    x += w + uniform(3, 7);
    for (int a = 1; a < dims; ++a) {
      truth[i].lo[a] = units(uniform(8, 20));
      truth[i].hi[a] = truth[i].lo[a] + Fixed(uniform(3, 8));
    }
  }
  AtConstraint t{table, {}, {}};
  for (int a = 0; a < dims; ++a) {
    t.start[a] = Range::point(Fixed());
    t.end[a] = Range::point(Fixed(a == 0 ? x + 20 : 40));
  }
  p.constraints.push_back(Constraint{t, std::nullopt});
  p.fixed.assign(p.names.size(), false);
  p.fixed[table.index()] = true;
  for (int i = 0; i < n; ++i) {
    BoxRelation in{os[i], table, {}};
    SizeConstraint size{os[i], {}};
    for (int a = 0; a < dims; ++a) {
      in.axes[a] = AxisRelation::of(Atom::d);
      const Fixed w = truth[i].hi[a] - truth[i].lo[a];
      size.length[a] = Range::closed(w - Fixed(1), w + Fixed(uniform(0, 1)));
    }
    p.constraints.push_back(Constraint{in, std::nullopt});
    p.constraints.push_back(Constraint{size, std::nullopt});
    if (i + 1 < n && uniform(0, 9) < 8) {
      const Fixed gap = truth[i + 1].lo[0] - truth[i].hi[0];
      BoxRelation next{os[i], os[i + 1], {}};
      next.axes[0] = AxisRelation::atom(
          Atom::b, {Range::closed(gap - Fixed(uniform(0, 2)), gap + Fixed(uniform(0, 3)))});
      p.constraints.push_back(Constraint{next, std::nullopt});
    }
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(displaced);
  for (int i = 0; i < n; ++i) {
    B b = truth[i];
    if (std::find(order.begin(), order.end(), i) != order.end()) {
      const int a = uniform(0, dims - 1);
      const Fixed d = Fixed(uniform(4, 9) * (uniform(0, 1) ? 1 : -1));
      b.lo[a] += d;
      b.hi[a] += d;
      if (uniform(0, 3) == 0) b.hi[a] += Fixed(3);  // a size the rules refuse
    }
    AtConstraint at{os[i], {}, {}};
    for (int a = 0; a < dims; ++a) {
      at.start[a] = Range::point(b.lo[a]);
      at.end[a] = Range::point(b.hi[a]);
    }
    p.constraints.push_back(Constraint{at, std::nullopt});
  }
  return p;
}

// `x` minus the nearest value of the closed range `r` (0 inside it).
Fixed offset_for_test(Fixed x, const Range& r) {
  if (!r.lo.infinite && x < r.lo.value) return x - r.lo.value;
  if (!r.hi.infinite && x > r.hi.value) return x - r.hi.value;
  return Fixed();
}

// The least value of `objective` (integers, millionths) under `cs`.
std::int64_t z3_least(z3::context& ctx, const std::vector<z3::expr>& cs,
                      const z3::expr& objective) {
  z3::optimize opt(ctx);
  for (const z3::expr& c : cs) opt.add(c);
  const z3::optimize::handle h = opt.minimize(objective);
  if (opt.check() != z3::sat) throw std::runtime_error("z3: not sat");
  const z3::expr v = opt.lower(h);
  std::int64_t num = 0;
  if (!v.is_numeral() || !Z3_get_numeral_int64(ctx, v, &num)) {
    throw std::runtime_error("z3: no finite optimum: " + v.to_string());
  }
  return num;
}

}  // namespace

TEST(Nearest, PaperSceneMovesTheKnifeTheLeastAndKeepsItsSize) {
  const Problem p = read_problem_file(kTableSetting);
  for (Fixed grid : {Fixed{0}, fixed_from_int(1)}) {
    const Recovery r = recommend_recovery(p, {Rigidity::pairwise, grid, Place::nearest});
    ASSERT_EQ(r.moves.size(), 1u);
    const Move& m = r.moves[0];
    EXPECT_EQ(p.names[m.object.index()], "knife");
    // The admissible x- starts at 61: the knife moves right by 21, 6 wide and 19 tall.
    EXPECT_EQ(m.to.start[0], Fixed(61));
    EXPECT_EQ(m.to.end[0], Fixed(67));
    EXPECT_EQ(m.to.start[1], Fixed(10));
    EXPECT_EQ(m.to.end[1], Fixed(29));
    EXPECT_EQ(m.displacement, Fixed(21));
    EXPECT_EQ(r.displacement, Fixed(21));
    EXPECT_TRUE(m.size_kept);
    EXPECT_EQ(m.shift.start[0], Fixed(21));
    EXPECT_EQ(m.shift.start[1], Fixed());
    EXPECT_EQ(m.observed.lower[0], Range::point(Fixed(40)));
    // The centred placement moves it further and changes its size.
    const Recovery c = recommend_recovery(p, {Rigidity::pairwise, grid, Place::centred});
    EXPECT_GT(c.moves[0].displacement, m.displacement);
    EXPECT_FALSE(c.moves[0].size_kept);
    // The loose cup is centred around the moved knife: the whole is consistent.
    Network net = r.repaired;
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      AtConstraint at{p.id(i), {}, {}};
      for (int a = 0; a < 2; ++a) {
        at.start[a] = Range::point(r.solution.boxes[i].start[a]);
        at.end[a] = Range::point(r.solution.boxes[i].end[a]);
      }
      ASSERT_TRUE(net.add(Constraint{at, std::nullopt})) << p.names[i];
    }
  }
  EXPECT_EQ(parse_place("centered"), Place::centred);
  EXPECT_EQ(to_string(Place::nearest), "nearest");
  EXPECT_THROW(parse_place("middle"), Error);
}

// Each step of the nearest placement is the optimum z3 finds on the same axis
// (the repaired network's constraints on the 1e-6 grid, integers in millionths),
// given what the earlier steps chose: every culprit's size deviation in turn,
// then the largest shift, then each point's shift in turn. The sizes are kept
// whenever z3 can keep them, and the culprits' boxes are consistent with the rest.
TEST(Nearest, EveryStepIsTheOptimumOnRandomDisplacedScenes) {
  std::mt19937 rng(13);
  int scenes = 0, changed_size = 0, culprit_count[4] = {0, 0, 0, 0}, by_dims[4] = {0, 0, 0, 0};
  for (int round = 0; scenes < 300 && round < 3000; ++round) {
    const int dims = 1 + round % 3;
    const Problem p = displaced_scene(rng, dims, 1 + round / 3 % 3);
    const Recovery r = recommend_recovery(p, {Rigidity::pairwise, Fixed(), Place::nearest});
    const std::size_t k = r.moves.size();
    if (r.search.outcome != Culprits::Outcome::recovered || k < 1 || k > 3) continue;
    ++scenes;
    ++culprit_count[k];
    ++by_dims[dims];
    SCOPED_TRACE("round " + std::to_string(round));
    // Consistent: the problem without the culprits' At, with them at their new boxes.
    {
      Network net = p.network();
      std::vector<Constraint> cs = without_at(p, r.search.culprits());
      for (const Move& m : r.moves) {
        AtConstraint at{m.object, {}, {}};
        for (int a = 0; a < dims; ++a) {
          at.start[a] = Range::point(m.to.start[a]);
          at.end[a] = Range::point(m.to.end[a]);
        }
        cs.push_back(Constraint{at, std::nullopt});
      }
      ASSERT_TRUE(net.add_all(std::move(cs)));
    }
    Fixed largest;
    for (int a = 0; a < dims; ++a) {
      z3::context ctx;
      const Network& net = r.repaired;
      std::vector<z3::expr> v, cs;
      for (std::size_t i = 0; i < net.axis(a).size(); ++i) {
        v.push_back(ctx.int_const(("v" + std::to_string(i)).c_str()));
      }
      auto c_of = [&](std::int64_t m) { return ctx.int_val(static_cast<int64_t>(m)); };
      auto impose = [&](const Edge& e) {  // on the grid: x < c is x <= c - 1e-6
        const std::int64_t c = e.bound.value().millionths() - (e.bound.strict() ? 1 : 0);
        cs.push_back(v[e.to.index()] - v[e.from.index()] <= c_of(c));
      };
      cs.push_back(v[0] == 0);
      for (const ConstraintEntry& entry : net.constraints()) {
        const auto metric = net.metric(entry.constraint);
        for (const Edge& e : metric[a]) impose(e);
      }
      for (std::size_t i = 0; i < p.names.size(); ++i) {
        impose(Edge{endpoint(p.id(i), Side::end), endpoint(p.id(i), Side::start),
                    Bound::lt(Fixed()), 0});
      }
      auto pt = [&](ObjectId o, Side s) { return v[endpoint(o, s).index()]; };
      auto value = [&](const Move& m, Side s) {
        return (s == Side::start ? m.to.start[a] : m.to.end[a]).millionths();
      };
      auto distance = [&](const z3::expr& x, const Range& r, const std::string& name) {
        z3::expr d = ctx.int_const(name.c_str());
        cs.push_back(d >= 0);
        if (!r.lo.infinite) cs.push_back(d >= c_of(r.lo.value.millionths()) - x);
        if (!r.hi.infinite) cs.push_back(d >= x - c_of(r.hi.value.millionths()));
        return d;
      };
      // 1. Sizes, culprit by culprit.
      for (std::size_t i = 0; i < k; ++i) {
        const Move& m = r.moves[i];
        const Range& S = m.observed.lower[a];
        const Range& E = m.observed.upper[a];
        const Range lengths = Range::closed(E.lo.value - S.hi.value, E.hi.value - S.lo.value);
        const z3::expr len = pt(m.object, Side::end) - pt(m.object, Side::start);
        const z3::expr dev = distance(len, lengths, "dev" + std::to_string(i));
        const std::int64_t best = z3_least(ctx, cs, dev);
        const Fixed ours = abs(offset_for_test(m.to.end[a] - m.to.start[a], lengths));
        EXPECT_EQ(ours.millionths(), best) << "size of culprit " << i << " axis " << a;
        if (best > 0) ++changed_size;
        cs.push_back(dev <= c_of(best));
      }
      // 2. The largest shift.
      z3::expr delta = ctx.int_const("delta");
      std::vector<z3::expr> shifts;
      Fixed ours;
      for (std::size_t i = 0; i < k; ++i) {
        const Move& m = r.moves[i];
        for (Side s : {Side::start, Side::end}) {
          const Range& seen = s == Side::start ? m.observed.lower[a] : m.observed.upper[a];
          shifts.push_back(distance(pt(m.object, s), seen,
                                    "s" + std::to_string(i) + (s == Side::start ? "-" : "+")));
          cs.push_back(shifts.back() <= delta);
          ours = std::max(ours, abs(s == Side::start ? m.shift.start[a] : m.shift.end[a]));
        }
      }
      const std::int64_t best = z3_least(ctx, cs, delta);
      EXPECT_EQ(ours.millionths(), best) << "largest shift, axis " << a;
      largest = std::max(largest, ours);
      cs.push_back(delta <= c_of(best));
      // 3. Each point in turn.
      std::size_t j = 0;
      for (std::size_t i = 0; i < k; ++i) {
        const Move& m = r.moves[i];
        for (Side s : {Side::start, Side::end}) {
          const std::int64_t least = z3_least(ctx, cs, shifts[j]);
          const Fixed shift = s == Side::start ? m.shift.start[a] : m.shift.end[a];
          EXPECT_EQ(abs(shift).millionths(), least) << "point " << j << " axis " << a;
          cs.push_back(pt(m.object, s) == c_of(value(m, s)));
          ++j;
        }
      }
    }
    EXPECT_EQ(r.displacement, largest);
  }
  EXPECT_EQ(scenes, 300);
  EXPECT_GT(culprit_count[1], 50);
  EXPECT_GT(culprit_count[2], 30);
  EXPECT_GT(culprit_count[3], 10);
  EXPECT_GT(changed_size, 10);
  for (int d = 1; d <= 3; ++d) EXPECT_GT(by_dims[d], 50) << d;
}
