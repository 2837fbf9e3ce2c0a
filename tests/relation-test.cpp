// SPDX-License-Identifier: MIT
// Tests of the interval algebra: every non-empty set of atoms against an oracle
// built from concrete intervals (not from the library's table), and the bound
// slots against the format contract's table, written out here by hand.
#include "araplus/relation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace araplus {
namespace {

constexpr int kSets = 1 << kAtomCount;  // 8192; set 0 is the empty one

Atom atom_of(int i) { return static_cast<Atom>(i); }

// The atom that holds between concrete intervals [a1,a2] and [b1,b2], decided
// from endpoint comparisons only.
Atom classify(int a1, int a2, int b1, int b2) {
  if (a2 < b1) return Atom::b;
  if (a2 == b1) return Atom::m;
  if (a1 > b2) return Atom::bi;
  if (a1 == b2) return Atom::mi;
  if (a1 == b1 && a2 == b2) return Atom::eq;
  if (a1 == b1) return a2 < b2 ? Atom::s : Atom::si;
  if (a2 == b2) return a1 > b1 ? Atom::f : Atom::fi;
  if (a1 < b1) return a2 < b2 ? Atom::o : Atom::di;
  return a2 < b2 ? Atom::d : Atom::oi;
}

// Where x lies against [4,8]: 0 before, 1 at the start, 2 inside, 3 at the end, 4 after.
int place(int x) { return x < 4 ? 0 : x == 4 ? 1 : x < 8 ? 2 : x == 8 ? 3 : 4; }

// The places of each atom's endpoints, measured on concrete intervals.
struct Oracle {
  std::map<int, std::pair<int, int>> places;  // atom index -> (place of A-, place of A+)
  std::vector<std::uint16_t> convex;          // the lattice boxes, each once

