// SPDX-License-Identifier: MIT
// Property test of the ARA+ network against an independent oracle: z3 decides the
// same random networks over the reals, each relation encoded as a disjunction of
// its atoms' point relations (no metric translation), and the test compares the
// answer, every endpoint's range (strictness included), conflicts, insertion order
// and the transactionality of a rejected `add`. ARAPLUS_ORACLE_CASES sets the count.
#include <gtest/gtest.h>
#include <z3++.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "araplus/network.h"
#include "araplus/reader.h"
#include "araplus/search.h"
#include "araplus/solve.h"

using namespace araplus;

namespace {

constexpr Fixed kOne = Fixed(1);
constexpr Fixed kHalf = Fixed::from_millionths(500000);
constexpr Fixed kTick = Fixed::from_millionths(1);  // one millionth

// --- The atoms, written from the format contract's table -------------------

// The four endpoints of `A r B`.
enum Pt { As, Ae, Bs, Be };

// `x op y` with op '<' or '='.
struct PointRel {
  Pt x;
  char op;
  Pt y;
};

// A gap `to - from` that a bound slot ranges over.
struct Gap {
  Pt from;
  Pt to;
};

struct AtomSpec {
  Atom atom;
  const char* name;
  std::vector<PointRel> rels;  // the point relations, without bounds
  std::vector<Gap> equal;      // the equalities, kept when bounds are given
  std::vector<Gap> slots;      // the bound slots, in the contract's order
  int start_place;             // A- among B's points: 0 before B-, 1 at, 2 inside, 3 at B+, 4 after
  int end_place;               // A+ likewise
};

const std::vector<AtomSpec>& atoms() {
  static const std::vector<AtomSpec> table = {
      {Atom::b, "b", {{Ae, '<', Bs}}, {}, {{Ae, Bs}}, 0, 0},
      {Atom::bi, "bi", {{Be, '<', As}}, {}, {{Be, As}}, 4, 4},
      {Atom::m, "m", {{Ae, '=', Bs}}, {{Ae, Bs}}, {}, 0, 1},
      {Atom::mi, "mi", {{Be, '=', As}}, {{Be, As}}, {}, 3, 4},
      {Atom::o,
       "o",
       {{As, '<', Bs}, {Bs, '<', Ae}, {Ae, '<', Be}},
       {},
       {{As, Bs}, {Bs, Ae}, {Ae, Be}},
       0,
       2},
      {Atom::oi,
       "oi",
       {{Bs, '<', As}, {As, '<', Be}, {Be, '<', Ae}},
       {},
       {{Bs, As}, {As, Be}, {Be, Ae}},
       2,
       4},
      {Atom::s, "s", {{As, '=', Bs}, {Ae, '<', Be}}, {{As, Bs}}, {{Ae, Be}}, 1, 2},
      {Atom::si, "si", {{As, '=', Bs}, {Be, '<', Ae}}, {{As, Bs}}, {{Be, Ae}}, 1, 4},
      {Atom::d, "d", {{Bs, '<', As}, {Ae, '<', Be}}, {}, {{Bs, As}, {Ae, Be}}, 2, 2},
      {Atom::di, "di", {{As, '<', Bs}, {Be, '<', Ae}}, {}, {{As, Bs}, {Be, Ae}}, 0, 4},
      {Atom::f, "f", {{Ae, '=', Be}, {Bs, '<', As}}, {{Ae, Be}}, {{Bs, As}}, 2, 3},
      {Atom::fi, "fi", {{Ae, '=', Be}, {As, '<', Bs}}, {{Ae, Be}}, {{As, Bs}}, 0, 3},
      {Atom::eq, "eq", {{As, '=', Bs}, {Ae, '=', Be}}, {{As, Bs}, {Ae, Be}}, {}, 1, 3},
  };
  return table;
}

const AtomSpec& spec(Atom a) {
  for (const AtomSpec& s : atoms()) {
    if (s.atom == a) return s;
  }
  std::abort();
}

Relation bits_of(const std::vector<const AtomSpec*>& set) {
  Relation r;
  for (const AtomSpec* s : set) r = r | Relation(s->atom);
  return r;
}

// The convex relations: the atoms whose (start, end) places fall in a box of places.
const std::vector<Relation>& convex_relations() {
  static const std::vector<Relation> all = [] {
    std::set<std::uint16_t> seen;
    std::vector<Relation> out;
    for (int p1 = 0; p1 <= 4; ++p1)
      for (int p2 = p1; p2 <= 4; ++p2)
        for (int q1 = 0; q1 <= 4; ++q1)
          for (int q2 = q1; q2 <= 4; ++q2) {
            std::vector<const AtomSpec*> in;
            for (const AtomSpec& s : atoms()) {
              if (s.start_place >= p1 && s.start_place <= p2 && s.end_place >= q1 &&
                  s.end_place <= q2) {
                in.push_back(&s);
              }
            }
            const Relation r = bits_of(in);
            if (!r.empty() && seen.insert(r.bits()).second) out.push_back(r);
          }
    return out;
  }();
  return all;
}

// --- Printing a case, in the `.ara` notation --------------------------------

std::string text_of(const Range& r) { return r.to_string(); }

std::string text_of(const AxisRelation& ar) {
  if (!ar.bounded) return ar.relation.to_string();
  const AtomSpec& s = spec(ar.relation.atom());
  std::string out = s.name;
  for (std::size_t k = 0; k < s.slots.size(); ++k) out += text_of(ar.slots[k]);
  return out;
}

std::string text_of(const Constraint& c, int dims) {
  std::ostringstream out;
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    out << "o" << r->a.index() << " <";
    for (int a = 0; a < dims; ++a) out << (a ? ", " : "") << text_of(r->axes[a]);
    out << "> o" << r->b.index();
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    out << "o" << s->object.index() << " Size";
    for (int a = 0; a < dims; ++a) out << text_of(s->length[a]);
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    out << "o" << at.object.index() << " At";
    for (int a = 0; a < dims; ++a) out << text_of(at.start[a]);
    for (int a = 0; a < dims; ++a) out << text_of(at.end[a]);
  }
  return out.str();
}

// `o3`. (Built by appending: GCC 12 warns falsely on `"o" + std::to_string(o)`.)
std::string object_name(int o) {
  std::string name = "o";
  name += std::to_string(o);
  return name;
}

struct Case {
  int dims = 2;
  int objects = 2;
  std::vector<Constraint> cs;
};

std::string text_of(const Case& k, const std::vector<int>& which) {
  std::ostringstream out;
  out << "dimensions " << k.dims << "  # " << k.objects << " objects\n";
  for (int i : which) out << "  [" << i << "] " << text_of(k.cs[i], k.dims) << "\n";
  return out.str();
}

