// SPDX-License-Identifier: MIT
// The disjunction search (search.h): verdicts and scenarios on problems small
// enough to check by hand, irreducible conflicts, and the same verdict with
// and without forward checking; path consistency over the labels against the
// search without it on random networks.
#include "araplus/search.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "araplus/network.h"
#include "araplus/reader.h"
#include "araplus/solve.h"

using namespace araplus;

namespace {

Problem read(const std::string& text) { return read_problem(text, "t.ara"); }

std::vector<std::int64_t> lines(const Problem& p, const std::vector<ConstraintRef>& refs) {
  std::vector<std::int64_t> out;
  for (const ConstraintRef& r : refs) out.push_back(line_of(p, r));
  return out;
}

// Two boxes of length 2 on a shelf of length L, apart.
std::string shelf(int length) {
  return "dimensions 1\n"
         "Shelf At[0,0][" +
         std::to_string(length) + "," + std::to_string(length) +
         "]\n"
         "A Size[2,2]\n"
         "B Size[2,2]\n"
         "A <d[0,inf)[0,inf)> Shelf\n"
         "B <d[0,inf)[0,inf)> Shelf\n"
         "A apart B\n";
}

TEST(Search, TwoBoxesFitApartOnlyOnALongEnoughShelf) {
  const Problem fits = read(shelf(4));
  const SearchResult r = search(fits);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.scenario, std::vector<std::size_t>{0});  // A before or meeting B, the first disjunct
  // The scenario's network places A at [0,2] and B at [2,4] exactly.
  Network net = scenario_problem(fits, r.scenario).network();
  ASSERT_TRUE(net.add_all(scenario_problem(fits, r.scenario).constraints));
  EXPECT_EQ(net.range(*net.find("A"), 0, Side::start), Range::point(Fixed(0)));
  EXPECT_EQ(net.range(*net.find("B"), 0, Side::end), Range::point(Fixed(4)));

  const Problem tight = read(shelf(3));
  const SearchResult no = search(tight);
  EXPECT_FALSE(no.consistent);
  EXPECT_TRUE(no.scenario.empty());
  // Both disjuncts tried, or dropped by forward checking before.
  EXPECT_EQ(no.stats.nodes, 0u);
  EXPECT_EQ(no.stats.pruned, 2u);
  // Every line is needed: without the shelf's At, the sizes, the insides or
  // apart, the boxes fit.
  EXPECT_EQ(lines(tight, irreducible_conflict(tight)),
            (std::vector<std::int64_t>{2, 3, 4, 5, 6, 7}));
}

// Twenty boxes pairwise `apart` in a square filled to about 65%: the witness
// (the boxes as low as they can be) leads the search to a layout in about a
// hundred decisions, where the search without it (each pair decided in line
// order) ran past 5 s on this instance; the centred placement of the scenario
// found keeps every pair apart.
TEST(Search, TheWitnessPacksTwentyBoxes) {
  std::uint64_t seed = 7;
  auto side = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return 1 + static_cast<int>((seed >> 33) % 10);
  };
  std::vector<std::pair<int, int>> sides;
  int area = 0;
  for (int i = 0; i < 20; ++i) {
    sides.emplace_back(side(), side());
    area += sides.back().first * sides.back().second;
  }
  int w = 1;
  while (w * w * 65 < area * 100) ++w;  // filled to 65% or just below
  std::ostringstream text;
  text << "dimensions 2\nC At[0,0][0,0][" << w << ',' << w << "][" << w << ',' << w << "]\n";
  for (int i = 0; i < 20; ++i) {
    const auto [x, y] = sides[i];
    text << 'o' << i << " Size[" << x << ',' << x << "][" << y << ',' << y << "]\n";
    text << 'o' << i << " <d[0,inf)[0,inf), d[0,inf)[0,inf)> C\n";
  }
  for (int i = 0; i < 20; ++i) {
    for (int j = i + 1; j < 20; ++j) text << 'o' << i << " apart o" << j << '\n';
  }
  const Problem p = read(text.str());
  SearchOptions options;
  options.node_limit = 5000;
  const SearchResult r = search(p, options);
  ASSERT_TRUE(r.decided);
  ASSERT_TRUE(r.consistent);
  EXPECT_LT(r.stats.nodes, 1000u);
  const Problem scenario = scenario_problem(p, r.scenario);
  Network net = scenario.network();
  ASSERT_TRUE(net.add_all(scenario.constraints));
  const Solution placed = solve(net, Method::centered);
  ASSERT_TRUE(placed.exact);
  for (std::size_t i = 1; i <= 20; ++i) {
    const Box& a = placed.boxes[i];
    EXPECT_GE(a.start[0], Fixed(0));
    EXPECT_LE(a.end[0], Fixed(w));
    for (std::size_t j = 1; j < i; ++j) {
      const Box& b = placed.boxes[j];
      const bool apart = a.end[0] <= b.start[0] || b.end[0] <= a.start[0] ||
                         a.end[1] <= b.start[1] || b.end[1] <= a.start[1];
      EXPECT_TRUE(apart) << "o" << i - 1 << " and o" << j - 1 << " overlap";
    }
  }
}