  Oracle() {
    for (int a1 = 0; a1 <= 12; ++a1) {
      for (int a2 = a1 + 1; a2 <= 12; ++a2) {
        const int i = static_cast<int>(classify(a1, a2, 4, 8));
        const std::pair<int, int> p{place(a1), place(a2)};
        const auto [it, fresh] = places.emplace(i, p);
        EXPECT_TRUE(fresh || it->second == p) << "atom " << i << " at two places";
      }
    }
    EXPECT_EQ(places.size(), 13u);
    std::set<std::uint16_t> boxes;
    for (int p1 = 0; p1 <= 4; ++p1) {
      for (int p2 = p1; p2 <= 4; ++p2) {
        for (int q1 = 0; q1 <= 4; ++q1) {
          for (int q2 = q1; q2 <= 4; ++q2) {
            std::uint16_t bits = 0;
            for (const auto& [i, p] : places) {
              if (p.first >= p1 && p.first <= p2 && p.second >= q1 && p.second <= q2) {
                bits = static_cast<std::uint16_t>(bits | (1u << i));
              }
            }
            if (bits != 0) boxes.insert(bits);
          }
        }
      }
    }
    convex.assign(boxes.begin(), boxes.end());
  }
};

const Oracle& oracle() {
  static const Oracle o;
  return o;
}

bool subset(std::uint16_t x, std::uint16_t y) { return (x & ~y) == 0; }

TEST(Relation, ExactlyTheLatticeBoxesAreConvex) {
  const std::set<std::uint16_t> convex(oracle().convex.begin(), oracle().convex.end());
  ASSERT_EQ(convex.size(), 82u);
  int count = 0;
  for (int bits = 1; bits < kSets; ++bits) {
    const Relation r = Relation::from_bits(static_cast<std::uint16_t>(bits));
    const bool expected = convex.count(static_cast<std::uint16_t>(bits)) > 0;
    EXPECT_EQ(r.is_convex(), expected) << r.to_string();
    count += r.is_convex();
  }
  EXPECT_EQ(count, 82);
  EXPECT_FALSE(Relation::none().is_convex());
}

TEST(Relation, ClosureIsTheSmallestConvexSuperset) {
  for (int bits = 1; bits < kSets; ++bits) {
    const Relation r = Relation::from_bits(static_cast<std::uint16_t>(bits));
    const Relation c = r.convex_closure();
    EXPECT_TRUE(c.is_convex()) << r.to_string();
    EXPECT_TRUE(subset(r.bits(), c.bits())) << r.to_string();
    EXPECT_EQ(c.convex_closure(), c) << r.to_string();
    // Brute force: the smallest of the convex supersets, which must be unique.
    std::uint16_t best = 0;
    int best_size = 99;
    for (std::uint16_t k : oracle().convex) {
      if (!subset(r.bits(), k)) continue;
      const int size = Relation::from_bits(k).size();
      EXPECT_NE(size, best_size) << "two smallest convex supersets of " << r.to_string();
      if (size < best_size) best = k, best_size = size;
    }
    EXPECT_EQ(c.bits(), best) << r.to_string();
    for (std::uint16_t k : oracle().convex) {
      if (subset(r.bits(), k)) {
        EXPECT_TRUE(subset(best, k)) << r.to_string();
      }
    }
  }
  EXPECT_EQ(Relation::none().convex_closure(), Relation::none());
}

TEST(Relation, ClosureIsMonotone) {
  std::vector<std::uint16_t> closure(kSets);
  for (int bits = 1; bits < kSets; ++bits) {
    closure[bits] = Relation::from_bits(static_cast<std::uint16_t>(bits)).convex_closure().bits();
  }
  long pairs = 0, bad = 0;
  for (int t = 1; t < kSets; ++t) {
    for (int s = t; s > 0; s = (s - 1) & t) {  // every non-empty subset s of t
      ++pairs;
      bad += !subset(closure[s], closure[t]);
    }
  }
  EXPECT_EQ(pairs, 1586131);  // the sum over non-empty t of 2^|t| - 1: 3^13 - 2^13
  EXPECT_EQ(bad, 0);
}

TEST(Relation, KnownClosures) {
  const Relation bo = Relation(Atom::b) | Relation(Atom::o);
  EXPECT_FALSE(bo.is_convex());
  EXPECT_EQ(bo.convex_closure().to_string(), "{b,m,o}");
  EXPECT_EQ((Relation(Atom::b) | Relation(Atom::bi)).convex_closure(), Relation::all());
  EXPECT_EQ((Relation(Atom::m) | Relation(Atom::mi)).convex_closure().to_string(),
            "{m,o,fi,di,s,eq,si,d,f,oi,mi}");
  EXPECT_EQ((Relation(Atom::s) | Relation(Atom::f)).convex_closure().to_string(), "{s,eq,d,f}");
  EXPECT_TRUE((Relation(Atom::o) | Relation(Atom::s) | Relation(Atom::d)).is_convex());
  EXPECT_TRUE(Relation::all().is_convex());
  for (int i = 0; i < kAtomCount; ++i) EXPECT_TRUE(Relation(atom_of(i)).is_convex());
}

TEST(Relation, InverseSwapsTheIntervals) {
  // The inverse of each atom, measured by swapping concrete intervals.
  for (int a1 = 0; a1 <= 4; ++a1) {
    for (int a2 = a1 + 1; a2 <= 4; ++a2) {
      for (int b1 = 0; b1 <= 4; ++b1) {
        for (int b2 = b1 + 1; b2 <= 4; ++b2) {
          const Atom r = classify(a1, a2, b1, b2);
          EXPECT_EQ(info(r).inverse, classify(b1, b2, a1, a2));
          EXPECT_EQ(Relation(r).inverse(), Relation(classify(b1, b2, a1, a2)));
        }
      }
    }
  }
  for (int i = 0; i < kAtomCount; ++i) {
    EXPECT_EQ(static_cast<int>(info(atom_of(i)).inverse), 12 - i);
  }
}

TEST(Relation, InverseLaws) {
  for (int bits = 0; bits < kSets; ++bits) {
    const Relation r = Relation::from_bits(static_cast<std::uint16_t>(bits));
    EXPECT_EQ(r.inverse().inverse(), r);
    EXPECT_EQ(r.inverse().size(), r.size());
    EXPECT_EQ(r.inverse().convex_closure(), r.convex_closure().inverse());
    EXPECT_EQ(r.inverse().is_convex(), r.is_convex());
    std::uint16_t expected = 0;
    for (int i = 0; i < kAtomCount; ++i) {
      if (r.contains(atom_of(i))) {
        expected = static_cast<std::uint16_t>(expected |
                                              (1u << static_cast<int>(info(atom_of(i)).inverse)));
      }
    }
    EXPECT_EQ(r.inverse().bits(), expected);
  }
}

TEST(Relation, Names) {
  const std::vector<std::pair<std::string, std::string>> names{
      {"b", "before"},    {"m", "meets"},    {"o", "overlaps"},       {"fi", "finished-by"},
      {"di", "contains"}, {"s", "starts"},   {"eq", "equals"},        {"si", "started-by"},
      {"d", "during"},    {"f", "finishes"}, {"oi", "overlapped-by"}, {"mi", "met-by"},
      {"bi", "after"}};
  ASSERT_EQ(names.size(), 13u);
  for (int i = 0; i < kAtomCount; ++i) {
    const Atom a = atom_of(i);
    EXPECT_EQ(info(a).short_name, names[i].first);
    EXPECT_EQ(info(a).long_name, names[i].second);
    EXPECT_EQ(atom_named(names[i].first), a);
    EXPECT_EQ(atom_named(names[i].second), a);
    EXPECT_EQ(Relation(a).to_string(), names[i].first);
  }
  EXPECT_EQ(atom_named("a"), Atom::bi);
  EXPECT_EQ(atom_named(""), std::nullopt);
  EXPECT_EQ(atom_named("x"), std::nullopt);
  EXPECT_EQ(atom_named("bb"), std::nullopt);
  EXPECT_EQ(atom_named("before "), std::nullopt);
  EXPECT_EQ(atom_named("*"), std::nullopt);
}

TEST(Relation, ToString) {
  EXPECT_EQ(Relation(Atom::b).to_string(), "b");
  EXPECT_EQ((Relation(Atom::o) | Relation(Atom::b) | Relation(Atom::m)).to_string(), "{b,m,o}");
  EXPECT_EQ(Relation::all().to_string(), "*");
  EXPECT_EQ((Relation(Atom::bi) | Relation(Atom::eq)).to_string(), "{eq,bi}");
  EXPECT_EQ(Relation::from_bits(0x1ffe).to_string(), "{m,o,fi,di,s,eq,si,d,f,oi,mi,bi}");
  EXPECT_EQ(Relation::none().to_string(), "{}");
}

TEST(Relation, SetBasics) {
  EXPECT_EQ(Relation::all().bits(), 0x1fff);
  EXPECT_EQ(Relation::from_bits(0xffff), Relation::all());
  EXPECT_TRUE(Relation::all().is_universal());
  EXPECT_EQ(Relation::all().size(), 13);
  EXPECT_TRUE(Relation::none().empty());
  EXPECT_FALSE(Relation::none().is_atomic());
  for (int i = 0; i < kAtomCount; ++i) {
    const Relation r(atom_of(i));
    EXPECT_TRUE(r.is_atomic());
    EXPECT_EQ(r.atom(), atom_of(i));
    EXPECT_EQ(r.size(), 1);
    EXPECT_EQ(r.bits(), 1u << i);
  }
  const Relation bm = Relation(Atom::b) | Relation(Atom::m);
  EXPECT_FALSE(bm.is_atomic());
  EXPECT_EQ(bm & Relation(Atom::m), Relation(Atom::m));
  EXPECT_TRUE((bm & Relation(Atom::o)).empty());
}

// --- Bound slots, from the contract's table ---------------------------------

Endpoint endpoint(const std::string& name) {
  if (name == "A-") return Endpoint::a_start;
  if (name == "A+") return Endpoint::a_end;
  if (name == "B-") return Endpoint::b_start;
  if (name == "B+") return Endpoint::b_end;
  ADD_FAILURE() << "bad endpoint " << name;
  return Endpoint::a_start;
}

struct Row {
  std::string atom;
  std::vector<std::string> equalities;  // "A+ = B-"
  std::vector<std::string> slots;       // "B- - A+": the gap B- minus A+
};

// The contract's table, "Atomic relations and their bound slots", as written there.
const std::vector<Row> kContract{
    {"b", {}, {"B- - A+"}},
    {"bi", {}, {"A- - B+"}},
    {"m", {"A+ = B-"}, {}},
    {"mi", {"B+ = A-"}, {}},
    {"o", {}, {"B- - A-", "A+ - B-", "B+ - A+"}},
    {"oi", {}, {"A- - B-", "B+ - A-", "A+ - B+"}},
    {"s", {"A- = B-"}, {"B+ - A+"}},
    {"si", {"A- = B-"}, {"A+ - B+"}},
    {"d", {}, {"A- - B-", "B+ - A+"}},
    {"di", {}, {"B- - A-", "A+ - B+"}},
    {"f", {"A+ = B+"}, {"A- - B-"}},
    {"fi", {"A+ = B+"}, {"B- - A-"}},
    {"eq", {"A- = B-", "A+ = B+"}, {}},
};

TEST(Relation, BoundSlotsFollowTheContract) {
  ASSERT_EQ(kContract.size(), 13u);
  std::set<std::string> seen;
  for (const Row& row : kContract) {
    SCOPED_TRACE(row.atom);
    const auto a = atom_named(row.atom);
    ASSERT_TRUE(a);
    seen.insert(row.atom);
    const AtomInfo& in = info(*a);
    ASSERT_EQ(in.slot_count, row.slots.size());
    for (std::size_t k = 0; k < row.slots.size(); ++k) {
      const std::string& s = row.slots[k];  // "X - Y"
      EXPECT_EQ(in.slots[k].to, endpoint(s.substr(0, 2))) << s;
      EXPECT_EQ(in.slots[k].from, endpoint(s.substr(5, 2))) << s;
    }
    ASSERT_EQ(in.equal_count, row.equalities.size());
    for (std::size_t k = 0; k < row.equalities.size(); ++k) {
      const std::string& e = row.equalities[k];  // "X = Y", in either order
      const std::set<Endpoint> expected{endpoint(e.substr(0, 2)), endpoint(e.substr(5, 2))};
      const std::set<Endpoint> got{in.equal[k].from, in.equal[k].to};
      EXPECT_EQ(got, expected) << e;
    }
  }
  EXPECT_EQ(seen.size(), 13u);
}

TEST(Relation, LatticePlacesMatchConcreteIntervals) {
  for (const auto& [i, p] : oracle().places) {
    EXPECT_EQ(info(atom_of(i)).start_place, p.first) << info(atom_of(i)).short_name;
    EXPECT_EQ(info(atom_of(i)).end_place, p.second) << info(atom_of(i)).short_name;
  }
}

// A set's places are the least and greatest of its atoms' concrete places;
// the empty set's the empty box.
TEST(Relation, PlacesSpanTheAtomsPlaces) {
  for (int bits = 1; bits < kSets; ++bits) {
    int start_lo = 4, start_hi = 0, end_lo = 4, end_hi = 0;
    for (const auto& [i, p] : oracle().places) {
      if (((bits >> i) & 1) == 0) continue;
      start_lo = std::min(start_lo, p.first);
      start_hi = std::max(start_hi, p.first);
      end_lo = std::min(end_lo, p.second);
      end_hi = std::max(end_hi, p.second);
    }
    const Relation::Places got = Relation::from_bits(static_cast<std::uint16_t>(bits)).places();
    ASSERT_EQ((std::array<int, 4>{got.start_lo, got.start_hi, got.end_lo, got.end_hi}),
              (std::array<int, 4>{start_lo, start_hi, end_lo, end_hi}))
        << bits;
  }
  const Relation::Places none = Relation::none().places();
  EXPECT_EQ((std::array<int, 4>{none.start_lo, none.start_hi, none.end_lo, none.end_hi}),
            (std::array<int, 4>{4, 0, 4, 0}));
}

// The composition of atoms by brute force on concrete intervals: three
// intervals with endpoints on 0..5 (every order of six points, ties included),
// each triple classified from endpoint comparisons.
std::vector<std::vector<std::uint16_t>> brute_force_composition() {
  std::vector<std::vector<std::uint16_t>> out(13, std::vector<std::uint16_t>(13, 0));
  for (int a1 = 0; a1 <= 5; ++a1)
    for (int a2 = a1 + 1; a2 <= 5; ++a2)
      for (int b1 = 0; b1 <= 5; ++b1)
        for (int b2 = b1 + 1; b2 <= 5; ++b2)
          for (int c1 = 0; c1 <= 5; ++c1)
            for (int c2 = c1 + 1; c2 <= 5; ++c2) {
              const int ab = static_cast<int>(classify(a1, a2, b1, b2));
              const int bc = static_cast<int>(classify(b1, b2, c1, c2));
              const int ac = static_cast<int>(classify(a1, a2, c1, c2));
              out[ab][bc] = static_cast<std::uint16_t>(out[ab][bc] | (1u << ac));
            }
  return out;
}

TEST(Relation, CompositionOfAtomsMatchesConcreteIntervals) {
  const auto oracle = brute_force_composition();
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 13; ++j) {
      EXPECT_EQ(compose(atom_of(i), atom_of(j)).bits(), oracle[i][j])
          << to_string(atom_of(i)) << " ; " << to_string(atom_of(j));
    }
  }
}

