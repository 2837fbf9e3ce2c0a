// SPDX-License-Identifier: MIT
// The `.ara` reader against the format contract (docs/ara-format.md): every
// statement to the right Constraint values, every constraint's source location,
// and every error as `FILE:LINE:COLUMN: error: MESSAGE`, compared verbatim.
#include "araplus/reader.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "units.h"

using namespace araplus;

namespace {

using test::M;

constexpr Fixed U = Fixed(1);  // one unit

Range closed(std::int64_t l, std::int64_t u) { return Range::closed(l * U, u * U); }
Range from(Limit lo, Limit hi) { return Range{lo, hi}; }
Limit cl(std::int64_t v) { return Limit::closed(v * U); }
Limit op(std::int64_t v) { return Limit::opened(v * U); }
const Limit kInf = Limit::unbounded();

Problem read(const std::string& text) { return read_problem(text, "t.ara"); }

// The diagnostics of a text that must not read, one string each.
std::vector<std::string> errors(const std::string& text) {
  try {
    read_problem(text, "t.ara");
  } catch (const ParseError& e) {
    std::vector<std::string> out;
    for (const Diagnostic& d : e.diagnostics()) out.push_back(d.to_string());
    EXPECT_EQ(std::string(e.what()), out.empty() ? "" : out.front());
    return out;
  }
  ADD_FAILURE() << "read without error: " << text;
  return {};
}

// The single error of a one-line text.
std::string error(const std::string& text) {
  auto e = errors(text);
  EXPECT_EQ(e.size(), 1u) << text;
  return e.empty() ? "" : e.front();
}

const BoxRelation& box(const Problem& p, std::size_t i) {
  return std::get<BoxRelation>(p.constraints.at(i).what);
}

// The relation on `axis` of the only constraint of `text`.
AxisRelation axis_of(const std::string& text, int axis = 0) {
  const Problem p = read(text);
  EXPECT_EQ(p.constraints.size(), 1u);
  return box(p, 0).axes[axis];
}

void expect_unbounded(const AxisRelation& ar, Relation r) {
  EXPECT_EQ(ar.relation, r);
  EXPECT_FALSE(ar.bounded);
}

void expect_bounded(const AxisRelation& ar, Atom a, std::vector<Range> slots) {
  EXPECT_EQ(ar.relation, Relation(a));
  EXPECT_TRUE(ar.bounded);
  for (std::size_t k = 0; k < slots.size(); ++k) EXPECT_EQ(ar.slots[k], slots[k]) << "slot " << k;
}

Relation set(std::initializer_list<Atom> atoms) {
  Relation r;
  for (Atom a : atoms) r = r | Relation(a);
  return r;
}

}  // namespace

// --- Relations ---------------------------------------------------------------

TEST(Reader, EveryAtomByShortAndLongName) {
  struct Name {
    const char* short_name;
    const char* long_name;
    Atom atom;
  };
  const Name names[] = {
      {"b", "before", Atom::b},   {"bi", "after", Atom::bi},
      {"m", "meets", Atom::m},    {"mi", "met-by", Atom::mi},
      {"o", "overlaps", Atom::o}, {"oi", "overlapped-by", Atom::oi},
      {"s", "starts", Atom::s},   {"si", "started-by", Atom::si},
      {"d", "during", Atom::d},   {"di", "contains", Atom::di},
      {"f", "finishes", Atom::f}, {"fi", "finished-by", Atom::fi},
      {"eq", "equals", Atom::eq},
  };
  for (const Name& n : names) {
    SCOPED_TRACE(n.short_name);
    const std::string s = n.short_name, l = n.long_name;
    const Problem p = read("A <" + s + ", " + l + "> B\n");
    ASSERT_EQ(p.constraints.size(), 1u);
    expect_unbounded(box(p, 0).axes[0], n.atom);
    expect_unbounded(box(p, 0).axes[1], n.atom);
  }
  expect_unbounded(axis_of("A <a, *> B"), Atom::bi);
  expect_unbounded(axis_of("A <a, *> B", 1), Relation::all());
}