TEST(Search, TheSecondDisjunctIsFoundWhenTheFirstFails) {
  const Problem p = read(
      "dimensions 1\n"
      "A At[5,5][6,6]\n"
      "B At[0,0][1,1]\n"
      "A <{b,bi}> B\n");
  const SearchResult r = search(p);
  ASSERT_TRUE(r.consistent);
  EXPECT_EQ(r.scenario, std::vector<std::size_t>{1});
  EXPECT_EQ(r.stats.nodes, 0u);  // b is refuted at once; bi is forced
  EXPECT_EQ(r.stats.forced, 1u);
}

TEST(Search, BoundedDisjunctsAreExact) {
  // A gap of 2 to 3 or of 7 to 9 on the x axis; the At leaves a gap of 5: no.
  const std::string head =
      "dimensions 1\n"
      "A Size[1,1]\n"
      "B Size[1,1]\n"
      "A <{b[2,3], b[7,9]}> B\n";
  EXPECT_FALSE(search(read(head + "A At[0,0][1,1]\nB At[6,6][7,7]\n")).consistent);
  EXPECT_TRUE(search(read(head + "A At[0,0][1,1]\nB At[9,9][10,10]\n")).consistent);
  // Strict stays strict: b is a positive gap, so meeting is not before.
  EXPECT_FALSE(
      search(read("dimensions 1\nA At[0,0][1,1]\nB At[1,1][2,2]\nA <{b,bi}> B\n")).consistent);
}

TEST(Search, ChoicesInteractAcrossConstraints) {
  // Three unit intervals in [0,3], pairwise apart: a permutation must be found.
  std::string text = "dimensions 1\nC At[0,0][3,3]\n";
  for (const char* o : {"P", "Q", "R"}) {
    text += std::string(o) + " Size[1,1]\n" + o + " <d[0,inf)[0,inf)> C\n";
  }
  text += "P apart Q\nQ apart R\nP apart R\n";
  // Q is placed first: Q at [0,1]...
  const Problem p = read(text + "Q At[0,0][1,1]\n");
  const SearchResult r = search(p);
  ASSERT_TRUE(r.consistent);
  const Problem s = scenario_problem(p, r.scenario);
  Network net = s.network();
  ASSERT_TRUE(net.add_all(s.constraints));
  EXPECT_TRUE(net.is_exact(*net.find("P")));
  // ...and a fourth box does not fit.
  const Problem four = read(text +
                            "S Size[1,1]\nS <d[0,inf)[0,inf)> C\n"
                            "S apart P\nS apart Q\nS apart R\n");
  EXPECT_FALSE(search(four).consistent);
  EXPECT_FALSE(search(four, SearchOptions{.forward_checking = false}).consistent);
}

TEST(Search, WithoutDisjunctionsItIsTheNetworksVerdict) {
  const Problem p = read("A <b, b> B\nB <b, b> A\n");
  EXPECT_FALSE(search(p).consistent);
  EXPECT_EQ(lines(p, irreducible_conflict(p)), (std::vector<std::int64_t>{1, 2}));
  EXPECT_TRUE(search(read("A <b, b> B\n")).consistent);
}

