// SPDX-License-Identifier: MIT
// Tests of scene description: the atom of every pair of concrete intervals
// against a placement oracle, and a round trip on random exact scenes: the
// described relations, read back with the scene's At lines, are consistent and
// each is the one that holds on the numbers.
#include "araplus/describe.h"

#include <gtest/gtest.h>

#include <random>

#include "araplus/reader.h"

namespace araplus {
namespace {

// The place of x against [4,8]: 0 before, 1 at 4, 2 inside, 3 at 8, 4 after.
int place(std::int64_t x) { return x < 4 ? 0 : x == 4 ? 1 : x < 8 ? 2 : x == 8 ? 3 : 4; }
Fixed M(std::int64_t m) { return Fixed::from_millionths(m); }

TEST(Describe, AtomOfEveryConcretePair) {
  // Every interval [a1,a2] with ends in 0..12 against B = [4,8]: the atom's
  // lattice places must be the measured ones.
  int seen = 0;
  for (std::int64_t a1 = 0; a1 <= 12; ++a1) {
    for (std::int64_t a2 = a1 + 1; a2 <= 12; ++a2) {
      const Atom atom = atom_between(M(a1), M(a2), M(4), M(8));
      EXPECT_EQ(info(atom).start_place, place(a1));
      EXPECT_EQ(info(atom).end_place, place(a2));
      seen |= 1 << static_cast<int>(atom);
    }
  }
  EXPECT_EQ(seen, (1 << kAtomCount) - 1);
  EXPECT_THROW(atom_between(M(3), M(3), M(4), M(8)), InvalidConstraint);
}

TEST(Describe, RandomExactScenesRoundTrip) {
  std::mt19937_64 rng(42);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int round = 0; round < 200; ++round) {
    const int dims = uniform(1, 3), n = uniform(2, 6);
    std::string ats = "";
    std::vector<std::array<int, 6>> boxes;
    for (int i = 0; i < n; ++i) {
      std::array<int, 6> b{};
      std::string lo, hi;
      for (int a = 0; a < dims; ++a) {
        b[a] = uniform(0, 8);
        b[3 + a] = b[a] + uniform(1, 5);  // small ranges: many meets and equalities
        lo += "[" + std::to_string(b[a]) + "," + std::to_string(b[a]) + "]";
        hi += "[" + std::to_string(b[3 + a]) + "," + std::to_string(b[3 + a]) + "]";
      }
      boxes.push_back(b);
      ats += std::string("o").append(std::to_string(i)) + " At" + lo + hi + "\n";
    }
    // One free object too, which must not be described.
    const std::string header = "dimensions " + std::to_string(dims) + "\n";
    const Problem p = read_problem(header + ats + "free Size" +
                                   std::string(dims == 1   ? "[1,2]"
                                               : dims == 2 ? "[1,2][1,2]"
                                                           : "[1,2][1,2][1,2]") +
                                   "\n");
    Network net = p.network();
    ASSERT_TRUE(net.add_all(p.constraints));
    const std::vector<PairRelation> rels = describe(net);
    ASSERT_EQ(rels.size(), static_cast<std::size_t>(n * (n - 1) / 2));
    std::string text = header;
    for (const PairRelation& r : rels) {
      const auto& A = boxes[r.a.index()];
      const auto& B = boxes[r.b.index()];
      for (int a = 0; a < dims; ++a) {
        EXPECT_EQ(r.atoms[a], atom_between(M(A[a]), M(A[3 + a]), M(B[a]), M(B[3 + a])));
      }
      text += net.name(r.a) + " " + to_string(r, dims) + " " + net.name(r.b) + "\n";
    }
    const Problem back = read_problem(text + ats);
    Network again = back.network();
    EXPECT_TRUE(again.add_all(back.constraints)) << text;
  }
}

TEST(Describe, PropagatedExactnessCounts) {
  const Problem p = read_problem("a At[0,0][0,0][2,2][2,2]\nb <m, eq> a\nb Size[3,3][2,2]\n");
  Network net = p.network();
  ASSERT_TRUE(net.add_all(p.constraints));
  const auto rels = describe(net);
  ASSERT_EQ(rels.size(), 1u);
  EXPECT_EQ(to_string(rels[0], 2), "<mi, eq>");  // a met-by b on x: b = [-3, 0]
}

}  // namespace
}  // namespace araplus
