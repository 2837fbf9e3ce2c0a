// SPDX-License-Identifier: MIT
// Tests of scene matching (process 1) on the paper's table: the observed scene as
// printed does not adhere (the fork and the knife are too close), and which
// observations and rules conflict; with the knife moved it adheres.
#include "araplus/match.h"

#include <gtest/gtest.h>

#include "araplus/reader.h"

namespace araplus {
namespace {

constexpr Fixed U = Fixed(1);

constexpr const char* kKnowledge = R"(Fork  <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Knife <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Cup   <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Fork  <b[10,15], di> Cup
Knife <bi[10,15], di> Cup
Fork  Size[4,8][18,24]
Knife Size[4,8][18,24]
Cup   Size[4,7][4,7]
)";

Network knowledge() {
  const Problem p = read_problem(kKnowledge, "knowledge.ara");
  Network net = p.network();
  EXPECT_TRUE(net.add_all(p.constraints));
  return net;
}

Box box(std::int64_t x1, std::int64_t y1, std::int64_t x2, std::int64_t y2) {
  Box b;
  b.start = {x1 * U, y1 * U, Fixed()};
  b.end = {x2 * U, y2 * U, Fixed()};
  return b;
}

std::vector<Observation> scene(const Network& k, Box knife) {
  return {
      {"fork", box(31, 11, 37, 30), *k.find("Fork"), false, SourceLocation{"obs", 1, 1, "fork"}},
      {"knife", knife, *k.find("Knife"), false, SourceLocation{"obs", 2, 1, "knife"}},
      {"table2", box(0, 0, 100, 100), *k.find("Table"), true, SourceLocation{"obs", 3, 1, "t"}},
  };
}

TEST(Match, PaperSceneDoesNotAdhere) {
  const Network k = knowledge();
  const auto obs = scene(k, box(40, 10, 46, 29));
  const MatchResult r = match(k, obs);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.axis, 0);
  // The fork and the knife: the gap 40 - 37 = 3 cannot hold 10 + (a cup of
  // positive width) + 10. The conflict is irreducible, so the cup's Size (line 8)
  // is not in it: the cup's positive length alone is enough.
  EXPECT_EQ(r.conflicting_observations, (std::vector<std::size_t>{0, 1}));
  std::vector<int> lines;
  for (ConstraintId id : r.conflicting_rules) lines.push_back(r.network.find(id)->source->line);
  EXPECT_EQ(lines, (std::vector<int>{4, 5}));
  // The knowledge is untouched and the observations' objects exist, unconstrained.
  EXPECT_EQ(k.object_count(), 4u);
  EXPECT_EQ(r.network.object_count(), 7u);
  EXPECT_EQ(r.network.constraints().size(), 8u);
  EXPECT_TRUE(r.network.is_fixed(r.observed[2]));
}

TEST(Match, MovedKnifeAdheres) {
  const Network k = knowledge();
  const auto obs = scene(k, box(62, 10, 68, 29));
  const MatchResult r = match(k, obs);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r.conflicting_observations.empty());
  EXPECT_EQ(r.network.constraints().size(), 14u);
  // Unified, the knowledge objects are placed exactly.
  EXPECT_TRUE(r.network.is_exact(*r.network.find("Knife")));
  EXPECT_EQ(r.network.range(*r.network.find("Knife"), 0, Side::start), Range::point(62 * U));
}

TEST(Match, BadObservationsChangeNothing) {
  const Network k = knowledge();
  auto obs = scene(k, box(62, 10, 68, 29));
  obs[1].name = "Fork";
  EXPECT_THROW(match(k, obs), InvalidConstraint);
  obs[1].name = "fork";
  EXPECT_THROW(match(k, obs), InvalidConstraint);
  obs[1].name = "knife";
  obs[1].box = box(62, 10, 62, 29);
  EXPECT_THROW(match(k, obs), InvalidConstraint);
}

}  // namespace
}  // namespace araplus