TEST(Relation, CompositionKnownEntries) {
  // Allen (1983), Figure 4, a few entries written out by hand.
  EXPECT_EQ(compose(Atom::b, Atom::b), Relation(Atom::b));
  EXPECT_EQ(compose(Atom::b, Atom::bi), Relation::all());
  EXPECT_EQ(compose(Atom::d, Atom::d), Relation(Atom::d));
  EXPECT_EQ(compose(Atom::m, Atom::mi), Relation(Atom::eq) | Atom::f | Atom::fi);
  EXPECT_EQ(compose(Atom::o, Atom::o), Relation(Atom::b) | Atom::m | Atom::o);
  EXPECT_EQ(compose(Atom::m, Atom::m), Relation(Atom::b));
  EXPECT_EQ(compose(Atom::s, Atom::si), Relation(Atom::s) | Atom::eq | Atom::si);
  for (int i = 0; i < 13; ++i) {
    EXPECT_EQ(compose(atom_of(i), Atom::eq), Relation(atom_of(i)));
    EXPECT_EQ(compose(Atom::eq, atom_of(i)), Relation(atom_of(i)));
  }
}

TEST(Relation, CompositionOfSetsIsTheUnionOverTheirAtoms) {
  const auto oracle = brute_force_composition();
  // Every pair of sets would be 2^26; a fixed stride through them covers every
  // set as either operand.
  for (int r = 0; r < kSets; r += 7) {
    for (int s = 0; s < kSets; s += 61) {
      std::uint16_t expected = 0;
      for (int i = 0; i < 13; ++i)
        for (int j = 0; j < 13; ++j)
          if ((r >> i & 1) && (s >> j & 1))
            expected = static_cast<std::uint16_t>(expected | oracle[i][j]);
      const Relation x = Relation::from_bits(static_cast<std::uint16_t>(r));
      const Relation y = Relation::from_bits(static_cast<std::uint16_t>(s));
      ASSERT_EQ(compose(x, y).bits(), expected) << x.to_string() << " ; " << y.to_string();
      // (r ; s)^-1 = s^-1 ; r^-1.
      ASSERT_EQ(compose(x, y).inverse(), compose(y.inverse(), x.inverse()));
    }
  }
  EXPECT_TRUE(compose(Relation::none(), Relation::all()).empty());
  EXPECT_TRUE(compose(Relation::all(), Relation::none()).empty());
}

}  // namespace
}  // namespace araplus
