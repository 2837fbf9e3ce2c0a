// SPDX-License-Identifier: MIT
// The disjunction search (search.h): verdicts and scenarios on problems small
// enough to check by hand, irreducible conflicts, and the same verdict with
// and without forward checking.
#include "araplus/search.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

}  // namespace