std::vector<int> all_of(const Case& k) {
  std::vector<int> v(k.cs.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

// --- Random networks ----------------------------------------------------------

// A deterministic generator (splitmix64), the same on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  int between(int lo, int hi) { return lo + below(hi - lo + 1); }
  bool chance(int percent) { return below(100) < percent; }

 private:
  std::uint64_t state_;
};

// A coordinate on a small grid, so that endpoints coincide often; now and then a
// half unit or a millionth off the grid.
Fixed coordinate(Rng& rng, int lo, int hi) {
  Fixed v = fixed_from_int(rng.between(lo, hi));
  const int r = rng.below(100);
  if (r < 8)
    v += kHalf;
  else if (r < 11)
    v += kTick;
  else if (r < 14)
    v -= kTick;
  return v;
}

// A range of one of the shapes the format allows: closed, open, half-open,
// half- or fully infinite, a single point; `lo`..`hi` is the grid to draw from.
Range random_range(Rng& rng, int lo, int hi) {
  Fixed l = coordinate(rng, lo, hi), u = coordinate(rng, lo, hi);
  if (l > u) std::swap(l, u);
  Range r;
  const int shape = rng.below(100);
  if (shape < 30) {
    r = Range::closed(l, u);
  } else if (shape < 40) {
    r = Range::point(l);
  } else if (shape < 65) {  // open or half-open: needs l < u
    if (l == u) u += kOne;
    const int ends = rng.below(3);
    r = {ends == 1 ? Limit::closed(l) : Limit::opened(l),
         ends == 2 ? Limit::closed(u) : Limit::opened(u)};
  } else if (shape < 80) {
    r = {rng.chance(50) ? Limit::closed(l) : Limit::opened(l), Limit::unbounded()};
  } else if (shape < 92) {
    r = {Limit::unbounded(), rng.chance(50) ? Limit::closed(u) : Limit::opened(u)};
  } else {
    r = Range::all();
  }
  return r;
}

// A gap range for a bound slot: mostly non-negative, with zero gaps.
Range random_gap(Rng& rng) {
  if (rng.chance(12)) return Range::positive();
  if (rng.chance(8)) return Range::closed(Fixed(), std::max(Fixed(), coordinate(rng, 0, 3)));
  if (rng.chance(5)) return Range::point(Fixed());
  return random_range(rng, rng.chance(15) ? -1 : 0, 4);
}

AxisRelation random_axis(Rng& rng) {
  const int kind = rng.below(100);
  if (kind < 18) return AxisRelation::of(Relation::all());
  if (kind < 66) {
    const auto& convex = convex_relations();
    return AxisRelation::of(convex[rng.below(static_cast<int>(convex.size()))]);
  }
  const AtomSpec& s = atoms()[rng.below(13)];
  if (kind < 78 || s.slots.empty()) return AxisRelation::of(s.atom);
  std::array<Range, 3> slots{};
  for (std::size_t k = 0; k < s.slots.size(); ++k) slots[k] = random_gap(rng);
  return AxisRelation::atom(s.atom, slots);
}

// A network of random constraints, most of them unrelated to each other.
Case wild_case(Rng& rng, const Network& ids) {
  Case k;
  k.dims = rng.between(1, 3);
  k.objects = rng.between(2, 6);
  auto obj = [&](int i) { return ids.object(static_cast<std::size_t>(i)); };
  const int relations = rng.between(k.objects - 1, k.objects + 1);
  for (int i = 0; i < relations; ++i) {
    BoxRelation r{obj(0), obj(1), {}};
    const int a = rng.below(k.objects);
    int b = rng.below(k.objects - 1);
    if (b >= a) ++b;
    r.a = obj(a);
    r.b = obj(b);
    for (int d = 0; d < k.dims; ++d) r.axes[d] = random_axis(rng);
    k.cs.push_back({r, std::nullopt});
  }
  for (int o = 0; o < k.objects; ++o) {
    if (rng.chance(25)) {
      SizeConstraint s{obj(o), {}};
      for (int d = 0; d < k.dims; ++d) {
        s.length[d] = rng.chance(10) ? Range::positive() : random_range(rng, 1, 5);
      }
      k.cs.push_back({s, std::nullopt});
    }
    if (rng.chance(30)) {
      AtConstraint at{obj(o), {}, {}};
      for (int d = 0; d < k.dims; ++d) {
        if (rng.chance(40)) {  // an exact placement
          const Fixed x = fixed_from_int(rng.between(0, 6));
          at.start[d] = Range::point(x);
          at.end[d] = Range::point(x + fixed_from_int(rng.between(1, 4)));
        } else {
          at.start[d] = rng.chance(20) ? Range::all() : random_range(rng, 0, 6);
          at.end[d] = rng.chance(20) ? Range::all() : random_range(rng, 1, 9);
        }
      }
      k.cs.push_back({at, std::nullopt});
    }
  }
  // Interleave the kinds of constraint.
  for (std::size_t i = k.cs.size(); i > 1; --i) {
    std::swap(k.cs[i - 1], k.cs[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
  }
  return k;
}

// A range that contains `v`: a point, closed, open or half-open around it (open
// only at an end away from `v`), half-infinite, or everything.
Range around(Rng& rng, Fixed v) {
  auto step = [&] { return rng.chance(15) ? kHalf : fixed_from_int(rng.between(0, 2)); };
  const Fixed below = step(), above = step();
  const int shape = rng.below(100);
  if (shape < 18) return Range::point(v);
  if (shape < 45) return Range::closed(v - below, v + above);
  if (shape < 68) {
    return {
        below > Fixed() && rng.chance(60) ? Limit::opened(v - below) : Limit::closed(v - below),
        above > Fixed() && rng.chance(60) ? Limit::opened(v + above) : Limit::closed(v + above)};
  }
  if (shape < 80) {
    return {below > Fixed() && rng.chance(50) ? Limit::opened(v - below) : Limit::closed(v - below),
            Limit::unbounded()};
  }
  if (shape < 92) {
    return {Limit::unbounded(), above > Fixed() && rng.chance(50) ? Limit::opened(v + above)
                                                                  : Limit::closed(v + above)};
  }
  return Range::all();
}

// A range that just misses `v`: it ends at `v` open, or a millionth or more away.
Range missing(Rng& rng, Fixed v) {
  const Fixed near = rng.chance(50) ? Fixed() : rng.chance(50) ? kTick : kOne;
  const Fixed wide = fixed_from_int(rng.between(0, 2));
  const bool up = rng.chance(50);
  const Limit at = near == Fixed() ? Limit::opened(v) : Limit::closed(up ? v + near : v - near);
  if (up) {
    Limit far = rng.chance(30) ? Limit::unbounded() : Limit::closed(at.value + wide);
    if (far.value == at.value && at.open) far = Limit::unbounded();
    return {at, far};
  }
  Limit far = rng.chance(30) ? Limit::unbounded() : Limit::closed(at.value - wide);
  if (far.value == at.value && at.open) far = Limit::unbounded();
  return {far, at};
}

// The atom that holds between intervals [as, ae] and [bs, be].
const AtomSpec& atom_between(const std::array<Fixed, 4>& p) {
  for (const AtomSpec& s : atoms()) {
    bool holds = true;
    for (const PointRel& r : s.rels) {
      holds = holds && (r.op == '<' ? p[r.x] < p[r.y] : p[r.x] == p[r.y]);
    }
    if (holds) return s;
  }
  std::abort();
}

// A network built around a hidden placement on a small grid (so endpoints meet
// often): every constraint holds there, except, in most of the networks,
// one that is made to miss it, often by an open end or a millionth.
Case planted_case(Rng& rng, const Network& ids) {
  Case k;
  k.dims = rng.between(1, 3);
  k.objects = rng.between(2, 6);
  auto obj = [&](int i) { return ids.object(static_cast<std::size_t>(i)); };
  // place[o][a] = {start, end}
  std::vector<std::array<std::array<Fixed, 2>, kMaxDimensions>> place(k.objects);
  for (auto& o : place) {
    for (int a = 0; a < k.dims; ++a) {
      o[a][0] = fixed_from_int(rng.between(0, 5));
      o[a][1] = o[a][0] + (rng.chance(10) ? kHalf : fixed_from_int(rng.between(1, 3)));
    }
  }
  const int relations = rng.between(k.objects - 1, 2 * k.objects);
  const int sizes = rng.between(0, k.objects / 2 + 1), ats = rng.between(0, k.objects / 2 + 1);
  const int total = relations + sizes + ats;
  const int wrong = rng.chance(70) ? rng.below(total) : -1;
  for (int i = 0; i < total; ++i) {
    const bool miss = i == wrong;
    const int miss_axis = rng.below(k.dims);
    if (i < relations) {
      const int a = rng.below(k.objects);
      int b = rng.below(k.objects - 1);
      if (b >= a) ++b;
      BoxRelation r{obj(a), obj(b), {}};
      for (int d = 0; d < k.dims; ++d) {
        const std::array<Fixed, 4> p{place[a][d][0], place[a][d][1], place[b][d][0],
                                     place[b][d][1]};
        const AtomSpec& truth = atom_between(p);
        const bool off = miss && d == miss_axis;
        const int kind = rng.below(100);
        if (!off && kind < 15) {
          r.axes[d] = AxisRelation::of(Relation::all());
        } else if (kind < 55) {  // a convex relation with or without the true atom
          std::vector<Relation> fit;
          for (Relation c : convex_relations()) {
            if (c.contains(truth.atom) != off) fit.push_back(c);
          }
          r.axes[d] = AxisRelation::of(fit[rng.below(static_cast<int>(fit.size()))]);
        } else if (kind < 70 || truth.slots.empty()) {
          Atom atom = truth.atom;
          if (off) {
            while (atom == truth.atom) atom = atoms()[rng.below(13)].atom;
          }
          r.axes[d] = AxisRelation::of(atom);
        } else {  // the true atom with bounds around (or, one, off) its gaps
          std::array<Range, 3> slots{};
          const int off_slot = rng.below(static_cast<int>(truth.slots.size()));
          for (std::size_t s = 0; s < truth.slots.size(); ++s) {
            const Fixed g = p[truth.slots[s].to] - p[truth.slots[s].from];
            slots[s] = off && static_cast<int>(s) == off_slot ? missing(rng, g) : around(rng, g);
          }
          r.axes[d] = AxisRelation::atom(truth.atom, slots);
        }
      }
      k.cs.push_back({r, std::nullopt});
    } else if (i < relations + sizes) {
      const int o = rng.below(k.objects);
      SizeConstraint s{obj(o), {}};
      for (int d = 0; d < k.dims; ++d) {
        const Fixed len = place[o][d][1] - place[o][d][0];
        s.length[d] = miss && d == miss_axis ? missing(rng, len) : around(rng, len);
      }
      k.cs.push_back({s, std::nullopt});
    } else {
      const int o = rng.below(k.objects);
      AtConstraint at{obj(o), {}, {}};
      const bool miss_end = rng.chance(50);
      for (int d = 0; d < k.dims; ++d) {
        const bool exact = rng.chance(40);
        for (int e = 0; e < 2; ++e) {
          const Fixed v = place[o][d][e];
          Range& r = e == 0 ? at.start[d] : at.end[d];
          r = miss && d == miss_axis && (e == 1) == miss_end ? missing(rng, v)
              : exact                                        ? Range::point(v)
                                                             : around(rng, v);
        }
      }
      k.cs.push_back({at, std::nullopt});
    }
  }
  for (std::size_t i = k.cs.size(); i > 1; --i) {
    std::swap(k.cs[i - 1], k.cs[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
  }
  return k;
}

Case random_case(Rng& rng, const Network& ids) {
  return rng.chance(25) ? wild_case(rng, ids) : planted_case(rng, ids);
}

// --- The oracle -------------------------------------------------------------

z3::context& z3ctx() {
  static z3::context ctx;
  return ctx;
}

// One network in z3: every endpoint a real (in millionths), every constraint
// asserted under its own indicator, so that any subset can be decided.
class Oracle {
 public:
  explicit Oracle(const Case& k)
      : k_(k), solver_(z3ctx(), z3::solver::simple()), points_(z3ctx()), indicators_(z3ctx()) {
    z3::context& c = z3ctx();
    z3::params no_model(c);  // only the answers are wanted
    no_model.set("model", false);
    solver_.set(no_model);
    for (int o = 0; o < k.objects; ++o) {
      for (int a = 0; a < k.dims; ++a) {
        const std::string base = object_name(o) + "_" + std::to_string(a);
        const z3::expr s = c.real_const((base + "s").c_str());
        const z3::expr e = c.real_const((base + "e").c_str());
        points_.push_back(s);
        points_.push_back(e);
        solver_.add(s < e);
      }
    }
    for (std::size_t i = 0; i < k.cs.size(); ++i) {
      const z3::expr b = c.bool_const(("c" + std::to_string(i)).c_str());
      indicators_.push_back(b);
      solver_.add(z3::implies(b, encode(k.cs[i])));
    }
  }

  z3::expr point(ObjectId o, int axis, Side s) const {
    return points_[static_cast<unsigned>((o.index() * k_.dims + axis) * 2 + (s == Side::end))];
  }

  // Whether the constraints `which` (and `extra`, when given) hold together.
  bool sat(const std::vector<int>& which, const z3::expr* extra = nullptr) {
    z3::expr_vector assume(z3ctx());
    for (int i : which) assume.push_back(indicators_[static_cast<unsigned>(i)]);
    if (extra) {
      solver_.push();
      solver_.add(*extra);
    }
    const z3::check_result r = solver_.check(assume);
    if (extra) solver_.pop();
    if (r == z3::unknown) throw std::runtime_error("z3 answered unknown");
    ++queries;
    return r == z3::sat;
  }

  long queries = 0;

 private:
  static z3::expr num(Fixed v) { return z3ctx().real_val(static_cast<int64_t>(v.millionths())); }

  static z3::expr within(const z3::expr& x, const Range& r) {
    z3::expr e = z3ctx().bool_val(true);
    if (!r.lo.infinite) e = e && (r.lo.open ? x > num(r.lo.value) : x >= num(r.lo.value));
    if (!r.hi.infinite) e = e && (r.hi.open ? x < num(r.hi.value) : x <= num(r.hi.value));
    return e;
  }

  z3::expr encode(const Constraint& c) const {
    z3::context& ctx = z3ctx();
    z3::expr all = ctx.bool_val(true);
    if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
      for (int a = 0; a < k_.dims; ++a) {
        const std::array<z3::expr, 4> p{point(r->a, a, Side::start), point(r->a, a, Side::end),
                                        point(r->b, a, Side::start), point(r->b, a, Side::end)};
        const AxisRelation& ar = r->axes[a];
        if (ar.bounded) {
          const AtomSpec& s = spec(ar.relation.atom());
          for (const Gap& g : s.equal) all = all && (p[g.from] == p[g.to]);
          for (std::size_t k = 0; k < s.slots.size(); ++k) {
            all = all && within(p[s.slots[k].to] - p[s.slots[k].from], ar.slots[k]);
          }
          continue;
        }
        z3::expr_vector alternatives(ctx);
        for (const AtomSpec& s : atoms()) {
          if (!ar.relation.contains(s.atom)) continue;
          z3::expr one = ctx.bool_val(true);
          for (const PointRel& pr : s.rels) {
            one = one && (pr.op == '<' ? p[pr.x] < p[pr.y] : p[pr.x] == p[pr.y]);
          }
          alternatives.push_back(one);
        }
        all = all && z3::mk_or(alternatives);
      }
    } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
      for (int a = 0; a < k_.dims; ++a) {
        all = all && within(point(s->object, a, Side::end) - point(s->object, a, Side::start),
                            s->length[a]);
      }
    } else {
      const auto& at = std::get<AtConstraint>(c.what);
      for (int a = 0; a < k_.dims; ++a) {
        all = all && within(point(at.object, a, Side::start), at.start[a]) &&
              within(point(at.object, a, Side::end), at.end[a]);
      }
    }
    return all;
  }

  const Case& k_;
  z3::solver solver_;
  z3::expr_vector points_;
  z3::expr_vector indicators_;
};

// `x` lies outside `r`.
z3::expr outside(const z3::expr& x, const Range& r) {
  z3::context& c = z3ctx();
  z3::expr e = c.bool_val(false);
  auto val = [&](Fixed v) { return c.real_val(static_cast<int64_t>(v.millionths())); };
  if (!r.lo.infinite) e = e || (r.lo.open ? x <= val(r.lo.value) : x < val(r.lo.value));
  if (!r.hi.infinite) e = e || (r.hi.open ? x >= val(r.hi.value) : x > val(r.hi.value));
  return e;
}

// Empty when `r` is exactly the set of values z3 admits for `x` under `which`;
// otherwise what is wrong. Inputs lie on a 1e-6 grid, so a true bound tighter
// than an open one the library reports would be at least a millionth away.
//
// `sound`: the caller knows already that z3 admits no value outside `r` (see
// `outside`), so that only the tightness of the ends is left to check.
std::string compare_range(Oracle& z, const std::vector<int>& which, const z3::expr& x,
                          const Range& r, bool sound = false) {
  z3::context& c = z3ctx();
  const z3::expr tenth = c.real_val(1, 10);  // 1e-7 units
  const z3::expr far = c.real_val(static_cast<int64_t>(kMaxMagnitude.millionths()));
  auto val = [&](Fixed v) { return c.real_val(static_cast<int64_t>(v.millionths())); };
  auto need = [&](bool want, const z3::expr& q, const char* what) -> std::string {
    if ((!want && sound) || z.sat(which, &q) == want) return "";
    return std::string(what) + " is " + (want ? "unsat" : "sat") + " in z3";
  };
  std::string why;
  auto first = [&](std::string s) {
    if (why.empty()) why = std::move(s);
  };
  if (r.lo.infinite) {
    first(need(true, x < -far, "x < -1e9"));
  } else if (r.lo.open) {
    first(need(false, x <= val(r.lo.value), "x <= lo"));
    first(need(true, x < val(r.lo.value) + tenth, "x < lo + 1e-7"));
  } else {
    first(need(false, x < val(r.lo.value), "x < lo"));
    first(need(true, x == val(r.lo.value), "x = lo"));
  }
  if (r.hi.infinite) {
    first(need(true, x > far, "x > 1e9"));
  } else if (r.hi.open) {
    first(need(false, x >= val(r.hi.value), "x >= hi"));
    first(need(true, x > val(r.hi.value) - tenth, "x > hi - 1e-7"));
  } else {
    first(need(false, x > val(r.hi.value), "x > hi"));
    first(need(true, x == val(r.hi.value), "x = hi"));
  }
  return why;
}

// --- The library side ---------------------------------------------------------

// Every network of the tests shares one id family, so that the constraints of a
// case (made with the ids of one network) can be added to any other.
const IdFamily kFamily = IdFamily::fresh();

Network fresh(const Case& k) {
  Network n(k.dims, Fixed(), kFamily);
  for (int o = 0; o < k.objects; ++o) n.add_object(object_name(o));
  return n;
}

std::vector<Constraint> pick(const Case& k, const std::vector<int>& which) {
  std::vector<Constraint> out;
  for (int i : which) out.push_back(k.cs[i]);
  return out;
}

// Everything the network knows: every distance on every axis, and the edge counts.
std::vector<std::int64_t> state(const Network& n) {
  std::vector<std::int64_t> out;
  for (int a = 0; a < n.dimensions(); ++a) {
    const Stn& stn = n.axis(a);
    out.push_back(static_cast<std::int64_t>(stn.edges().size()));
    for (std::size_t i = 0; i < stn.size(); ++i) {
      for (std::size_t j = 0; j < stn.size(); ++j) {
        out.push_back(stn.distance(stn.point(i), stn.point(j)).raw());
      }
    }
  }
  return out;
}

// The distances only (not the edges, which depend on the insertion order).
std::vector<std::int64_t> distances(const Network& n) {
  std::vector<std::int64_t> out;
  for (int a = 0; a < n.dimensions(); ++a) {
    const Stn& stn = n.axis(a);
    for (std::size_t i = 0; i < stn.size(); ++i) {
      for (std::size_t j = 0; j < stn.size(); ++j) {
        out.push_back(stn.distance(stn.point(i), stn.point(j)).raw());
      }
    }
  }
  return out;
}

// Empty when every endpoint's range in `n` is what z3 finds under `which`.
std::string compare_ranges(const Case& k, Oracle& z, const std::vector<int>& which,
                           const Network& n) {
  // One query for the soundness of every range at once; the per-point ones when it fails.
  z3::expr_vector any_outside(z3ctx());
  for (int o = 0; o < k.objects; ++o) {
    for (int a = 0; a < k.dims; ++a) {
      for (Side s : {Side::start, Side::end}) {
        const ObjectId id = n.object(static_cast<std::size_t>(o));
        any_outside.push_back(outside(z.point(id, a, s), n.range(id, a, s)));
      }
    }
  }
  const z3::expr some = z3::mk_or(any_outside);
  const bool sound = !z.sat(which, &some);
  for (int o = 0; o < k.objects; ++o) {
    for (int a = 0; a < k.dims; ++a) {
      for (Side s : {Side::start, Side::end}) {
        const ObjectId id = n.object(static_cast<std::size_t>(o));
        const Range r = n.range(id, a, s);
        const std::string why = compare_range(z, which, z.point(id, a, s), r, sound);
        if (!why.empty()) {
          return "range of o" + std::to_string(o) + " axis " + std::to_string(a) +
                 (s == Side::start ? " start " : " end ") + r.to_string() + ": " + why;
        }
      }
    }
  }
  return "";
}

// The indices of `conflict` within `ids` (the ids the constraints `which` were given).
std::vector<int> indices_of(const std::vector<ConstraintId>& conflict,
                            const std::map<std::uint32_t, int>& index_of_id, bool* unknown) {
  std::vector<int> out;
  for (ConstraintId id : conflict) {
    auto it = index_of_id.find(id.value());
    if (it == index_of_id.end()) {
      *unknown = true;
    } else {
      out.push_back(it->second);
    }
  }
  return out;
}

// Empty when `conflict` (ids, mapped to constraint indices by `index_of_id`) is
// what AddResult promises: sorted, known ids of constraints that cannot all hold
// while, without any one of them, the rest can.
std::string judge_conflict(const Case& k, Oracle& z, const std::vector<ConstraintId>& conflict,
                           const std::map<std::uint32_t, int>& index_of_id) {
  bool unknown = false;
  const std::vector<int> which = indices_of(conflict, index_of_id, &unknown);
  if (unknown) return "the conflict names an id that is not in the network";
  if (which.empty()) return "the conflict is empty";
  if (!std::is_sorted(conflict.begin(), conflict.end()) ||
      std::adjacent_find(conflict.begin(), conflict.end()) != conflict.end()) {
    return "the conflict's ids are not sorted and distinct";
  }
  if (z.sat(which)) return "the conflict is consistent in z3:\n" + text_of(k, which);
  for (std::size_t i = 0; i < which.size(); ++i) {
    std::vector<int> rest = which;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
    if (!z.sat(rest)) {
      return "the conflict is not irreducible: without [" + std::to_string(which[i]) +
             "] it is still inconsistent in z3:\n" + text_of(k, which);
    }
  }
  return "";
}

// Empty when the library's `add_all` of `which` agrees with z3 on the answer and
// on every range; otherwise the first disagreement.
std::string disagreement(const Case& k, const std::vector<int>& which) {
  Oracle z(k);
  Network n = fresh(k);
  const bool lib = static_cast<bool>(n.add_all(pick(k, which)));
  const bool ora = z.sat(which);
  if (lib != ora) {
    return std::string("add_all says ") + (lib ? "consistent" : "inconsistent") + ", z3 says " +
           (ora ? "sat" : "unsat");
  }
  return lib ? compare_ranges(k, z, which, n) : "";
}

// The smallest subset (by greedy deletion) of `k` on which `disagreement` persists.
std::vector<int> minimise(const Case& k) {
  std::vector<int> which = all_of(k);
  for (std::size_t i = 0; i < which.size();) {
    std::vector<int> fewer = which;
    fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(i));
    if (!disagreement(k, fewer).empty()) {
      which = std::move(fewer);
    } else {
      ++i;
    }
  }
  return which;
}

int case_count() {
  if (const char* env = std::getenv("ARAPLUS_ORACLE_CASES")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return 1000;
}

// --- Tests --------------------------------------------------------------------

TEST(Oracle, TheAtomTableAndTheConvexRelations) {
  std::set<Atom> seen;
  for (const AtomSpec& s : atoms()) {
    seen.insert(s.atom);
    EXPECT_EQ(s.name, info(s.atom).short_name);
  }
  EXPECT_EQ(seen.size(), 13u);
  // 82 convex relations, the universal one among them; the library agrees.
  const auto& convex = convex_relations();
  EXPECT_EQ(convex.size(), 82u);
  EXPECT_TRUE(std::find(convex.begin(), convex.end(), Relation::all()) != convex.end());
  int library_convex = 0;
  for (std::uint16_t bits = 1; bits < (1u << 13); ++bits) {
    const Relation r = Relation::from_bits(bits);
    const bool mine = std::find(convex.begin(), convex.end(), r) != convex.end();
    EXPECT_EQ(r.is_convex(), mine) << r.to_string();
    library_convex += r.is_convex();
  }
  EXPECT_EQ(library_convex, 82);
}

// The oracle itself on the contract's examples of strictness.
TEST(Oracle, DecidesTheContractsExamples) {
  Network ids = fresh(Case{1, 2, {}});
  const ObjectId a = ids.object(0), b = ids.object(1);
  auto rel = [&](AxisRelation ar) {
    return Constraint{BoxRelation{a, b, {ar, {}, {}}}, std::nullopt};
  };
  const Range up_to_5 = Range::closed(Fixed(), fixed_from_int(5));
  Case k{1,
         2,
         {rel(AxisRelation::of(Atom::m)), rel(AxisRelation::of(Atom::b)),
          rel(AxisRelation::atom(Atom::b, {up_to_5, {}, {}}))}};
  Oracle z(k);
  EXPECT_FALSE(z.sat({0, 1}));  // `m` and `b`: A+ = B- and A+ < B-
  EXPECT_TRUE(z.sat({0, 2}));   // `m` and `b[0,5]`: a zero gap is allowed
  EXPECT_TRUE(z.sat({1, 2}));
  // Under `b[0,5]` alone, B- - A+ ranges over [0,5] exactly; A+'s range is unbounded.
  const z3::expr gap = z.point(b, 0, Side::start) - z.point(a, 0, Side::end);
  EXPECT_EQ(compare_range(z, {2}, gap, up_to_5), "");
  EXPECT_NE(compare_range(z, {2}, gap, Range::closed(Fixed(), fixed_from_int(4))), "");
  EXPECT_NE(compare_range(z, {2}, gap, {Limit::opened(Fixed()), Limit::closed(fixed_from_int(5))}),
            "");
  EXPECT_EQ(compare_range(z, {2}, z.point(a, 0, Side::end), Range::all()), "");
  EXPECT_NE(compare_range(z, {2}, z.point(a, 0, Side::end), Range::closed(Fixed(), Fixed())), "");
  // The network agrees on these three.
  for (auto [which, want] :
       {std::pair{std::vector<int>{0, 1}, false}, {{0, 2}, true}, {{1, 2}, true}}) {
    EXPECT_EQ(disagreement(k, which), "") << text_of(k, which);
    Network n = fresh(k);
    EXPECT_EQ(static_cast<bool>(n.add_all(pick(k, which))), want);
  }
}

// Found by the random test: a conflict found on the x axis ({At, Size}) must
// shrink to the At alone, which is inconsistent by itself on the y axis.
TEST(Oracle, ConflictIsIrreducibleAcrossAxes) {
  Network ids = fresh(Case{2, 1, {}});
  const ObjectId a = ids.object(0);
  const Fixed two = fixed_from_int(2), three = fixed_from_int(3), five = fixed_from_int(5);
  const Constraint size{SizeConstraint{a, {Range::point(three), Range::point(kOne)}}, std::nullopt};
  const Constraint at{
      AtConstraint{
          a, {Range::point(Fixed()), Range::point(five)}, {Range::point(two), Range::point(three)}},
      std::nullopt};
  const Case k{2, 1, {size, at}};
  Oracle z(k);
  for (bool batch : {true, false}) {
    Network n = fresh(k);
    AddResult r;
    if (batch) {
      r = n.add_all(k.cs);
    } else {
      ASSERT_TRUE(n.add(size));
      r = n.add(at);
    }
    ASSERT_FALSE(r);
    const ConstraintId at_id = r.ids().back();
    EXPECT_EQ(r.conflict(), std::vector<ConstraintId>{at_id});
    EXPECT_EQ(r.conflict_axis(), 1);
    std::map<std::uint32_t, int> index_of_id{{at_id.value(), 1}};
    if (batch) index_of_id[r.ids()[0].value()] = 0;
    if (!batch) index_of_id[n.constraints()[0].id.value()] = 0;
    EXPECT_EQ(judge_conflict(k, z, r.conflict(), index_of_id), "");
  }
}

TEST(Oracle, RandomNetworksAgreeWithZ3) {
  const int cases = case_count();
  Rng rng(20130611);
  const Network ids = fresh(Case{1, 6, {}});
  int consistent = 0, inconsistent = 0, rejected_adds = 0, accepted_adds = 0;
  int failures = 0;
  long queries = 0;
  std::map<int, int> by_dims;
  std::set<std::uint16_t> relations_used;
  int bounded_atoms = 0;
  std::map<std::string, int> slot_shapes;  // of the bound slots of bounded atoms
  int t = 0;  // the network's number, to reproduce it with ARAPLUS_ORACLE_CASES=t+1
  auto fail = [&](const Case& k, const std::string& what) {
    ++failures;
    std::ostringstream out;
    out << "network #" << t << ": " << what << "\n" << text_of(k, all_of(k));
    if (!disagreement(k, all_of(k)).empty()) {
      const std::vector<int> small = minimise(k);
      out << "minimised, where add_all still disagrees with z3 (" << disagreement(k, small)
          << "):\n"
          << text_of(k, small);
    }
    ADD_FAILURE() << out.str();
  };

  for (t = 0; t < cases && failures < 5; ++t) {
    const Case k = random_case(rng, ids);
    ++by_dims[k.dims];
    for (const Constraint& c : k.cs) {
      if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
        for (int a = 0; a < k.dims; ++a) {
          relations_used.insert(r->axes[a].relation.bits());
          bounded_atoms += r->axes[a].bounded;
          if (!r->axes[a].bounded) continue;
          const AtomSpec& atom = spec(r->axes[a].relation.atom());
          for (std::size_t g = 0; g < atom.slots.size(); ++g) {
            const Range& range = r->axes[a].slots[g];
            const Limit& lo = range.lo;
            const Limit& hi = range.hi;
            if (lo.infinite || hi.infinite) ++slot_shapes["infinite"];
            if (!lo.infinite && !hi.infinite) {
              ++slot_shapes[lo.open && hi.open     ? "open"
                            : !lo.open && !hi.open ? "closed"
                                                   : "half-open"];
              if (lo.value == hi.value) ++slot_shapes["equal ends"];
            }
            if (range.contains(Fixed()) && !(lo.infinite && hi.infinite)) ++slot_shapes["zero gap"];
          }
        }
      }
    }
    Oracle z(k);
    const std::vector<int> everything = all_of(k);

    // 1. All at once: the answer, the ranges, the conflict.
    Network whole = fresh(k);
    const std::vector<std::int64_t> empty_state = state(whole);
    const AddResult all = whole.add_all(k.cs);
    const bool ok = z.sat(everything);
    (ok ? consistent : inconsistent)++;
    if (static_cast<bool>(all) != ok) {
      fail(k, std::string("add_all says ") + (all ? "consistent" : "inconsistent") +
                  " but z3 says " + (ok ? "sat" : "unsat"));
      continue;
    }
    std::map<std::uint32_t, int> index_of_id;
    for (std::size_t i = 0; i < all.ids().size(); ++i) {
      index_of_id[all.ids()[i].value()] = static_cast<int>(i);
    }
    if (ok) {
      const std::string why = compare_ranges(k, z, everything, whole);
      if (!why.empty()) {
        fail(k, "after add_all, " + why);
        continue;
      }
    } else {
      const std::string why = judge_conflict(k, z, all.conflict(), index_of_id);
      if (!why.empty()) {
        fail(k, "add_all: " + why);
        continue;
      }
      if (state(whole) != empty_state || !whole.constraints().empty()) {
        fail(k, "a rejected add_all changed the network");
        continue;
      }
    }

    // 2. Shuffled: the same answer and the same distances, all at once and one by one.
    std::vector<int> order = everything;
    for (std::size_t i = order.size(); i > 1; --i) {
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
    }
    Network shuffled = fresh(k);
    const AddResult again = shuffled.add_all(pick(k, order));
    if (static_cast<bool>(again) != ok) {
      fail(k, "shuffling the constraints changes the answer of add_all");
      continue;
    }
    if (ok && distances(shuffled) != distances(whole)) {
      fail(k, "shuffling the constraints changes a bound");
      continue;
    }
    if (!ok) {
      std::map<std::uint32_t, int> shuffled_index;
      for (std::size_t i = 0; i < again.ids().size(); ++i) {
        shuffled_index[again.ids()[i].value()] = order[i];
      }
      const std::string why = judge_conflict(k, z, again.conflict(), shuffled_index);
      if (!why.empty()) {
        fail(k, "shuffled add_all: " + why);
        continue;
      }
    }
    if (ok) {
      Network one_by_one = fresh(k);
      bool all_kept = true;
      for (int i : order) all_kept = all_kept && static_cast<bool>(one_by_one.add(k.cs[i]));
      if (!all_kept || distances(one_by_one) != distances(whole)) {
        fail(k, "adding a consistent network's constraints one by one in another order differs");
        continue;
      }
    }

    // 3. One by one, skipping the rejected: each answer as z3's, a rejection changes
    // nothing, and the network goes on as one that never saw the rejected constraint.
    Network inc = fresh(k);
    Network shadow = fresh(k);  // gets only the accepted constraints
    std::vector<int> kept;
    std::map<std::uint32_t, int> inc_index;
    std::string why;
    for (int i : everything) {
      const std::vector<std::int64_t> before = state(inc);
      std::vector<int> with = kept;
      with.push_back(i);
      const bool expect = z.sat(with);
      const AddResult r = inc.add(k.cs[i]);
      inc_index[r.ids()[0].value()] = i;
      if (static_cast<bool>(r) != expect) {
        why = "add of [" + std::to_string(i) + "] says " + (r ? "consistent" : "inconsistent") +
              " but z3 says " + (expect ? "sat" : "unsat") + " with the kept\n" + text_of(k, kept);
        break;
      }
      if (r) {
        ++accepted_adds;
        kept.push_back(i);
        if (!shadow.add(k.cs[i])) {
          why = "the shadow network rejects [" + std::to_string(i) + "]";
          break;
        }
      } else {
        ++rejected_adds;
        if (state(inc) != before || inc.constraints().size() != kept.size()) {
          why = "the rejected add of [" + std::to_string(i) + "] changed the network";
          break;
        }
        why = judge_conflict(k, z, r.conflict(), inc_index);
        if (!why.empty()) {
          why = "add of [" + std::to_string(i) + "]: " + why;
          break;
        }
        const auto& ids_named = r.conflict();
        if (std::find(ids_named.begin(), ids_named.end(), r.ids()[0]) == ids_named.end()) {
          why = "the conflict of the rejected add of [" + std::to_string(i) + "] does not name it";
          break;
        }
        Network copy = shadow;
        if (copy.add(k.cs[i])) {
          why = "the shadow network accepts the rejected [" + std::to_string(i) + "]";
          break;
        }
      }
      if (distances(inc) != distances(shadow)) {
        why = "after [" + std::to_string(i) +
              "], the network differs from one that never saw the rejected";
        break;
      }
    }
    if (why.empty()) {
      Network rebuilt = fresh(k);
      if (!rebuilt.add_all(pick(k, kept)) || distances(rebuilt) != distances(inc)) {
        why = "add_all of the kept constraints differs from adding them one by one";
      } else if (!ok) {
        why = compare_ranges(k, z, kept, inc);
        if (!why.empty()) why = "after adding one by one, " + why + "\nkept:\n" + text_of(k, kept);
      } else if (distances(inc) != distances(whole)) {
        why = "adding one by one differs from add_all";
      }
    }
    if (!why.empty()) fail(k, why);
    queries += z.queries;
  }

  const int total = consistent + inconsistent;
  std::cout << "[ oracle   ] " << total << " networks (1-D " << by_dims[1] << ", 2-D " << by_dims[2]
            << ", 3-D " << by_dims[3] << "): " << consistent << " consistent, " << inconsistent
            << " inconsistent; one by one " << accepted_adds << " accepted, " << rejected_adds
            << " rejected; " << relations_used.size() << " distinct relations, " << bounded_atoms
            << " bounded atoms; " << queries << " z3 queries\n";
  std::cout << "[ oracle   ] bound slots:";
  const char* separator = " ";
  for (const auto& [shape, count] : slot_shapes) {
    std::cout << separator << count << " " << shape;
    separator = ", ";
  }
  std::cout << "\n";
  RecordProperty("consistent", consistent);
  RecordProperty("inconsistent", inconsistent);
  EXPECT_EQ(failures, 0);
  ASSERT_GT(total, 0);
  EXPECT_GE(4 * consistent, total) << "too few consistent networks";
  EXPECT_GE(4 * inconsistent, total) << "too few inconsistent networks";
  if (cases >= 1000) {
    EXPECT_EQ(relations_used.size(), 82u) << "not every convex relation occurred";
    for (const char* shape :
         {"open", "closed", "half-open", "infinite", "equal ends", "zero gap"}) {
      EXPECT_GE(slot_shapes[shape], 50) << "too few bound slots " << shape;
    }
  }
}

// --- Disjunctions (issue 10) ----------------------------------------------------
//
// Random problems with non-convex sets, bounded disjuncts, sets of box atoms
// across axes and `apart`, written as `.ara` text, read and decided by search;
// z3 gets each constraint as a disjunction of its atoms' point relations over
// the reals (strict kept strict), written here from the atom table, not from
// the reader's expansion.

// One statement of a disjunctive case: its text and its meaning in z3, over the
// points `p[object][axis][side]`.
struct Statement {
  std::string text;
  std::function<z3::expr(const std::vector<std::array<std::array<z3::expr, 2>, 3>>&)> meaning;
};

struct DisjunctiveCase {
  int dims = 2;
  int objects = 2;
  std::vector<Statement> statements;  // line i + 2 (line 1 is `dimensions`)
  std::string text() const {
    std::string out = "dimensions " + std::to_string(dims) + "\n";
    for (const Statement& s : statements) out += s.text + "\n";
    return out;
  }
};

using Points = std::vector<std::array<std::array<z3::expr, 2>, 3>>;

z3::expr num_of(Fixed v) { return z3ctx().real_val(static_cast<int64_t>(v.millionths())); }

z3::expr within_range(const z3::expr& x, const Range& r) {
  z3::expr e = z3ctx().bool_val(true);
  if (!r.lo.infinite) e = e && (r.lo.open ? x > num_of(r.lo.value) : x >= num_of(r.lo.value));
  if (!r.hi.infinite) e = e && (r.hi.open ? x < num_of(r.hi.value) : x <= num_of(r.hi.value));
  return e;
}

// An atom on one axis between the endpoints `q` (A-, A+, B-, B+): with bounds,
// its equalities and slots; without, its point relations.
z3::expr atom_holds(const AtomSpec& s, const std::array<z3::expr, 4>& q,
                    const std::array<Range, 3>* slots) {
  z3::expr e = z3ctx().bool_val(true);
  if (slots) {
    for (const Gap& g : s.equal) e = e && (q[g.from] == q[g.to]);
    for (std::size_t k = 0; k < s.slots.size(); ++k)
      e = e && within_range(q[s.slots[k].to] - q[s.slots[k].from], (*slots)[k]);
    return e;
  }
  for (const PointRel& pr : s.rels)
    e = e && (pr.op == '<' ? q[pr.x] < q[pr.y] : q[pr.x] == q[pr.y]);
  return e;
}

// One element of an axis set: an atom, bounded or not.
struct AxisAtom {
  const AtomSpec* atom;
  bool bounded = false;
  std::array<Range, 3> slots{};
};

std::string text_of(const AxisAtom& a) {
  std::string out = a.atom->name;
  if (a.bounded) {
    for (std::size_t k = 0; k < a.atom->slots.size(); ++k) out += a.slots[k].to_string();
  }
  return out;
}

// A random axis relation as text and meaning: `*`, an atom (maybe bounded), or
// a set of 2 to 6 atoms, some bounded.
struct AxisChoice {
  std::string text;
  std::vector<AxisAtom> atoms;  // empty: `*`
};

AxisChoice random_axis_choice(Rng& rng, bool star_allowed) {
  AxisChoice c;
  if (star_allowed && rng.chance(30)) {
    c.text = "*";
    return c;
  }
  const int n = rng.chance(25) ? 1 : rng.between(2, 6);
  for (int i = 0; i < n; ++i) {
    AxisAtom a{&atoms()[rng.below(13)]};
    if (!a.atom->slots.empty() && rng.chance(20)) {
      a.bounded = true;
      for (std::size_t k = 0; k < a.atom->slots.size(); ++k) a.slots[k] = random_gap(rng);
    }
    c.atoms.push_back(a);
  }
  if (n == 1) {
    c.text = text_of(c.atoms[0]);
  } else {
    c.text = "{";
    for (int i = 0; i < n; ++i) c.text += (i ? ", " : "") + text_of(c.atoms[i]);
    c.text += "}";
  }
  return c;
}

z3::expr axis_holds(const AxisChoice& c, const std::array<z3::expr, 4>& q) {
  if (c.atoms.empty()) return z3ctx().bool_val(true);
  z3::expr_vector any(z3ctx());
  for (const AxisAtom& a : c.atoms)
    any.push_back(atom_holds(*a.atom, q, a.bounded ? &a.slots : nullptr));
  return z3::mk_or(any);
}

std::array<z3::expr, 4> ends(const Points& p, int a, int b, int axis) {
  return {p[a][axis][0], p[a][axis][1], p[b][axis][0], p[b][axis][1]};
}

DisjunctiveCase random_disjunctive_case(Rng& rng) {
  DisjunctiveCase k;
  k.dims = rng.between(1, 3);
  k.objects = rng.between(2, 5);
  const int dims = k.dims;
  // Objects inside a container [0, W]^D, so that apart and sizes make it tight.
  const int width = rng.between(3, 9);
  for (int o = 0; o < k.objects; ++o) {
    std::string name = object_name(o);
    std::string at = name + " At";
    for (int e = 0; e < 2; ++e) {
      for (int a = 0; a < dims; ++a) {
        at += e == 0 ? "[0,inf)" : "(-inf," + std::to_string(width) + "]";
      }
    }
    k.statements.push_back({at, [o, dims, width](const Points& p) {
                              z3::expr e = z3ctx().bool_val(true);
                              for (int a = 0; a < dims; ++a)
                                e = e && p[o][a][0] >= 0 &&
                                    p[o][a][1] <= num_of(fixed_from_int(width));
                              return e;
                            }});
    if (rng.chance(70)) {
      std::string size = name + " Size";
      std::vector<Range> lengths;
      for (int a = 0; a < dims; ++a) {
        lengths.push_back(rng.chance(20) ? random_range(rng, 1, 4)
                                         : Range::closed(fixed_from_int(rng.between(1, 3)),
                                                         fixed_from_int(rng.between(3, 4))));
        size += lengths.back().to_string();
      }
      k.statements.push_back({size, [o, lengths](const Points& p) {
                                z3::expr e = z3ctx().bool_val(true);
                                for (std::size_t a = 0; a < lengths.size(); ++a)
                                  e = e && within_range(p[o][a][1] - p[o][a][0], lengths[a]);
                                return e;
                              }});
    }
  }
  const int relations = rng.between(1, 2 * k.objects);
  for (int i = 0; i < relations; ++i) {
    const int a = rng.below(k.objects);
    int b = rng.below(k.objects - 1);
    if (b >= a) ++b;
    const std::string A = object_name(a), B = object_name(b);
    const int kind = rng.below(100);
    if (kind < 30) {  // apart, apart[d]
      const bool gap = rng.chance(50);
      const Fixed d = rng.chance(20) ? kHalf : fixed_from_int(rng.between(0, 2));
      k.statements.push_back(
          {A + " apart" + (gap ? "[" + d.to_string() + "]" : std::string()) + " " + B,
           [a, b, dims, gap, d](const Points& p) {
             z3::expr_vector any(z3ctx());
             const z3::expr g = gap ? num_of(d) : z3ctx().real_val(0);
             for (int x = 0; x < dims; ++x) {
               any.push_back(p[b][x][0] - p[a][x][1] >= g);
               any.push_back(p[a][x][0] - p[b][x][1] >= g);
             }
             return z3::mk_or(any);
           }});
    } else if (kind < 75) {  // one relation per axis, sets on some
      std::vector<AxisChoice> axes;
      std::string text = A + " <";
      for (int x = 0; x < dims; ++x) {
        axes.push_back(random_axis_choice(rng, true));
        text += (x ? ", " : "") + axes.back().text;
      }
      text += "> " + B;
      k.statements.push_back({text, [a, b, axes](const Points& p) {
                                z3::expr e = z3ctx().bool_val(true);
                                for (std::size_t x = 0; x < axes.size(); ++x)
                                  e = e && axis_holds(axes[x], ends(p, a, b, static_cast<int>(x)));
                                return e;
                              }});
    } else {  // a set of box atoms across axes: {<r1, *>, <*, r2>, ...}
      const int n = rng.between(2, 4);
      std::vector<std::vector<AxisChoice>> elements;
      std::string text = A + " {";
      for (int i2 = 0; i2 < n; ++i2) {
        std::vector<AxisChoice> e;
        text += i2 ? ", " : "";
        text += dims == 1 ? "" : "<";
        for (int x = 0; x < dims; ++x) {
          AxisChoice c = dims == 1 ? AxisChoice{} : random_axis_choice(rng, true);
          if (dims == 1) {  // in 1-D the elements are atoms
            AxisAtom at{&atoms()[rng.below(13)]};
            if (!at.atom->slots.empty() && rng.chance(25)) {
              at.bounded = true;
              for (std::size_t s = 0; s < at.atom->slots.size(); ++s) at.slots[s] = random_gap(rng);
            }
            c.atoms.push_back(at);
            c.text = text_of(at);
          }
          text += (x ? ", " : "") + c.text;
          e.push_back(c);
        }
        text += dims == 1 ? "" : ">";
        elements.push_back(e);
      }
      text += "} " + B;
      k.statements.push_back({text, [a, b, elements](const Points& p) {
                                z3::expr_vector any(z3ctx());
                                for (const auto& e : elements) {
                                  z3::expr all = z3ctx().bool_val(true);
                                  for (std::size_t x = 0; x < e.size(); ++x)
                                    all =
                                        all && axis_holds(e[x], ends(p, a, b, static_cast<int>(x)));
                                  any.push_back(all);
                                }
                                return z3::mk_or(any);
                              }});
    }
  }
  return k;
}

// z3 on a disjunctive case: every statement under its own indicator.
class DisjunctiveOracle {
 public:
  explicit DisjunctiveOracle(const DisjunctiveCase& k)
      : solver_(z3ctx(), z3::solver::simple()), indicators_(z3ctx()) {
    z3::context& c = z3ctx();
    for (int o = 0; o < k.objects; ++o) {
      std::array<std::array<z3::expr, 2>, 3> box{{{c.real_val(0), c.real_val(0)},
                                                  {c.real_val(0), c.real_val(0)},
                                                  {c.real_val(0), c.real_val(0)}}};
      for (int a = 0; a < k.dims; ++a) {
        for (int s = 0; s < 2; ++s) {
          box[a][s] =
              c.real_const((object_name(o) + "_" + std::to_string(a) + std::to_string(s)).c_str());
        }
        solver_.add(box[a][0] < box[a][1]);
      }
      points_.push_back(box);
    }
    for (std::size_t i = 0; i < k.statements.size(); ++i) {
      const z3::expr b = c.bool_const(("s" + std::to_string(i)).c_str());
      indicators_.push_back(b);
      solver_.add(z3::implies(b, k.statements[i].meaning(points_)));
    }
  }
  bool sat(const std::vector<std::size_t>& which) {
    z3::expr_vector assume(z3ctx());
    for (std::size_t i : which) assume.push_back(indicators_[static_cast<unsigned>(i)]);
    const z3::check_result r = solver_.check(assume);
    if (r == z3::unknown) throw std::runtime_error("z3 answered unknown");
    return r == z3::sat;
  }
  // Whether every statement and `extra` hold together.
  bool sat_with(const z3::expr& extra) {
    solver_.push();
    solver_.add(extra);
    z3::expr_vector assume(z3ctx());
    for (unsigned i = 0; i < indicators_.size(); ++i) assume.push_back(indicators_[i]);
    const z3::check_result r = solver_.check(assume);
    solver_.pop();
    if (r == z3::unknown) throw std::runtime_error("z3 answered unknown");
    return r == z3::sat;
  }
  const z3::expr& point(std::size_t o, int a, int side) const { return points_[o][a][side]; }

  // Empty when `r` is exactly the range z3 admits for point (o, a, side).
  std::string compare_hull(std::size_t o, int a, int side, const Range& r) {
    const z3::expr& x = point(o, a, side);
    const z3::expr tenth = z3ctx().real_val(1, 10);  // 1e-7 units: inputs are on a 1e-6 grid
    const z3::expr far = num_of(fixed_from_int(1000000));
    auto want = [&](bool yes, const z3::expr& q, const char* what) -> std::string {
      return sat_with(q) == yes ? "" : std::string(what) + (yes ? " is unsat" : " is sat");
    };
    std::string why;
    if (r.hi.infinite) {
      why += want(true, x > far, "x > far");
    } else {
      const z3::expr c = num_of(r.hi.value);
      why += r.hi.open ? want(false, x >= c, "x >= hi") + want(true, x > c - tenth, "x > hi - e")
                       : want(false, x > c, "x > hi") + want(true, x == c, "x = hi");
    }
    if (r.lo.infinite) {
      why += want(true, x < -far, "x < -far");
    } else {
      const z3::expr c = num_of(r.lo.value);
      why += r.lo.open ? want(false, x <= c, "x <= lo") + want(true, x < c + tenth, "x < lo + e")
                       : want(false, x < c, "x < lo") + want(true, x == c, "x = lo");
    }
    return why;
  }

  // Whether statement i holds at the placement.
  bool holds(const DisjunctiveCase& k, std::size_t i, const std::vector<Box>& boxes) {
    z3::solver s(z3ctx());
    for (std::size_t o = 0; o < boxes.size(); ++o) {
      for (int a = 0; a < k.dims; ++a) {
        s.add(points_[o][a][0] == num_of(boxes[o].start[a]));
        s.add(points_[o][a][1] == num_of(boxes[o].end[a]));
      }
    }
    s.add(k.statements[i].meaning(points_));
    return s.check() == z3::sat;
  }

 private:
  z3::solver solver_;
  Points points_;
  z3::expr_vector indicators_;
};

TEST(Oracle, DisjunctiveNetworksAgreeWithZ3) {
  const int cases = case_count();
  Rng rng(0xd15u);
  int consistent = 0, inconsistent = 0, disjunctive = 0, hulls = 0;
  SearchStats total;
  for (int n = 0; n < cases; ++n) {
    const DisjunctiveCase k = random_disjunctive_case(rng);
    const std::string text = k.text();
    SCOPED_TRACE(text);
    const Problem p = read_problem(text, "case.ara");
    disjunctive += !p.disjunctions.empty();
    DisjunctiveOracle z(k);
    std::vector<std::size_t> all(k.statements.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    const SearchResult r = search(p);
    total += r.stats;
    ASSERT_EQ(r.consistent, z.sat(all)) << "case " << n;
    // Forward checking without learning, and plain chronological backtracking,
    // give the same verdict.
    ASSERT_EQ(search(p, SearchOptions{.learning = false}).consistent, r.consistent);
    ASSERT_EQ(search(p, SearchOptions{.forward_checking = false}).consistent, r.consistent);
    if (r.consistent) {
      ++consistent;
      const Problem s = scenario_problem(p, r.scenario);
      Network net = s.network();
      ASSERT_TRUE(net.add_all(s.constraints));
      const Solution sol = araplus::solve(net, Method::centered);
      if (consistent % 5 == 1) {  // the hull over all scenarios is z3's optimum, end by end
        SearchStats hs;
        const std::vector<BoxRanges> h = hull(p, &hs);
        total += hs;
        ++hulls;
        for (std::size_t o = 0; o < p.names.size(); ++o) {
          for (int a = 0; a < k.dims; ++a) {
            for (int side = 0; side < 2; ++side) {
              ASSERT_EQ(z.compare_hull(o, a, side, h[o][a][side]), "")
                  << p.names[o] << " axis " << a << " side " << side << " hull "
                  << h[o][a][side].to_string();
            }
          }
        }
      }
      if (!sol.exact) continue;  // an unattainable strict bound: noted, not a placement
      for (std::size_t i = 0; i < k.statements.size(); ++i) {
        ASSERT_TRUE(z.holds(k, i, sol.boxes)) << "line " << i + 2 << " fails at the placement";
      }
    } else {
      ++inconsistent;
      const std::vector<ConstraintRef> conflict = irreducible_conflict(p);
      std::vector<std::size_t> which;
      for (const ConstraintRef& c : conflict)
        which.push_back(static_cast<std::size_t>(line_of(p, c) - 2));
      ASSERT_FALSE(z.sat(which)) << "the conflict holds in z3";
      for (std::size_t drop = 0; drop < which.size(); ++drop) {
        std::vector<std::size_t> fewer = which;
        fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(drop));
        ASSERT_TRUE(z.sat(fewer)) << "the conflict is not irreducible without line "
                                  << which[drop] + 2;
      }
    }
  }
  std::cout << cases << " disjunctive cases: " << consistent << " consistent, " << inconsistent
            << " inconsistent, " << disjunctive << " with disjunctions; " << total.nodes
            << " nodes, " << total.backtracks << " backtracks, " << total.backjumps
            << " backjumps, " << total.nogoods << " nogoods, " << total.pruned << " pruned, "
            << total.forced << " forced; " << hulls << " hulls\n";
  EXPECT_GT(consistent, cases / 10);
  EXPECT_GT(inconsistent, cases / 10);
  EXPECT_GT(disjunctive, cases / 2);
}

}  // namespace