TEST(Reader, BoxRelationNamesItsObjectsInOrder) {
  const Problem p = read("Fork <b, d> Cup\nCup <eq, eq> fork\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"Fork", "Cup", "fork"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{false, false, false}));
  ASSERT_EQ(p.constraints.size(), 2u);
  EXPECT_EQ(box(p, 0).a.index(), 0u);
  EXPECT_EQ(box(p, 0).b.index(), 1u);
  EXPECT_EQ(box(p, 1).a.index(), 1u);
  EXPECT_EQ(box(p, 1).b.index(), 2u);  // names are case-sensitive
}

// Thousands of names, met first in a shuffled order and again later: each
// is one object, numbered where it was first met.
TEST(Reader, ManyNamesEachOneObject) {
  constexpr std::size_t kCount = 5000;
  std::vector<std::size_t> first(kCount);
  for (std::size_t i = 0; i < kCount; ++i) first[i] = (i * 7919) % kCount;  // a permutation
  std::string text;
  for (std::size_t k = 0; k + 1 < kCount; k += 2) {
    text += "n" + std::to_string(first[k]) + " <b, b> n" + std::to_string(first[k + 1]) + "\n";
  }
  for (std::size_t k = 0; k < kCount; ++k) {
    text += "n" + std::to_string(first[k]) + " <m, m> N" + std::to_string(first[k]) + "\n";
  }
  const Problem p = read(text);
  ASSERT_EQ(p.names.size(), 2 * kCount);
  for (std::size_t k = 0; k < kCount; ++k) {
    EXPECT_EQ(p.names[k], "n" + std::to_string(first[k]));
    const BoxRelation& again = box(p, kCount / 2 + k);
    ASSERT_EQ(again.a.index(), k);
    ASSERT_EQ(again.b.index(), kCount + k);
    ASSERT_EQ(p.names[kCount + k], "N" + std::to_string(first[k]));
  }
}

TEST(Reader, UniversalAndConvexSets) {
  expect_unbounded(axis_of("A <*, b> B"), Relation::all());
  expect_unbounded(axis_of("A <{b,m,o}, b> B"), set({Atom::b, Atom::m, Atom::o}));
  expect_unbounded(axis_of("A <{ o , b,m }, b> B"), set({Atom::b, Atom::m, Atom::o}));
  expect_unbounded(axis_of("A <{b,b,m}, b> B"), set({Atom::b, Atom::m}));
  expect_unbounded(axis_of("A <{before,meets}, b> B"), set({Atom::b, Atom::m}));
  expect_unbounded(axis_of("A <{d}, b> B"), Atom::d);
  expect_unbounded(axis_of("A <b, {s,eq,si}> B", 1), set({Atom::s, Atom::eq, Atom::si}));
}

TEST(Reader, BoundsFillTheSlotsInOrder) {
  expect_bounded(axis_of("A <b[10,15], b> B"), Atom::b, {closed(10, 15)});
  expect_bounded(axis_of("A <bi[0,5], b> B"), Atom::bi, {closed(0, 5)});
  expect_bounded(axis_of("A <o[1,2][3,4][5,6], b> B"), Atom::o,
                 {closed(1, 2), closed(3, 4), closed(5, 6)});
  expect_bounded(axis_of("A <b, d[5,inf)[5,20]> B", 1), Atom::d,
                 {from(cl(5), kInf), closed(5, 20)});
  expect_bounded(axis_of("A <after[1,2], b> B"), Atom::bi, {closed(1, 2)});
  // Without bounds every slot is the default: the relation is unbounded.
  expect_unbounded(axis_of("A <o, b> B"), Atom::o);
}

TEST(Reader, BracketsAndInfinities) {
  auto slot = [](const std::string& r) { return axis_of("A <b" + r + ", *> B").slots[0]; };
  EXPECT_EQ(slot("[1,2]"), from(cl(1), cl(2)));
  EXPECT_EQ(slot("(1,2)"), from(op(1), op(2)));
  EXPECT_EQ(slot("[1,2)"), from(cl(1), op(2)));
  EXPECT_EQ(slot("(1,2]"), from(op(1), cl(2)));
  EXPECT_EQ(slot("[3,3]"), from(cl(3), cl(3)));
  // Infinities are open whatever the bracket.
  for (const char* r :
       {"[5,inf)", "[5,inf]", "[5,+inf)", "[5,+inf]", "[5,\u221e)", "[5,+\u221e]"}) {
    EXPECT_EQ(slot(r), from(cl(5), kInf)) << r;
  }
  for (const char* r : {"(-inf,5]", "[-inf,5]", "[-\u221e,5]"})
    EXPECT_EQ(slot(r), from(kInf, cl(5))) << r;
  EXPECT_EQ(slot("[-inf,inf]"), Range::all());
  EXPECT_EQ(slot("(-inf,+inf)"), Range::all());
}

// The UTF-8 infinity inside a word reads as "inf" there, wherever it falls: in
// a number (then quoted so), twice in one word, in a name.
TEST(Reader, AnInfinityInsideAWordIsSpelledOut) {
  EXPECT_EQ(error("A <b[1\u221e\u221e,2], *> C"),
            "t.ara:1:6: error: expected a number, found '1infinf'");
  EXPECT_EQ(error("A <b[5,+\u221ex), *> C"), "t.ara:1:8: error: expected a number, found '+infx'");
  const Problem p = read("A\u221eB <b, *> C\u221e\nAinfB <m, *> Cinf\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"AinfB", "Cinf"}));
  EXPECT_EQ(p.constraints.size(), 2u);
}

TEST(Reader, NumbersAreExactDecimals) {
  auto lo = [](const std::string& n) { return axis_of("A <b[" + n + ",2000], *> B").slots[0].lo; };
  EXPECT_EQ(lo("-2"), Limit::closed(-2 * U));
  EXPECT_EQ(lo("+3"), Limit::closed(3 * U));
  EXPECT_EQ(lo("0.25"), Limit::closed(M(250'000)));
  EXPECT_EQ(lo("1e-3"), Limit::closed(M(1'000)));
  EXPECT_EQ(lo("1E2"), Limit::closed(100 * U));
  EXPECT_EQ(lo("1.5e1"), Limit::closed(15 * U));
  EXPECT_EQ(lo("0.000001"), Limit::closed(M(1)));
  EXPECT_EQ(lo("2.500000000"), Limit::closed(M(2'500'000)));  // trailing zeros are not decimals
  EXPECT_EQ(lo("-0.1"), Limit::closed(M(-100'000)));
  EXPECT_EQ(lo("0"), Limit::closed(M(0)));
  EXPECT_EQ(lo("1e-0"), Limit::closed(U));
  auto hi = [](const std::string& n) { return axis_of("A <b[0," + n + "], *> B").slots[0].hi; };
  EXPECT_EQ(hi("1000000000"), Limit::closed(1'000'000'000 * U));
  EXPECT_EQ(hi("1e9"), Limit::closed(kMaxMagnitude));
}

TEST(Reader, SetOfAtomsIsAProductOfConvexRelations) {
  // The paper's notation: {<b,o>, <m,o>} = <{b,m}, o>.
  auto p = read("A {<b,o>, <m,o>} B");
  ASSERT_EQ(p.constraints.size(), 1u);
  expect_unbounded(box(p, 0).axes[0], set({Atom::b, Atom::m}));
  expect_unbounded(box(p, 0).axes[1], Atom::o);
  p = read("A {<b,o>,<m,s>,<m,o>,<b,s>} B");
  expect_unbounded(box(p, 0).axes[0], set({Atom::b, Atom::m}));
  expect_unbounded(box(p, 0).axes[1], set({Atom::o, Atom::s}));
  p = read("A {<b,o>, <b,o>} B");  // a repeated atom is the same atom
  expect_unbounded(box(p, 0).axes[0], Atom::b);
  expect_unbounded(box(p, 0).axes[1], Atom::o);
  p = read("A {<before,overlaps>} B");
  expect_unbounded(box(p, 0).axes[0], Atom::b);
  expect_unbounded(box(p, 0).axes[1], Atom::o);
  p = read("dimensions 3\nA {<b,o,eq>, <m,o,eq>} B");
  expect_unbounded(box(p, 0).axes[0], set({Atom::b, Atom::m}));
  expect_unbounded(box(p, 0).axes[1], Atom::o);
  expect_unbounded(box(p, 0).axes[2], Atom::eq);
  p = read("dimensions 1\nA {b, m} B\nA {<o>, <s>} B");
  expect_unbounded(box(p, 0).axes[0], set({Atom::b, Atom::m}));
  expect_unbounded(box(p, 1).axes[0], set({Atom::o, Atom::s}));
}

// --- Size, At, fixed ---------------------------------------------------------

TEST(Reader, SizeAndAtIn2D) {
  const Problem p = read("Fork Size[4,8][18,24]\nfork At[31,31][11,11][37,37][30,30]\n");
  ASSERT_EQ(p.constraints.size(), 2u);
  const auto& size = std::get<SizeConstraint>(p.constraints[0].what);
  EXPECT_EQ(size.object.index(), 0u);
  EXPECT_EQ(size.length[0], closed(4, 8));
  EXPECT_EQ(size.length[1], closed(18, 24));
  const auto& at = std::get<AtConstraint>(p.constraints[1].what);
  EXPECT_EQ(at.object.index(), 1u);
  EXPECT_EQ(at.start[0], closed(31, 31));  // lower-left corner (x-, y-)
  EXPECT_EQ(at.start[1], closed(11, 11));
  EXPECT_EQ(at.end[0], closed(37, 37));  // upper-right corner (x+, y+)
  EXPECT_EQ(at.end[1], closed(30, 30));
}

TEST(Reader, SizeAndAtWithOpenAndInfiniteEnds) {
  const Problem p = read("A Size(0,inf)[1,2)\nA At[-inf,3](1,2][0,inf][5,6]\n");
  const auto& size = std::get<SizeConstraint>(p.constraints[0].what);
  EXPECT_EQ(size.length[0], Range::positive());
  EXPECT_EQ(size.length[1], from(cl(1), op(2)));
  const auto& at = std::get<AtConstraint>(p.constraints[1].what);
  EXPECT_EQ(at.start[0], from(kInf, cl(3)));
  EXPECT_EQ(at.start[1], from(op(1), cl(2)));
  EXPECT_EQ(at.end[0], from(cl(0), kInf));
  EXPECT_EQ(at.end[1], closed(5, 6));
}

TEST(Reader, Dimensions1And3) {
  Problem p = read("dimensions 1\nA <b[1,2]> B\nA Size[3,4]\nA At[1,2][5,6]\n");
  EXPECT_EQ(p.dimensions, 1);
  ASSERT_EQ(p.constraints.size(), 3u);
  expect_bounded(box(p, 0).axes[0], Atom::b, {closed(1, 2)});
  EXPECT_EQ(std::get<SizeConstraint>(p.constraints[1].what).length[0], closed(3, 4));
  EXPECT_EQ(std::get<AtConstraint>(p.constraints[2].what).start[0], closed(1, 2));
  EXPECT_EQ(std::get<AtConstraint>(p.constraints[2].what).end[0], closed(5, 6));

  p = read(
      "# a cuboid\n\ndimensions 3\nA <b, m, d[1,2][3,4]> B\nA Size[1,2][3,4][5,6]\n"
      "A At[1,1][2,2][3,3][4,4][5,5][6,6]\n");
  EXPECT_EQ(p.dimensions, 3);
  ASSERT_EQ(p.constraints.size(), 3u);
  expect_unbounded(box(p, 0).axes[0], Atom::b);
  expect_unbounded(box(p, 0).axes[1], Atom::m);
  expect_bounded(box(p, 0).axes[2], Atom::d, {closed(1, 2), closed(3, 4)});
  const auto& size = std::get<SizeConstraint>(p.constraints[1].what);
  EXPECT_EQ(size.length[0], closed(1, 2));
  EXPECT_EQ(size.length[1], closed(3, 4));
  EXPECT_EQ(size.length[2], closed(5, 6));
  const auto& at = std::get<AtConstraint>(p.constraints[2].what);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(at.start[a], closed(a + 1, a + 1)) << a;  // [x1][y1][z1], lower corner first
    EXPECT_EQ(at.end[a], closed(a + 4, a + 4)) << a;
  }
  EXPECT_EQ(read("dimensions 2\nA <b, b> B").dimensions, 2);
  EXPECT_EQ(read("A <b, b> B").dimensions, 2);
}

TEST(Reader, FixedMarksTheObjectAndIsNoConstraint) {
  const Problem p = read("table2 At[0,0][0,0][100,100][100,100]\ntable2 fixed\nshelf fixed\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"table2", "shelf"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{true, true}));
  EXPECT_EQ(p.constraints.size(), 1u);
}

// --- Layout ------------------------------------------------------------------

TEST(Reader, CommentsBlankLinesAndWhitespace) {
  const Problem p = read(
      "# a comment\n"
      "\n"
      "   \t  \n"
      "  A\t<b ,  m>B   # trailing comment <x, y> with junk \xff\n"
      "A Size[1,2][3,4]#no space\r\n"
      "#\n"
      "B<eq,eq>C");  // no final newline
  EXPECT_EQ(p.names, (std::vector<std::string>{"A", "B", "C"}));
  ASSERT_EQ(p.constraints.size(), 3u);
  expect_unbounded(box(p, 0).axes[0], Atom::b);
  expect_unbounded(box(p, 0).axes[1], Atom::m);
  EXPECT_TRUE(read("").constraints.empty());
  EXPECT_TRUE(read("\n\n# only comments\n").names.empty());
  EXPECT_EQ(read("\xef\xbb\xbf"
                 "A <b, b> B\n")
                .constraints.size(),
            1u);  // a byte order mark
}

TEST(Reader, TextCopiedFromThePapersPdf) {
  const Problem p = read(
      "Fork \u27e8d[5,+\u221e)[5,+\u221e), d[5,20][5,+\u221e)\u27e9 Table\n"
      "fork \u2329eq, eq\u232a Fork\n");
  ASSERT_EQ(p.constraints.size(), 2u);
  expect_bounded(box(p, 0).axes[0], Atom::d, {from(cl(5), kInf), from(cl(5), kInf)});
  expect_bounded(box(p, 0).axes[1], Atom::d, {closed(5, 20), from(cl(5), kInf)});
  expect_unbounded(box(p, 1).axes[0], Atom::eq);
  // A column counts characters, so a ⟨ is one column.
  EXPECT_EQ(error("A \u27e8b, x\u27e9 B"),
            "t.ara:1:7: error: unknown relation 'x'; expected one of b, bi, "
            "m, mi, o, oi, s, si, d, di, f, fi, eq, a set {...} or *");
}

TEST(Reader, NamesAndLongNames) {
  const std::string long_name(5000, 'n');
  const Problem p = read("table-2 <b, b> cup_1.a\n_x Size[1,2][1,2]\n" + long_name + " fixed\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"table-2", "cup_1.a", "_x", long_name}));
  // Objects may be called like keywords.
  EXPECT_EQ(read("Size Size[1,2][1,2]\nfixed fixed\nAt <b, b> dimensions").names,
            (std::vector<std::string>{"Size", "fixed", "At", "dimensions"}));
}

TEST(Reader, EveryConstraintKnowsWhereItWasWritten) {
  const Problem p = read_problem(
      "# header\n"
      "Fork  <b[10,15], di> Cup   # forks left of cups\n"
      "\n"
      "  Cup   Size[4,7][4,7]\n"
      "\tfork At[31,31][11,11][37,37][30,30]\n"
      "table2 fixed\n",
      "scene.ara");
  ASSERT_EQ(p.constraints.size(), 3u);
  struct Want {
    int line, column;
    const char* text;
  };
  const Want want[] = {{2, 1, "Fork  <b[10,15], di> Cup"},
                       {4, 3, "Cup   Size[4,7][4,7]"},
                       {5, 2, "fork At[31,31][11,11][37,37][30,30]"}};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(p.constraints[i].source.has_value());
    const SourceLocation& s = *p.constraints[i].source;
    EXPECT_EQ(s.file, "scene.ara");
    EXPECT_EQ(s.line, want[i].line);
    EXPECT_EQ(s.column, want[i].column);
    EXPECT_EQ(s.text, want[i].text);
  }
  EXPECT_EQ(read_problem("A <b, b> B").constraints[0].source->file, "<input>");
}

// --- Errors ------------------------------------------------------------------

TEST(ReaderErrors, UnknownRelation) {
  const std::string list =
      "expected one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq, a set {...} or *";
  EXPECT_EQ(error("A <x, b> B"), "t.ara:1:4: error: unknown relation 'x'; " + list);
  EXPECT_EQ(error("A <b, B> B"), "t.ara:1:7: error: unknown relation 'B'; " + list);
  EXPECT_EQ(error("A <b, {b,q}> B"), "t.ara:1:10: error: unknown relation 'q'; " + list);
  EXPECT_EQ(error("A <b, 5> B"), "t.ara:1:7: error: unknown relation '5'; " + list);
  EXPECT_EQ(
      error("A <, b> B"),
      "t.ara:1:4: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, "
      "eq), found ','");
  EXPECT_EQ(
      error("A <b, {}> B"),
      "t.ara:1:8: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, "
      "eq), found '}'");
  EXPECT_EQ(
      error("A foo B"),
      "t.ara:1:3: error: expected a relation <...>, Size, At or fixed after 'A', found 'foo'");
}

TEST(ReaderErrors, WrongSlotCount) {
  EXPECT_EQ(error("A <b[1,2][3,4], b> B"), "t.ara:1:5: error: relation b takes 1 bound, found 2");
  EXPECT_EQ(error("A <m[1,2], b> B"), "t.ara:1:5: error: relation m takes no bounds, found 1");
  EXPECT_EQ(error("A <eq[1,2][3,4], b> B"),
            "t.ara:1:6: error: relation eq takes no bounds, found 2");
  EXPECT_EQ(error("A <o[1,2], b> B"), "t.ara:1:5: error: relation o takes 3 bounds, found 1");
  EXPECT_EQ(error("A <b, d[1,2][3,4][5,6]> B"),
            "t.ara:1:8: error: relation d takes 2 bounds, found 3");
  EXPECT_EQ(error("A <during[1,2], b> B"),
            "t.ara:1:10: error: relation during takes 2 bounds, found 1");
}

TEST(ReaderErrors, BoundsOnADisjunction) {
  EXPECT_EQ(
      error("A <{b,m}[1,2], b> B"),
      "t.ara:1:9: error: bounds on the disjunction {b,m} are not allowed; bounds go on a single "
      "atomic relation");
  EXPECT_EQ(error("A <b, {o,s,d}(0,inf)(0,inf)> B"),
            "t.ara:1:14: error: bounds on the disjunction {o,s,d} are not allowed; bounds go on a "
            "single atomic relation");
  EXPECT_EQ(error("A <*[1,2], b> B"),
            "t.ara:1:5: error: bounds on the universal relation * are not allowed; bounds go on a "
            "single atomic relation");
  EXPECT_EQ(error("A <{b}[1,2], b> B"),
            "t.ara:1:7: error: bounds on the set {b} are not allowed; write b[...] without braces");
  EXPECT_EQ(
      error("A <{b[2,inf), bi[2,inf)}[1,2], *> B"),
      "t.ara:1:25: error: bounds on the disjunction {b,bi} are not allowed; bounds go on a single "
      "atomic relation");
}

// A set that is not convex, holds bounded atoms or is no product is the
// disjunction of convex relations (docs/ara-format.md, "Disjunctions").
std::string disjuncts_of(const std::string& text) {
  const Problem p = read(text);
  EXPECT_TRUE(p.constraints.empty()) << text;
  if (p.disjunctions.size() != 1) return "not one disjunction";
  std::string out;
  for (const Disjunct& d : p.disjunctions[0].disjuncts) {
    out += out.empty() ? "<" : " | <";
    for (int a = 0; a < p.dimensions; ++a) {
      out += a ? ", " : "";
      out += d[a].relation.to_string();
      if (d[a].bounded) {
        for (int k = 0; k < info(d[a].relation.atom()).slot_count; ++k)
          out += d[a].slots[k].to_string();
      }
    }
    out += ">";
  }
  return out;
}

TEST(ReaderDisjunctions, NonConvexSetIsItsFewestConvexCover) {
  EXPECT_EQ(disjuncts_of("A <{b,o}, b> B"), "<b, b> | <o, b>");
  EXPECT_EQ(disjuncts_of("A <b, {b,bi}> B"), "<b, b> | <b, bi>");
  EXPECT_EQ(disjuncts_of("A <{b,bi}, {b,bi}> B"), "<b, b> | <b, bi> | <bi, b> | <bi, bi>");
  // Not equal: fi, s, si and f are pairwise in no convex relation without eq,
  // so four are the fewest.
  EXPECT_EQ(disjuncts_of("dimensions 1\nA <{b,m,o,fi,di,s,si,d,f,oi,mi,bi}> B"),
            "<{b,m,o,fi,di}> | <{b,m,o,s,d}> | <{di,si,oi,mi,bi}> | <{d,f,oi,mi,bi}>");
  EXPECT_EQ(disjuncts_of("dimensions 1\nA <{b,m,mi,bi}> B"), "<{b,m}> | <{mi,bi}>");
  EXPECT_EQ(disjuncts_of("dimensions 1\nA {b, o} B"), "<b> | <o>");
  // A convex set is one relation, as before: no search.
  const Problem convex = read("A <{b,m,o}, *> B");
  EXPECT_EQ(convex.constraints.size(), 1u);
  EXPECT_TRUE(convex.disjunctions.empty());
}

TEST(ReaderDisjunctions, BoundsOnTheAtomsOfASet) {
  EXPECT_EQ(disjuncts_of("A <{b[2,inf), bi[2,inf)}, *> B"), "<b[2,inf), *> | <bi[2,inf), *>");
  EXPECT_EQ(disjuncts_of("dimensions 1\nA <{b[5,inf), m}> B"), "<m> | <b[5,inf)>");
  EXPECT_EQ(disjuncts_of("dimensions 1\nA {b[1,2], b[7,9]} B"), "<b[1,2]> | <b[7,9]>");
  // One bounded atom in braces is that atom.
  const Problem one = read("A <{b[1,2]}, *> B");
  ASSERT_EQ(one.constraints.size(), 1u);
  EXPECT_TRUE(std::get<BoxRelation>(one.constraints[0].what).axes[0].bounded);
}

TEST(ReaderDisjunctions, SetsOfBoxAtoms) {
  EXPECT_EQ(disjuncts_of("A {<b,*>, <bi,*>, <*,b>, <*,bi>} B"),
            "<b, *> | <bi, *> | <*, b> | <*, bi>");
  EXPECT_EQ(disjuncts_of("A {<b[2,inf),*>, <*,b[3,inf)>} B"), "<b[2,inf), *> | <*, b[3,inf)>");
  // A product of sets that are not convex on an axis.
  EXPECT_EQ(disjuncts_of("A {<b,o>, <o,o>} B"), "<b, o> | <o, o>");
  // No product: the elements, merged where they differ on one axis and their
  // union there is convex.
  EXPECT_EQ(disjuncts_of("A {<b,o>, <m,d>} B"), "<b, o> | <m, d>");
  EXPECT_EQ(disjuncts_of("A {<b,o>, <m,o>, <bi,d>} B"), "<{b,m}, o> | <bi, d>");
  EXPECT_EQ(disjuncts_of("A {<b,*>, <b,o>, <bi,b>} B"), "<b, *> | <bi, b>");
  // A product of convex relations is one relation, as before.
  const Problem convex = read("A {<b,o>, <m,o>} B");
  ASSERT_EQ(convex.constraints.size(), 1u);
  EXPECT_EQ(std::get<BoxRelation>(convex.constraints[0].what).axes[0].relation,
            Relation(Atom::b) | Relation(Atom::m));
}

TEST(ReaderDisjunctions, Apart) {
  EXPECT_EQ(disjuncts_of("A apart B"), "<{b,m}, *> | <{mi,bi}, *> | <*, {b,m}> | <*, {mi,bi}>");
  EXPECT_EQ(disjuncts_of("A apart[2] B"),
            "<b[2,inf), *> | <bi[2,inf), *> | <*, b[2,inf)> | <*, bi[2,inf)>");
  EXPECT_EQ(disjuncts_of("dimensions 1\nA apart[0.5] B"), "<b[0.5,inf)> | <bi[0.5,inf)>");
  EXPECT_EQ(disjuncts_of("dimensions 3\nA apart B"),
            "<{b,m}, *, *> | <{mi,bi}, *, *> | <*, {b,m}, *> | <*, {mi,bi}, *> | <*, *, {b,m}> | "
            "<*, *, {mi,bi}>");
  const Problem p = read("A apart B\n");
  ASSERT_TRUE(p.disjunctions[0].source);
  EXPECT_EQ(p.disjunctions[0].source->line, 1);
  EXPECT_EQ(p.disjunctions[0].source->text, "A apart B");
}

TEST(ReaderErrors, MalformedDisjunctions) {
  EXPECT_EQ(error("A apart[-1] B"),
            "t.ara:1:9: error: the gap of apart must be a number, at least 0, found '-1'");
  EXPECT_EQ(error("A apart[inf] B"),
            "t.ara:1:9: error: the gap of apart must be a number, at least 0, found 'inf'");
  EXPECT_EQ(error("A apart(1) B"),
            "t.ara:1:8: error: expected '[' to give the gap of apart, found '('");
  EXPECT_EQ(error("A apart[1,2] B"),
            "t.ara:1:10: error: expected ']' after the gap of apart, found ','");
  EXPECT_EQ(error("A apart B C"), "t.ara:1:11: error: expected end of line, found 'C'");
  EXPECT_EQ(error("A apart"),
            "t.ara:1:8: error: expected an object name after the relation, found end of line");
  EXPECT_EQ(error("A <{b[1,2], x}, *> B"),
            "t.ara:1:13: error: unknown relation 'x'; expected one of b, bi, m, mi, o, oi, s, si, "
            "d, di, f, fi, eq, a set {...} or *");
  EXPECT_EQ(error("A <{b[1,2][3,4], bi}, *> B"),
            "t.ara:1:6: error: relation b takes 1 bound, found 2");
  EXPECT_EQ(error("A {<b>, <bi,*>} B"),
            "t.ara:1:4: error: expected 2 axis relations (the network has 2 dimensions), found 1");
  std::string many = "A <{";
  for (int k = 0; k < 4097; ++k) many += k ? ",b[1,2]" : "b[1,2]";
  EXPECT_EQ(
      error(many + "}, *> B"),
      "t.ara:1:4: error: the relation has more than 4096 disjuncts, the limit of a constraint");
  std::string product = "A <{";
  for (int k = 0; k < 65; ++k) product += k ? ",b[1,2]" : "b[1,2]";
  product += "}, {";
  for (int k = 0; k < 65; ++k) product += k ? ",bi[1,2]" : "bi[1,2]";
  product += "}> B";
  EXPECT_EQ(
      error(product),
      "t.ara:1:3: error: the relation has more than 4096 disjuncts, the limit of a constraint");
}

TEST(ReaderErrors, LowerAboveUpperAndEmptyRanges) {
  EXPECT_EQ(error("A <b[15,10], b> B"), "t.ara:1:6: error: lower bound 15 is above upper bound 10");
  EXPECT_EQ(error("A Size[1,2][3,-4]"), "t.ara:1:13: error: lower bound 3 is above upper bound -4");
  EXPECT_EQ(error("A <b[inf,5], b> B"), "t.ara:1:6: error: lower bound inf is above upper bound 5");
  EXPECT_EQ(error("A <b[+inf,inf], b> B"),
            "t.ara:1:6: error: lower bound +inf is above upper bound inf");
  EXPECT_EQ(error("A <b[1,-inf], b> B"),
            "t.ara:1:6: error: lower bound 1 is above upper bound -inf");
  EXPECT_EQ(error("A <b[0.5,0.25], b> B"),
            "t.ara:1:6: error: lower bound 0.5 is above upper bound 0.25");
  EXPECT_EQ(error("A <b(5,5), b> B"), "t.ara:1:5: error: range (5,5) is empty");
  EXPECT_EQ(error("A <b[5,5), b> B"), "t.ara:1:5: error: range [5,5) is empty");
  EXPECT_EQ(error("A <b(5,5], b> B"), "t.ara:1:5: error: range (5,5] is empty");
}

TEST(ReaderErrors, BadNumbers) {
  EXPECT_EQ(error("A <b[nan,10], b> B"),
            "t.ara:1:6: error: expected a number, found 'nan': NaN is not a bound");
  EXPECT_EQ(error("A <b[0,NaN], b> B"),
            "t.ara:1:8: error: expected a number, found 'NaN': NaN is not a bound");
  EXPECT_EQ(error("A <b[-nan,1], b> B"),
            "t.ara:1:6: error: expected a number, found '-nan': NaN is not a bound");
  const std::string big = " is out of range: numbers are at most 1e9 in magnitude";
  EXPECT_EQ(error("A <b[1e400,1e401], b> B"), "t.ara:1:6: error: 1e400" + big);
  EXPECT_EQ(error("A <b[0,1000000001], b> B"), "t.ara:1:8: error: 1000000001" + big);
  EXPECT_EQ(error("A <b[0,1e10], b> B"), "t.ara:1:8: error: 1e10" + big);
  EXPECT_EQ(error("A <b[-1e9999999999999999999,0], b> B"),
            "t.ara:1:6: error: -1e9999999999999999999" + big);
  EXPECT_EQ(error("A <b[0,1.5e9], b> B"), "t.ara:1:8: error: 1.5e9" + big);
  EXPECT_EQ(error("A <b[0,1000000000.1], b> B"), "t.ara:1:8: error: 1000000000.1" + big);
  EXPECT_EQ(error("A <b[0,1.0000000001e3], b> B"),
            "t.ara:1:8: error: 1.0000000001e3 has more than 6 decimal places, the resolution of "
            "coordinates");
  const std::string fine = " has more than 6 decimal places, the resolution of coordinates";
  EXPECT_EQ(error("A <b[0.0000001,1], b> B"), "t.ara:1:6: error: 0.0000001" + fine);
  EXPECT_EQ(error("A <b[1e-7,1], b> B"), "t.ara:1:6: error: 1e-7" + fine);
  EXPECT_EQ(error("A <b[0,1e-99999999999], b> B"), "t.ara:1:8: error: 1e-99999999999" + fine);
  EXPECT_EQ(error("A <b[1.2.3,4], b> B"), "t.ara:1:6: error: expected a number, found '1.2.3'");
  EXPECT_EQ(error("A <b[12abc,14], b> B"), "t.ara:1:6: error: expected a number, found '12abc'");
  EXPECT_EQ(error("A <b[1e,4], b> B"), "t.ara:1:6: error: expected a number, found '1e'");
  EXPECT_EQ(error("A <b[-,4], b> B"), "t.ara:1:6: error: expected a number, found '-'");
  EXPECT_EQ(error("A <b[infinity,4], b> B"),
            "t.ara:1:6: error: expected a number, found 'infinity'");
  EXPECT_EQ(error("A <b[,4], b> B"), "t.ara:1:6: error: expected a number, found ','");
  EXPECT_EQ(error("A <b[1,*], b> B"), "t.ara:1:8: error: expected a number, found '*'");
}

TEST(ReaderErrors, TruncatedLines) {
  EXPECT_EQ(error("A <b[10,15"),
            "t.ara:1:11: error: expected ']' or ')' after 15, found end of line");
  EXPECT_EQ(error("A <b[10,15 , b> B"),
            "t.ara:1:12: error: expected ']' or ')' after 15, found ','");
  EXPECT_EQ(error("A <b[10"), "t.ara:1:8: error: expected ',' after 10, found end of line");
  EXPECT_EQ(error("A <b[5), b> B"), "t.ara:1:7: error: expected ',' after 5, found ')'");
  EXPECT_EQ(error("A <b[10,"), "t.ara:1:9: error: expected a number, found end of line");
  EXPECT_EQ(error("A <b["), "t.ara:1:6: error: expected a number, found end of line");
  EXPECT_EQ(error("A <b[1,2]"),
            "t.ara:1:10: error: expected ',' or '>' in the relation, found end of line");
  EXPECT_EQ(
      error("A <b,"),
      "t.ara:1:6: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, "
      "eq), found end of line");
  EXPECT_EQ(error("A <b, b>"),
            "t.ara:1:9: error: expected an object name after the relation, found end of line");
  EXPECT_EQ(error("A"),
            "t.ara:1:2: error: expected a relation <...>, Size, At or fixed after 'A', found end "
            "of line");
  EXPECT_EQ(error("A <{b,m"),
            "t.ara:1:8: error: expected '}' to close the set of relations, found end of line");
  EXPECT_EQ(error("A {<b,o>, <m,o>"),
            "t.ara:1:16: error: expected '}' to close the set of atoms, found end of line");
  EXPECT_EQ(error("A {<b,o"),
            "t.ara:1:8: error: expected ',' or '>' in the atom, found end of line");
  EXPECT_EQ(error("A Size[4,8][18"), "t.ara:1:15: error: expected ',' after 18, found end of line");
  EXPECT_EQ(error("A Size[4,8]"), "t.ara:1:3: error: Size takes 2 ranges in 2 dimensions, found 1");
  EXPECT_EQ(error("A Size"), "t.ara:1:7: error: Size takes 2 ranges in 2 dimensions, found 0");
  EXPECT_EQ(error("A At[31,31][11,11][37,37]"),
            "t.ara:1:3: error: At takes 4 ranges in 2 dimensions, found 3");
}

TEST(ReaderErrors, TrailingAndMisplacedWords) {
  EXPECT_EQ(error("A <b, b> B C"), "t.ara:1:12: error: expected end of line, found 'C'");
  EXPECT_EQ(error("A fixed x"), "t.ara:1:9: error: expected end of line, found 'x'");
  EXPECT_EQ(error("A Size[1,2][3,4] junk"),
            "t.ara:1:18: error: expected end of line, found 'junk'");
  EXPECT_EQ(error("1A fixed"),
            "t.ara:1:1: error: expected an object name or 'dimensions', found '1A'");
  EXPECT_EQ(error("<b, b> B"),
            "t.ara:1:1: error: expected an object name or 'dimensions', found '<'");
  EXPECT_EQ(error("A <b, b> 2B"),
            "t.ara:1:10: error: expected an object name after the relation, found '2B'");
  EXPECT_EQ(error("-A <b, b> B"), "t.ara:1:1: error: expected an object name, found '-A'");
  EXPECT_EQ(error("A <b b> B"), "t.ara:1:6: error: expected ',' or '>' in the relation, found 'b'");
}

TEST(ReaderErrors, BinaryJunk) {
  EXPECT_EQ(error(std::string("A <b, b> B\0", 11)),
            "t.ara:1:11: error: unexpected control byte 0x00");
  EXPECT_EQ(error(std::string("A <b,\0b> B", 10)),
            "t.ara:1:6: error: unexpected control byte 0x00");
  EXPECT_EQ(error("A <b, b> B\x01"), "t.ara:1:11: error: unexpected control byte 0x01");
  EXPECT_EQ(error("A <b, b> B\xff"), "t.ara:1:11: error: invalid UTF-8 byte 0xff");
  EXPECT_EQ(error("A <b, b> \xc3"), "t.ara:1:10: error: invalid UTF-8 byte 0xc3");      // cut short
  EXPECT_EQ(error("A <b, b> \xc0\xaf"), "t.ara:1:10: error: invalid UTF-8 byte 0xc0");  // overlong
  EXPECT_EQ(error("A <b, b> \xed\xa0\x80"),
            "t.ara:1:10: error: invalid UTF-8 byte 0xed");  // surrogate
  EXPECT_EQ(error("A <b, b> B \xc3\xa9"),
            "t.ara:1:12: error: unexpected character '\xc3\xa9' (U+00E9)");
  EXPECT_EQ(error("A <b, b> B;"), "t.ara:1:11: error: unexpected character ';'");
  // A binary file: one error a line, all reported, nothing read.
  std::string junk;
  for (int i = 0; i < 256; ++i) {
    const char c = static_cast<char>((i * 37 + 11) % 256);
    if (c != '\n' && c != '#') junk += c;
  }
  const auto e = errors(junk + "\n" + junk + "\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].substr(0, 8), "t.ara:1:");
  EXPECT_EQ(e[1].substr(0, 8), "t.ara:2:");
}

TEST(ReaderErrors, AxesSizeAndAtForTheDimensions) {
  EXPECT_EQ(error("A <b> B"),
            "t.ara:1:3: error: expected 2 axis relations (the network has 2 dimensions), found 1");
  EXPECT_EQ(error("A <b, b, b> B"),
            "t.ara:1:3: error: expected 2 axis relations (the network has 2 dimensions), found 3");
  EXPECT_EQ(error("A {<b>, <m>} B"),
            "t.ara:1:4: error: expected 2 axis relations (the network has 2 dimensions), found 1");
  EXPECT_EQ(error("A {b, m} B"),
            "t.ara:1:4: error: expected '<' to start an atom of the set, found 'b'");
  EXPECT_EQ(errors("dimensions 1\nA <b, b> B\nA Size[1,2][1,2]\nA At[1,2][1,2][3,4]\nA <b> B\n"),
            (std::vector<std::string>{
                "t.ara:2:3: error: expected 1 axis relation (the network has 1 dimension), found 2",
                "t.ara:3:3: error: Size takes 1 range in 1 dimension, found 2",
                "t.ara:4:3: error: At takes 2 ranges in 1 dimension, found 3",
            }));
  EXPECT_EQ(
      errors("dimensions 3\nA <b, b> B\nA Size[1,2][1,2]\nA At[1,2][1,2][3,4][5,6]\n"
             "A {<b,b,b>, <b,b>} B\n"),
      (std::vector<std::string>{
          "t.ara:2:3: error: expected 3 axis relations (the network has 3 dimensions), found 2",
          "t.ara:3:3: error: Size takes 3 ranges in 3 dimensions, found 2",
          "t.ara:4:3: error: At takes 6 ranges in 3 dimensions, found 4",
          "t.ara:5:13: error: expected 3 axis relations (the network has 3 dimensions), found 2",
      }));
  EXPECT_EQ(error("A Size[1,2][1,2][1,2]"),
            "t.ara:1:3: error: Size takes 2 ranges in 2 dimensions, found 3");
}

TEST(ReaderErrors, DimensionsMustComeFirst) {
  EXPECT_EQ(error("A <b, b> B\ndimensions 3"),
            "t.ara:2:1: error: 'dimensions' must be the first statement");
  EXPECT_EQ(error("dimensions 3\ndimensions 3"),
            "t.ara:2:1: error: 'dimensions' must be the first statement");
  EXPECT_EQ(error("dimensions 4"), "t.ara:1:12: error: expected 1, 2 or 3 dimensions, found '4'");
  EXPECT_EQ(error("dimensions 0"), "t.ara:1:12: error: expected 1, 2 or 3 dimensions, found '0'");
  EXPECT_EQ(error("dimensions 2.5"),
            "t.ara:1:12: error: expected 1, 2 or 3 dimensions, found '2.5'");
  EXPECT_EQ(error("dimensions 3 4"), "t.ara:1:14: error: expected end of line, found '4'");
  EXPECT_EQ(read("\n# first a comment\n\n  dimensions 3 # cuboids\n").dimensions, 3);
}

TEST(ReaderErrors, EveryErrorIsReportedInOrder) {
  const std::string text =
      "Fork <b[10,15], di> Cup\n"  // fine
      "Knife <x, di> Cup\n"        // 2: unknown relation
      "Cup Size[4,7][7,4]\n"       // 3: lower above upper
      "\n"
      "Cup <{b,o}[1,2], b> Plate\n"  // 5: bounds on a set
      "fork At[31,31][11,11]\n"      // 6: wrong count
      "knife <b, b> fork # ok\n"     // fine
      "spoon <b[1,2, b> fork\n";     // 8: truncated
  EXPECT_EQ(
      errors(text),
      (std::vector<std::string>{
          "t.ara:2:8: error: unknown relation 'x'; expected one of b, bi, m, mi, o, "
          "oi, s, si, d, di, f, fi, eq, a set {...} or *",
          "t.ara:3:15: error: lower bound 7 is above upper bound 4",
          "t.ara:5:11: error: bounds on the disjunction {b,o} are not allowed; bounds go on a "
          "single atomic relation",
          "t.ara:6:6: error: At takes 4 ranges in 2 dimensions, found 2",
          "t.ara:8:13: error: expected ']' or ')' after 2, found ','",
      }));
  // The file name is the one given.
  try {
    read_problem("A <x, b> B", "dir/scene one.ara");
    FAIL();
  } catch (const ParseError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].file, "dir/scene one.ara");
    EXPECT_EQ(e.diagnostics()[0].line, 1);
    EXPECT_EQ(e.diagnostics()[0].column, 4);
  }
}

TEST(ReaderErrors, LongAndHostileLinesAreCutInMessages) {
  const std::string digits(100000, '1');
  EXPECT_EQ(
      error("A <b[" + digits + ",2], b> B"),
      "t.ara:1:6: error: 11111111111111111111111111111111...(100000 characters) is out of range: "
      "numbers are at most 1e9 in magnitude");
  EXPECT_EQ(
      error("A <b[0," + digits + "x], b> B"),
      "t.ara:1:8: error: expected a number, found '11111111111111111111111111111111...(100001 "
      "characters)'");
  EXPECT_EQ(error("A <" + std::string(100000, '{') + ", b> B"),
            "t.ara:1:5: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, "
            "fi, eq), "
            "found '{'");
  EXPECT_EQ(error("A <" + std::string(100000, '<') + ", b> B"),
            "t.ara:1:4: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, "
            "fi, eq), "
            "found '<'");
  // Many atoms in one set, a long run of commas, many lines.
  std::string atoms = "A {";
  for (int i = 0; i < 20000; ++i) atoms += i ? ", <b,o>" : "<b,o>";
  EXPECT_EQ(read(atoms + "} B").constraints.size(), 1u);
  EXPECT_EQ(error("A <b" + std::string(50000, ',') + "> B"),
            "t.ara:1:6: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, "
            "fi, eq), found ','");
  std::string lines;
  for (int i = 0; i < 20000; ++i) {
    (lines += 'O') += std::to_string(i);
    (lines += " <b, b> O") += std::to_string(i + 1);
    lines += '\n';
  }
  EXPECT_EQ(read(lines).constraints.size(), 20000u);
  EXPECT_EQ(read("A <b[0," + std::string(5000, '0') + "1], b> B").constraints.size(), 1u);
  EXPECT_EQ(read("A <b[0,0e99999999999999999999], b> B").constraints.size(), 1u);
  std::string runs = "A Size";
  for (int i = 0; i < 100000; ++i) runs += "[1,2]";
  EXPECT_EQ(error(runs), "t.ara:1:3: error: Size takes 2 ranges in 2 dimensions, found 100000");
  runs = "A <b";
  for (int i = 0; i < 100000; ++i) runs += "(0,inf)";
  EXPECT_EQ(error(runs + ", b> B"), "t.ara:1:5: error: relation b takes 1 bound, found 100000");
}

// --- Files -------------------------------------------------------------------

TEST(ReaderFiles, ThePapersScene) {
  const std::string path = std::string(ARAPLUS_SOURCE_DIR) + "/examples/table-setting.ara";
  const Problem p = read_problem_file(path);
  EXPECT_EQ(p.dimensions, 2);
  EXPECT_EQ(p.names,
            (std::vector<std::string>{"Fork", "Table", "Knife", "Cup", "fork", "knife", "table2"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{false, false, false, false, false, false, true}));
  ASSERT_EQ(p.constraints.size(), 14u);  // 5 relations, 3 Size, 3 At, 3 unifications
  const Constraint& knife = p.constraints[4];
  EXPECT_EQ(knife.source->file, path);
  EXPECT_EQ(knife.source->line, 17);
  EXPECT_EQ(knife.source->text, "Knife <bi[10,15], di> Cup");
  const BoxRelation& r = std::get<BoxRelation>(knife.what);
  expect_bounded(r.axes[0], Atom::bi, {closed(10, 15)});
  expect_unbounded(r.axes[1], Atom::di);
  const Problem printed = read_problem_file(std::string(ARAPLUS_SOURCE_DIR) +
                                            "/tests/data/table-setting-as-printed.ara");
  EXPECT_EQ(printed.constraints.size(), 14u);
  expect_bounded(std::get<BoxRelation>(printed.constraints[4].what).axes[0], Atom::b,
                 {closed(10, 15)});
  expect_unbounded(std::get<BoxRelation>(printed.constraints[4].what).axes[1], Atom::d);
}

TEST(ReaderFiles, UnreadableFilesAreErrorsButNotParseErrors) {
  const std::string dir = std::string(ARAPLUS_SOURCE_DIR) + "/tests/data";
  auto message = [](const std::string& path) -> std::string {
    try {
      read_problem_file(path);
    } catch (const ParseError&) {
      return "ParseError";
    } catch (const Error& e) {
      return e.what();
    }
    return "read";
  };
  EXPECT_EQ(message(dir + "/no-such-file.ara"),
            "cannot read " + dir + "/no-such-file.ara: No such file or directory");
  EXPECT_EQ(message(dir), "cannot read " + dir + ": it is a directory");
  EXPECT_EQ(message(dir + "/malformed.ara"), "ParseError");
}

// --- Names: `objects`, warnings, strict --------------------------------------

namespace {

// The warnings of a text that reads, one string each.
std::vector<std::string> warnings(const std::string& text, const ReadOptions& options = {}) {
  std::vector<std::string> out;
  for (const Diagnostic& d : read_problem(text, "t.ara", options).warnings) {
    EXPECT_EQ(d.severity, Severity::warning);
    out.push_back(d.to_string());
  }
  return out;
}

// The diagnostics of a text read with `options`, which must not read.
std::vector<std::string> errors_with(const std::string& text, const ReadOptions& options) {
  try {
    read_problem(text, "t.ara", options);
  } catch (const ParseError& e) {
    std::vector<std::string> out;
    for (const Diagnostic& d : e.diagnostics()) {
      EXPECT_EQ(d.severity, Severity::error);
      out.push_back(d.to_string());
    }
    return out;
  }
  ADD_FAILURE() << "read without error: " << text;
  return {};
}

ReadOptions strict() {
  ReadOptions o;
  o.strict = true;
  return o;
}

const std::string kOnce = " is used only once (a misspelt name makes a new object)";

}  // namespace

TEST(ReaderNames, DiagnosticsSaySeverity) {
  Diagnostic d{"f.ara", 3, 7, "message"};
  EXPECT_EQ(d.severity, Severity::error);
  EXPECT_EQ(d.to_string(), "f.ara:3:7: error: message");
  d.severity = Severity::warning;
  EXPECT_EQ(d.to_string(), "f.ara:3:7: warning: message");
  // Lines and columns are 64-bit: no wrap-around past 2^31 or 2^32.
  d.line = (std::int64_t{1} << 40) + 1;
  d.column = (std::int64_t{1} << 33) + 2;
  EXPECT_EQ(d.to_string(), "f.ara:1099511627777:8589934594: warning: message");
}

TEST(ReaderNames, ObjectsStatementDeclaresTheObjectsInOrder) {
  Problem p = read("objects Cup, Fork, Table\nFork <b, b> Cup\nFork Size[1,2][1,2]\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"Cup", "Fork", "Table"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{false, false, false}));
  ASSERT_EQ(p.constraints.size(), 2u);
  EXPECT_EQ(box(p, 0).a.index(), 1u);
  EXPECT_EQ(box(p, 0).b.index(), 0u);
  EXPECT_TRUE(p.warnings.empty());  // Table is never used, Cup once: declared, so no slip
  p = read("# scene\ndimensions 1\n\nobjects  A ,B# first\n  objects C\nC <b> A\nB fixed\n");
  EXPECT_EQ(p.dimensions, 1);
  EXPECT_EQ(p.names, (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(p.constraints[0].source->line, 6);
  EXPECT_TRUE(p.warnings.empty());
  EXPECT_EQ(read("objects x\n").names, (std::vector<std::string>{"x"}));
}

TEST(ReaderNames, AnUndeclaredNameIsAnError) {
  EXPECT_EQ(errors("objects Cup, Fork\nFork <b, b> cup\n"),
            (std::vector<std::string>{
                "t.ara:2:13: error: object 'cup' is not declared in the objects statement at "
                "line 1"}));
  EXPECT_EQ(errors("# header\nobjects A\nobjects B\n\nA <b, b> B\nC fixed\nA <b, b> D\n"
                   "E Size[1,2][1,2]\nF At[1,1][1,1][2,2][2,2]\n"),
            (std::vector<std::string>{
                "t.ara:6:1: error: object 'C' is not declared in the objects statements at "
                "lines 2 to 3",
                "t.ara:7:10: error: object 'D' is not declared in the objects statements at "
                "lines 2 to 3",
                "t.ara:8:1: error: object 'E' is not declared in the objects statements at "
                "lines 2 to 3",
                "t.ara:9:1: error: object 'F' is not declared in the objects statements at "
                "lines 2 to 3",
            }));
  // Names are case-sensitive; a long one is cut.
  EXPECT_EQ(error("objects fork\nFork fixed"),
            "t.ara:2:1: error: object 'Fork' is not declared in the objects statement at line 1");
  EXPECT_EQ(error("objects A\n" + std::string(50, 'n') + " <b, b> A"),
            "t.ara:2:1: error: object 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn...(50 characters)' is not "
            "declared in the objects statement at line 1");
}

TEST(ReaderNames, MalformedObjectsStatements) {
  EXPECT_EQ(error("objects A, A"), "t.ara:1:12: error: object 'A' is already declared at line 1");
  EXPECT_EQ(error("objects A\n\nobjects B, A"),
            "t.ara:3:12: error: object 'A' is already declared at line 1");
  EXPECT_EQ(error("objects A,"), "t.ara:1:11: error: expected an object name, found end of line");
  EXPECT_EQ(error("objects A, 2B"), "t.ara:1:12: error: expected an object name, found '2B'");
  EXPECT_EQ(error("objects A,,B"), "t.ara:1:11: error: expected an object name, found ','");
  EXPECT_EQ(error("objects A B"),
            "t.ara:1:11: error: expected ',' or end of line after an object name, found 'B'");
  EXPECT_EQ(error("objects A <b, b> B"),
            "t.ara:1:11: error: expected ',' or end of line after an object name, found '<'");
  EXPECT_EQ(error("A <b, b> B\nobjects C, D"),
            "t.ara:2:1: error: 'objects' must come before the first constraint or 'fixed'");
  EXPECT_EQ(error("A fixed\n  objects A"),
            "t.ara:2:3: error: 'objects' must come before the first constraint or 'fixed'");
  EXPECT_EQ(error("objects A, B\ndimensions 2"),
            "t.ara:2:1: error: 'dimensions' must be the first statement");
  // A statement with an error declares nothing, so it does not hide later names.
  EXPECT_EQ(errors("objects A, A\nA fixed\n"),
            (std::vector<std::string>{"t.ara:1:12: error: object 'A' is already declared at "
                                      "line 1"}));
}

TEST(ReaderNames, LinesOnAnObjectCalledObjectsOrAxisKeepTheirMeaning) {
  // `W fixed`, `W Size[...]`, `W At[...]` and relations name an object W.
  Problem p = read(
      "objects fixed\nobjects Size[1,2][1,2]\nobjects At[0,1][0,1][2,3][2,3]\n"
      "objects <b, b> axis\naxis fixed\naxis Size(0,1)(0,1)\n");
  EXPECT_EQ(p.names, (std::vector<std::string>{"objects", "axis"}));
  EXPECT_EQ(p.fixed, (std::vector<bool>{true, true}));
  EXPECT_EQ(p.constraints.size(), 4u);
  EXPECT_EQ(p.axis_names[0], "x");
  // Anything else after the keyword is the statement.
  EXPECT_EQ(read("objects fixed, Size, At\nSize <b, b> At\nfixed fixed\n").names,
            (std::vector<std::string>{"fixed", "Size", "At"}));
  EXPECT_EQ(read("objects Size\n").names, (std::vector<std::string>{"Size"}));
  EXPECT_EQ(read("objects objects, axis\naxis <b, b> objects\n").names,
            (std::vector<std::string>{"objects", "axis"}));
}

TEST(ReaderNames, WithoutObjectsANameUsedOnceIsAWarning) {
  EXPECT_EQ(warnings("A <b, b> B\nB <b, b> C\nC fixed\n"),
            (std::vector<std::string>{"t.ara:1:1: warning: object 'A'" + kOnce}));
  EXPECT_EQ(warnings("Fork Size[1,2][1,2]\n  shelf fixed\nFork <b, b> cup # typo\n"),
            (std::vector<std::string>{"t.ara:2:3: warning: object 'shelf'" + kOnce,
                                      "t.ara:3:13: warning: object 'cup'" + kOnce}));
  // Twice on one line is twice.
  EXPECT_TRUE(warnings("A <b, b> A\n").empty());
  EXPECT_TRUE(warnings("").empty());
}

TEST(ReaderNames, WithoutObjectsNamesThatDifferOnlyInCaseAreAWarning) {
  // The typo of a user with ten cups.
  EXPECT_EQ(warnings("Cup1 <b, b> Cup3\nCup3 <b, b> Cup2\nCup2 <b, b> cup3\nCup1 fixed\n"),
            (std::vector<std::string>{
                "t.ara:3:13: warning: object 'cup3' differs only in case from 'Cup3' (line 1)"}));
  // Each against the first of its spelling; a name used once is told once.
  EXPECT_EQ(warnings("cup fixed\ncup fixed\nCup fixed\nCup fixed\nCUP fixed\nA <b, b> a\n"),
            (std::vector<std::string>{
                "t.ara:3:1: warning: object 'Cup' differs only in case from 'cup' (line 1)",
                "t.ara:5:1: warning: object 'CUP' differs only in case from 'cup' (line 1)",
                "t.ara:6:1: warning: object 'A'" + kOnce,
                "t.ara:6:10: warning: object 'a' differs only in case from 'A' (line 6)",
            }));
  // Declared objects are what the user meant: no warnings.
  EXPECT_TRUE(warnings("objects Cup, cup, B\nCup <b, b> cup\n").empty());
  // The paper's scene names every object at least twice, but observes `fork`
  // and `knife` as instances of `Fork` and `Knife`: its `objects` statement
  // says that this is meant, and without it the reader warns.
  const std::string scene = std::string(ARAPLUS_SOURCE_DIR) + "/examples/table-setting.ara";
  EXPECT_TRUE(read_problem_file(scene).warnings.empty());
  std::ifstream in(scene);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t objects = text.find("\nobjects ");
  ASSERT_NE(objects, std::string::npos);
  text.erase(objects + 1, text.find('\n', objects + 1) - objects - 1);  // a blank line now
  std::vector<std::string> got;
  for (const Diagnostic& d : read_problem(text, scene).warnings) got.push_back(d.to_string());
  EXPECT_EQ(
      got, (std::vector<std::string>{
               scene + ":23:1: warning: object 'fork' differs only in case from 'Fork' (line 13)",
               scene + ":24:1: warning: object 'knife' differs only in case from 'Knife' (line 14)",
           }));
}

TEST(ReaderNames, StrictMakesWarningsErrorsInOrder) {
  const std::string text = "A <b, b> B\nB <x, b> C\nB fixed\nB Size[1,2][1,2] # D\nB <b, b> d\n";
  const std::string unknown =
      "t.ara:2:4: error: unknown relation 'x'; expected one of b, bi, m, mi, o, oi, s, si, d, di, "
      "f, fi, eq, a set {...} or *";
  EXPECT_EQ(errors(text), (std::vector<std::string>{unknown}));
  EXPECT_EQ(errors_with(text, strict()), (std::vector<std::string>{
                                             "t.ara:1:1: error: object 'A'" + kOnce,
                                             unknown,
                                             "t.ara:5:10: error: object 'd'" + kOnce,
                                         }));
  EXPECT_THROW(read_problem("Cup <b, b> cup\ncup <b, b> Cup\n", "t.ara", strict()), ParseError);
  EXPECT_EQ(errors_with("Cup <b, b> cup\ncup <b, b> Cup\n", strict()),
            (std::vector<std::string>{
                "t.ara:1:12: error: object 'cup' differs only in case from 'Cup' (line 1)"}));
  // Without warnings, strict reads the same.
  const Problem p = read_problem("A <b, b> B\nB <b, b> A\n", "t.ara", strict());
  EXPECT_EQ(p.names, (std::vector<std::string>{"A", "B"}));
  EXPECT_TRUE(p.warnings.empty());
  EXPECT_EQ(read_problem("objects A, B\nA fixed\n", "t.ara", strict()).names.size(), 2u);
}

TEST(ReaderNames, ManyWarningsAreCut) {
  ReadOptions few;
  few.limits.warnings = 2;
  EXPECT_EQ(warnings("A fixed\nB fixed\nC fixed\nD fixed\nE fixed\n", few),
            (std::vector<std::string>{
                "t.ara:1:1: warning: object 'A'" + kOnce,
                "t.ara:2:1: warning: object 'B'" + kOnce,
                "t.ara:3:1: warning: 3 more warnings not shown (at most 2 are reported)",
            }));
  EXPECT_EQ(warnings("A fixed\nB fixed\nC fixed\n", few).back(),
            "t.ara:3:1: warning: 1 more warning not shown (at most 2 are reported)");
  EXPECT_EQ(warnings("A fixed\nB fixed\n", few).size(), 2u);
  std::string many;
  for (int i = 0; i < 1000; ++i) ((many += 'O') += std::to_string(i)) += " fixed\n";
  const auto w = warnings(many);
  ASSERT_EQ(w.size(), 101u);
  EXPECT_EQ(w[99], "t.ara:100:1: warning: object 'O99'" + kOnce);
  EXPECT_EQ(w[100], "t.ara:101:1: warning: 900 more warnings not shown (at most 100 are reported)");
}

// --- The axis of a 1-D network -------------------------------------------------

TEST(ReaderAxis, A1DFileMayNameItsAxis) {
  Problem p = read("dimensions 1\naxis t  # time\nTalk <m> Lunch\nLunch Size[1,2]\nTalk fixed\n");
  EXPECT_EQ(p.axis_names, (std::array<std::string, 3>{"t", "y", "z"}));
  EXPECT_EQ(p.constraints.size(), 2u);
  EXPECT_EQ(read("dimensions 1\nobjects A\naxis Time_2\nA fixed\n").axis_names[0], "Time_2");
  EXPECT_EQ(read("dimensions 1\nA <b> B").axis_names, (std::array<std::string, 3>{"x", "y", "z"}));
  EXPECT_EQ(read("A <b, b> B").axis_names, (std::array<std::string, 3>{"x", "y", "z"}));
}

TEST(ReaderAxis, MalformedAxisStatements) {
  EXPECT_EQ(error("axis t"),
            "t.ara:1:1: error: 'axis' names the axis of a 1-D network; this one has 2 dimensions "
            "(write 'dimensions 1' first)");
  EXPECT_EQ(error("dimensions 3\naxis t"),
            "t.ara:2:1: error: 'axis' names the axis of a 1-D network; this one has 3 dimensions "
            "(write 'dimensions 1' first)");
  EXPECT_EQ(error("dimensions 1\naxis t\n\naxis u"),
            "t.ara:4:1: error: 'axis' is given twice (first at line 2)");
  EXPECT_EQ(error("dimensions 1\naxis t-1"),
            "t.ara:2:6: error: expected an axis name (a letter, then letters, digits or _), found "
            "'t-1'");
  EXPECT_EQ(error("dimensions 1\naxis _t"),
            "t.ara:2:6: error: expected an axis name (a letter, then letters, digits or _), found "
            "'_t'");
  EXPECT_EQ(error("dimensions 1\naxis t u"), "t.ara:2:8: error: expected end of line, found 'u'");
  EXPECT_EQ(error("dimensions 1\nA <b> B\naxis t"),
            "t.ara:3:1: error: 'axis' must come before the first constraint or 'fixed'");
  EXPECT_EQ(error("dimensions 1\naxis t\ndimensions 1"),
            "t.ara:3:1: error: 'dimensions' must be the first statement");
}

// --- Limits --------------------------------------------------------------------

namespace {

ReadOptions limited(void (*set)(ReadLimits&)) {
  ReadOptions o;
  set(o.limits);
  return o;
}

}  // namespace

TEST(ReaderLimits, TheDefaultsAreTheDocumentedOnes) {
  const ReadLimits l;
  EXPECT_EQ(l.file_bytes, 4'294'967'296u);
  EXPECT_EQ(l.line_bytes, 1'048'576u);
  EXPECT_EQ(l.objects, 1'000'000u);
  EXPECT_EQ(l.constraints, 4'000'000u);
  EXPECT_EQ(l.errors, 100u);
  EXPECT_EQ(l.warnings, 100u);
  EXPECT_FALSE(ReadOptions{}.strict);
}

TEST(ReaderLimits, ALineLongerThanTheLimitIsRefusedAtTheFirstByteBeyond) {
  const ReadOptions o = limited([](ReadLimits& l) { l.line_bytes = 10; });
  EXPECT_EQ(read_problem("A <b, b> B\n", "t.ara", o).constraints.size(), 1u);  // 10 bytes
  EXPECT_EQ(read_problem("A <b,b> B\r\n", "t.ara", o).constraints.size(), 1u);
  EXPECT_EQ(errors_with("A <b,  b> B\n", o),
            (std::vector<std::string>{
                "t.ara:1:11: error: the line is longer than 10 bytes, the limit of a line"}));
  // Nothing after it is read; the errors before it stay.
  EXPECT_EQ(errors_with("A <q, b> B\n\n# a comment too long\nA <q, b> B\n", o),
            (std::vector<std::string>{
                "t.ara:1:4: error: unknown relation 'q'; expected one of b, bi, m, mi, o, oi, s, "
                "si, d, di, f, fi, eq, a set {...} or *",
                "t.ara:3:11: error: the line is longer than 10 bytes, the limit of a line"}));
  // The column counts characters: byte 11 is inside the 8th character.
  EXPECT_EQ(errors_with("A \u27e8b, b\u27e9 B", o),
            (std::vector<std::string>{
                "t.ara:1:8: error: the line is longer than 10 bytes, the limit of a line"}));
  // ... and not a byte order mark, as the lexer does not.
  EXPECT_EQ(errors_with("\xef\xbb\xbf"
                        "A <b,b> B",
                        o),
            (std::vector<std::string>{
                "t.ara:1:8: error: the line is longer than 10 bytes, the limit of a line"}));
  EXPECT_EQ(errors_with("\n" + std::string(11, '#'), o),
            (std::vector<std::string>{
                "t.ara:2:11: error: the line is longer than 10 bytes, the limit of a line"}));
  // The default: a megabyte.
  EXPECT_EQ(read("A <b, b> B" + std::string((1 << 20) - 10, ' ')).constraints.size(), 1u);
  EXPECT_EQ(error("A <b, b> B" + std::string((1 << 20) - 9, ' ')),
            "t.ara:1:1048577: error: the line is longer than 1048576 bytes, the limit of a line");
}

TEST(ReaderLimits, AnInputLongerThanTheLimitIsRefusedAtTheFirstByteBeyond) {
  const ReadOptions o = limited([](ReadLimits& l) { l.file_bytes = 20; });
  EXPECT_EQ(read_problem("A <b, b> B\nB <b,b> C", "t.ara", o).constraints.size(), 2u);  // 20
  EXPECT_EQ(errors_with("A <b, b> B\nB <b, b> C\n", o),
            (std::vector<std::string>{
                "t.ara:2:10: error: the input is longer than 20 bytes, the limit of a file"}));
  EXPECT_EQ(errors_with("A <b, b> B\nB <b,b> C\n", o),  // the newline is the 21st byte
            (std::vector<std::string>{
                "t.ara:2:10: error: the input is longer than 20 bytes, the limit of a file"}));
  EXPECT_EQ(errors_with(std::string(20, '\n') + "x", o),
            (std::vector<std::string>{
                "t.ara:21:1: error: the input is longer than 20 bytes, the limit of a file"}));
  EXPECT_EQ(errors_with("A <q, b> B\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n", o).back(),
            "t.ara:11:1: error: the input is longer than 20 bytes, the limit of a file");
}

TEST(ReaderLimits, ObjectsAndConstraintsPastTheLimitAreRefused) {
  const ReadOptions two = limited([](ReadLimits& l) { l.objects = 2; });
  EXPECT_EQ(read_problem("A <b, b> B\nB <b, b> A\n", "t.ara", two).names.size(), 2u);
  EXPECT_EQ(
      errors_with("A <b, b> B\nB <b, b> C\nC <q, b> D\n", two),
      (std::vector<std::string>{"t.ara:2:10: error: more than 2 objects, the limit of a problem"}));
  EXPECT_EQ(
      errors_with("objects A, B, C\n", two),
      (std::vector<std::string>{"t.ara:1:15: error: more than 2 objects, the limit of a problem"}));
  EXPECT_EQ(
      errors_with("A fixed\nB fixed\nC fixed\n", two),
      (std::vector<std::string>{"t.ara:3:1: error: more than 2 objects, the limit of a problem"}));
  const ReadOptions one = limited([](ReadLimits& l) { l.constraints = 1; });
  EXPECT_EQ(read_problem("A <b, b> B\nA fixed\nB fixed\n", "t.ara", one).constraints.size(), 1u);
  EXPECT_EQ(errors_with("A <b, b> B\n  A Size[1,2][1,2]\nA <q, b> B\n", one),
            (std::vector<std::string>{
                "t.ara:2:3: error: more than 1 constraint, the limit of a problem"}));
  EXPECT_EQ(errors_with("A <b, b> B\nA At[1,1][1,1][2,2][2,2]\n", one).front(),
            "t.ara:2:1: error: more than 1 constraint, the limit of a problem");
}

TEST(ReaderLimits, ReadingStopsAfterTooManyErrors) {
  const ReadOptions o = limited([](ReadLimits& l) { l.errors = 2; });
  EXPECT_EQ(errors_with("A <q, b> B\nA\nA <b, b> B\nC <b, b>\nD\n", o),
            (std::vector<std::string>{
                "t.ara:1:4: error: unknown relation 'q'; expected one of b, bi, m, mi, o, oi, s, "
                "si, d, di, f, fi, eq, a set {...} or *",
                "t.ara:2:2: error: expected a relation <...>, Size, At or fixed after 'A', found "
                "end of line",
                "t.ara:4:9: error: more than 2 errors; the rest of the input is not read",
            }));
  std::string junk;
  for (int i = 0; i < 1000; ++i) junk += "\x01\n";
  const auto e = errors(junk);
  ASSERT_EQ(e.size(), 101u);
  EXPECT_EQ(e[99], "t.ara:100:1: error: unexpected control byte 0x01");
  EXPECT_EQ(e[100], "t.ara:101:1: error: more than 100 errors; the rest of the input is not read");
}

// --- Streams -------------------------------------------------------------------

namespace {

// What a read says, as text: the problem's names, constraints' sources and
// warnings, or the errors.
std::string outcome(const std::function<Problem()>& read) {
  std::string out;
  try {
    const Problem p = read();
    for (const std::string& n : p.names) out += n + ",";
    out += "\n";
    for (const Constraint& c : p.constraints) {
      out += std::to_string(c.source->line) + ":" + std::to_string(c.source->column) + " " +
             c.source->text + "\n";
    }
    for (const Diagnostic& d : p.warnings) out += d.to_string() + "\n";
  } catch (const ParseError& e) {
    for (const Diagnostic& d : e.diagnostics()) out += d.to_string() + "\n";
  }
  return out;
}

// A temporary file, removed at the end of the test.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& content) {
    char name[] = "/tmp/reader-test-XXXXXX";
    const int fd = mkstemp(name);
    EXPECT_GE(fd, 0);
    path = name;
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    EXPECT_EQ(done, content.size());
    ::close(fd);
  }
  ~TempFile() { std::remove(path.c_str()); }
};

// A random text of about `bytes`: statements good and bad, blank runs, comments,
// CRLF, and long lines, so that lines cross the reader's chunks.
std::string random_text(std::mt19937& rng, std::size_t bytes) {
  const char* lines[] = {"O1 <b, b> O2",
                         "O2 <m, {o,s}> O3",
                         "O3 Size[1,2][3,4]",
                         "O1 fixed",
                         "O4 At[1,1][1,1][2,2][2,2]",
                         "O3 <q, b> O1",
                         "O5 <b, b>",
                         "\xef\xbb\xbf",
                         "   # comment",
                         "\t",
                         "O6 <b, b> O1\r",
                         "\x01"};
  std::string text = rng() % 2 ? "\xef\xbb\xbf" : "";
  while (text.size() < bytes) {
    const std::uint32_t kind = rng() % 16;
    if (kind < 11) {
      text += lines[rng() % std::size(lines)];
    } else if (kind < 13) {
      text += std::string(rng() % 5000, '\n');
    } else if (kind < 15) {
      text.append("O7 <b, b>").append(rng() % 300000, ' ').append("O1");
    } else {
      text.append("#").append(rng() % 1200000, 'c');
    }
    text += '\n';
  }
  return text;
}

}  // namespace

TEST(ReaderStreams, AFileReadsAsTheSameTextInMemoryWhateverItsLines) {
  std::mt19937 rng(2013);
  for (int round = 0; round < 12; ++round) {
    SCOPED_TRACE(round);
    const std::string text = random_text(rng, (1 + rng() % 5) << 20);
    ReadOptions o;
    o.limits.errors = 1000;
    if (round % 3 == 1) o.limits.line_bytes = 1 + rng() % 400000;
    if (round % 3 == 2) o.limits.file_bytes = rng() % text.size();
    if (round % 4 == 3) o.strict = true;
    const TempFile file(text);
    const std::string want = outcome([&] { return read_problem(text, file.path, o); });
    EXPECT_EQ(outcome([&] { return read_problem_file(file.path, o); }), want);
    EXPECT_GT(want.size(), 10u);
  }
}

TEST(ReaderStreams, StandardInputClosedOrADirectoryIsAReadError) {
  auto message = [] {
    try {
      read_problem_file("-");
    } catch (const ParseError&) {
      return std::string("ParseError");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  const int saved = ::dup(0);
  ASSERT_GE(saved, 0);
  ::close(0);
  EXPECT_EQ(message(), "cannot read standard input: Bad file descriptor");
  const int dir = ::open(ARAPLUS_SOURCE_DIR, O_RDONLY);
  ASSERT_GE(dir, 0);
  ASSERT_EQ(::dup2(dir, 0), 0);
  EXPECT_EQ(message(), "cannot read standard input: Is a directory");
  const TempFile file("A <b, b> B\nB <b, b> A\n");
  const int good = ::open(file.path.c_str(), O_RDONLY);
  ASSERT_EQ(::dup2(good, 0), 0);
  EXPECT_EQ(outcome([] { return read_problem_file("-"); }),
            "A,B,\n1:1 A <b, b> B\n2:1 B <b, b> A\n");
  const TempFile bad("A <q, b> B\n");
  const int junk = ::open(bad.path.c_str(), O_RDONLY);
  ASSERT_EQ(::dup2(junk, 0), 0);
  EXPECT_EQ(message(), "ParseError");
  ::dup2(saved, 0);
  for (int fd : {saved, dir, good, junk}) ::close(fd);
}

TEST(ReaderStreams, LinePastTwoToThe32ThroughAPipe) {
  // 2^32 + 2 empty lines, then an error: its line number needs 33 bits. The
  // input is generated, never stored; the reader counts empty lines by the word.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
#ifdef F_SETPIPE_SZ
  ::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);
#endif
  std::thread writer([fd = fds[1]] {
    const std::string newlines(1 << 20, '\n');
    for (std::uint64_t left = (std::uint64_t{1} << 32) + 2; left > 0;) {
      const std::size_t n =
          static_cast<std::size_t>(std::min<std::uint64_t>(left, newlines.size()));
      const ssize_t w = ::write(fd, newlines.data(), n);
      if (w <= 0) break;
      left -= static_cast<std::uint64_t>(w);
    }
    const std::string last = "A <x, b> B\n";
    if (::write(fd, last.data(), last.size()) < 0) return;
    ::close(fd);
  });
  ReadOptions o;
  o.limits.file_bytes = std::uint64_t{1} << 33;
  const std::string got =
      outcome([&] { return read_problem_file("/dev/fd/" + std::to_string(fds[0]), o); });
  writer.join();
  ::close(fds[0]);
  EXPECT_EQ(got, "/dev/fd/" + std::to_string(fds[0]) +
                     ":4294967299:4: error: unknown relation 'x'; expected one of b, bi, m, mi, "
                     "o, oi, s, si, d, di, f, fi, eq, a set {...} or *\n");
}