TEST(Search, ASubproblemKeepsTheObjects) {
  const Problem p = read("A apart B\nA At[0,0][1,1][2,2][3,3]\n");
  const Problem q = subproblem(p, std::vector<ConstraintRef>{{true, 0}});
  EXPECT_EQ(q.names, p.names);
  EXPECT_EQ(q.disjunctions.size(), 1u);
  EXPECT_TRUE(q.constraints.empty());
  EXPECT_EQ(q.family, p.family);
}

TEST(Search, PathConsistencyRefutesBeforeAnyDecision) {
  // A m B, B m C gives A b C; A m B, B mi C gives {eq,f,fi}; and so on: no
  // composition of {m,mi} with itself meets {m,mi}.
  const Problem p = read(
      "dimensions 1\n"
      "A <{m,mi}> B\n"
      "B <{m,mi}> C\n"
      "A <{m,mi}> C\n");
  const SearchResult with = search(p);
  EXPECT_FALSE(with.consistent);
  EXPECT_EQ(with.stats.nodes, 0u);
  const SearchResult without = search(p, SearchOptions{.path_consistency = false});
  EXPECT_FALSE(without.consistent);
  EXPECT_GT(without.stats.nodes, 0u);
  // The same in a pair's own labels: two disjunctions that share no atom.
  const SearchResult two = search(read("dimensions 1\nA <{b,bi}> B\nB <{d,di}> A\n"));
  EXPECT_FALSE(two.consistent);
  EXPECT_EQ(two.stats.nodes, 0u);
}

TEST(Search, ADisjunctTriedAndFailedIsNotSearchedAgainInItsSibling) {
  // {b,m,o,s,d,f,eq} is covered by overlapping convex pieces; once the first
  // fails, its atoms are out of the label of the next ones. The search stays
  // exact: the same scenario as without labels.
  const Problem p = read(
      "dimensions 1\n"
      "A At[0,0][1,1]\n"
      "B At[3,3][4,4]\n"
      "A <{b,m,o,s,d,f,eq,bi}> B\n"
      "B <{b,bi}> C\n"
      "A <{m,mi}> C\n");
  const SearchResult with = search(p);
  const SearchResult without = search(p, SearchOptions{.path_consistency = false});
  ASSERT_TRUE(with.consistent);
  ASSERT_TRUE(without.consistent);
  const Problem s = scenario_problem(p, with.scenario);
  Network net = s.network();
  EXPECT_TRUE(net.add_all(s.constraints));
}

// splitmix64, so the networks are the same on every run.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  int below(int n) {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<int>((z ^ (z >> 31)) % static_cast<std::uint64_t>(n));
  }

 private:
  std::uint64_t state_;
};

std::string random_label(Rng& rng) {
  static const char* kAtoms[] = {"b",  "m", "o", "fi", "di", "s", "eq",
                                 "si", "d", "f", "oi", "mi", "bi"};
  std::string label;
  int count = 0;
  while (count == 0) {
    label.clear();
    for (const char* a : kAtoms) {
      if (rng.below(2)) {
        label += (count++ ? "," : "");
        label += a;
      }
    }
  }
  return "{" + label + "}";
}

// A random network of `n` objects in 1 or 2 dimensions: non-convex labels on
// one axis, some `apart`, and with `metric` sizes, an At and bounded disjuncts.
std::string random_network(Rng& rng, int dims, int n, bool metric) {
  std::string out = "dimensions " + std::to_string(dims) + "\n";
  auto name = [](int i) { return "v" + std::to_string(i); };
  const int constraints = n + rng.below(2 * n);
  for (int c = 0; c < constraints; ++c) {
    const int a = rng.below(n);
    int b = rng.below(n - 1);
    if (b >= a) ++b;
    const int kind = rng.below(metric ? 5 : 4);
    std::string rel;
    if (kind <= 2 || dims == 1) {
      const std::string label = random_label(rng);
      rel = dims == 1      ? "<" + label + ">"
            : rng.below(2) ? "<" + label + ", *>"
                           : "<*, " + label + ">";
    }
    if (kind == 3 && dims == 2) rel = "apart";
    if (kind == 4) {
      const int lo = rng.below(4), hi = lo + rng.below(4);
      const std::string gap = "[" + std::to_string(lo) + "," + std::to_string(hi) + "]";
      rel = "<{b" + gap + ", bi" + gap + "}" + (dims == 2 ? ", *>" : ">");
    }
    if (rel.empty()) rel = "apart";
    out += name(a) + " " + rel + " " + name(b) + "\n";
  }
  if (metric) {
    for (int i = 0; i < n; ++i) {
      if (rng.below(2)) out += name(i) + " Size[1,3]" + (dims == 2 ? "[1,3]\n" : "\n");
    }
    out += name(0) + " At[0,0][1,1]" + (dims == 2 ? "[0,0][1,1]\n" : "\n");
  }
  return out;
}

TEST(Search, PathConsistencyKeepsTheVerdictOnRandomNetworks) {
  Rng rng(20261217);
  int consistent = 0, inconsistent = 0;
  std::uint64_t nodes_with = 0, nodes_without = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int dims = 1 + trial % 2;
    const bool metric = trial % 3 == 2;
    const int n = 3 + rng.below(5);
    const std::string text = random_network(rng, dims, n, metric);
    const Problem p = read(text);
    const SearchResult with = search(p);
    const SearchResult without = search(p, SearchOptions{.path_consistency = false});
    const SearchResult plain =
        search(p, SearchOptions{.forward_checking = false, .learning = false});
    ASSERT_TRUE(with.decided && without.decided && plain.decided);
    ASSERT_EQ(with.consistent, without.consistent) << text;
    ASSERT_EQ(with.consistent, plain.consistent) << text;
    // Without learning, the labels alone.
    ASSERT_EQ(search(p, SearchOptions{.learning = false}).consistent, with.consistent) << text;
    nodes_with += with.stats.nodes;
    nodes_without += without.stats.nodes;
    if (!with.consistent) {
      ++inconsistent;
      continue;
    }
    ++consistent;
    // The scenario found is a consistent network of the convex kind.
    ASSERT_EQ(with.scenario.size(), p.disjunctions.size());
    const Problem s = scenario_problem(p, with.scenario);
    Network net = s.network();
    ASSERT_TRUE(net.add_all(s.constraints)) << text;
  }
  // Both verdicts are well represented, and the labels do prune.
  EXPECT_GT(consistent, 100);
  EXPECT_GT(inconsistent, 100);
  EXPECT_LT(nodes_with, nodes_without);
}

// Restarting after every few nodes (the weights reorder the choices each
// round) keeps every verdict of the search without labels, on networks large
// enough to restart many times.
TEST(Search, RestartsKeepTheVerdictOnRandomNetworks) {
  Rng rng(20261218);
  int consistent = 0, inconsistent = 0;
  std::uint64_t restarts = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int dims = 1 + trial % 2;
    const bool metric = trial % 3 == 2;
    const int n = 6 + rng.below(6);
    const std::string text = random_network(rng, dims, n, metric);
    const Problem p = read(text);
    const SearchResult often = search(p, SearchOptions{.restart_nodes = 1});
    const SearchResult never = search(p, SearchOptions{.restart_nodes = 0});
    const SearchResult without = search(p, SearchOptions{.path_consistency = false});
    ASSERT_TRUE(often.decided && never.decided && without.decided);
    ASSERT_EQ(often.consistent, without.consistent) << text;
    ASSERT_EQ(never.consistent, without.consistent) << text;
    EXPECT_EQ(never.stats.restarts, 0u);
    restarts += often.stats.restarts;
    if (!often.consistent) {
      ++inconsistent;
      continue;
    }
    ++consistent;
    const Problem s = scenario_problem(p, often.scenario);
    Network net = s.network();
    ASSERT_TRUE(net.add_all(s.constraints)) << text;
  }
  EXPECT_GT(consistent, 50);
  EXPECT_GT(inconsistent, 50);
  EXPECT_GT(restarts, 300u);
}

}  // namespace
