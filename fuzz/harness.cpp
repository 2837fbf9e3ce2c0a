// SPDX-License-Identifier: MIT
#include "harness.h"

#include <array>
#include <string>
#include <variant>

#include "araplus/relation.h"

namespace fuzz {

using araplus::Atom;
using araplus::AxisRelation;
using araplus::Constraint;
using araplus::Fixed;
using araplus::Limit;
using araplus::Range;
using araplus::Relation;

Fixed number(Bytes& in) {
  const std::uint8_t kind = in.byte();
  if (kind < 0xc0) return Fixed(static_cast<int>(in.below(41)) - 20);
  if (kind < 0xe0) return Fixed::from_millionths(static_cast<int>(in.byte()) - 128);
  // Near the limit of a number (1e9), where sums leave the exact range.
  const std::int64_t edge = 1'000'000'000LL * araplus::kScale - in.below(4);
  return Fixed::from_millionths(in.flag() ? edge : -edge);
}

Range range(Bytes& in, bool gap) {
  const std::uint8_t shape = in.byte();
  Range r;
  Fixed lo = number(in);
  if (gap && lo < Fixed()) lo = -lo;
  // Mostly lo <= hi; shape bit 4 lets the fuzzer try an empty range.
  Fixed width = number(in);
  if (!(shape & 16) && width < Fixed()) width = -width;
  if (!(shape & 1)) r.lo = (shape & 2) ? Limit::opened(lo) : Limit::closed(lo);
  if (!(shape & 4)) r.hi = (shape & 8) ? Limit::opened(lo + width) : Limit::closed(lo + width);
  return r;
}

namespace {

AxisRelation axis_relation(Bytes& in) {
  const std::uint8_t shape = in.byte();
  if (shape & 1) {  // an atom with explicit bounds on its slots
    const auto a = static_cast<Atom>(in.below(araplus::kAtomCount));
    std::array<Range, 3> slots{};
    for (Range& s : slots) s = range(in, true);
    return AxisRelation::atom(a, slots);
  }
  const auto bits = static_cast<std::uint16_t>(in.byte() | (in.byte() << 8));
  Relation r = Relation::from_bits(bits);
  // Mostly convex, as a file must be; sometimes as drawn (refused when not convex).
  if (!(shape & 2)) r = r.convex_closure();
  if (r.empty()) r = Relation::all();
  return AxisRelation::of(r);
}

}  // namespace

Constraint constraint(Bytes& in, const std::vector<araplus::ObjectId>& ids, int dimensions) {
  const auto pick = [&] { return ids[in.below(static_cast<unsigned>(ids.size()))]; };
  switch (in.below(3)) {
    case 0: {
      const araplus::ObjectId a = pick();
      araplus::BoxRelation r{a, pick(), {}};
      for (int k = 0; k < dimensions; ++k) r.axes[k] = axis_relation(in);
      return Constraint{r, std::nullopt};
    }
    case 1: {
      araplus::SizeConstraint s{pick(), {}};
      for (int k = 0; k < dimensions; ++k) s.length[k] = range(in, true);
      return Constraint{s, std::nullopt};
    }
    default: {
      araplus::AtConstraint at{pick(), {}, {}};
      for (int k = 0; k < dimensions; ++k) {
        at.start[k] = range(in, false);
        at.end[k] = range(in, false);
      }
      return Constraint{at, std::nullopt};
    }
  }
}

araplus::Problem problem(Bytes& in, std::size_t max_objects, std::size_t max_constraints) {
  araplus::Problem p;
  p.dimensions = 1 + static_cast<int>(in.below(3));
  const std::size_t n = 1 + in.below(static_cast<unsigned>(max_objects));
  std::vector<araplus::ObjectId> ids;
  for (std::size_t i = 0; i < n; ++i) {
    std::string name = "O";  // appended, not `"O" + ...`: GCC 12 warns -Wrestrict there
    name += std::to_string(i);
    ids.push_back(p.object(name));
    p.fixed[i] = (in.byte() & 7) == 0;
  }
  const std::size_t m = in.below(static_cast<unsigned>(max_constraints) + 1);
  for (std::size_t k = 0; k < m && !in.empty(); ++k) {
    p.constraints.push_back(constraint(in, ids, p.dimensions));
  }
  return p;
}

std::string to_ara(const araplus::Problem& p) {
  std::string out = "dimensions " + std::to_string(p.dimensions) + "\nobjects ";
  for (std::size_t i = 0; i < p.names.size(); ++i) out += (i ? ", " : "") + p.names[i];
  out += "\n";
  const auto name = [&](araplus::ObjectId o) { return p.names[o.index()]; };
  for (const Constraint& c : p.constraints) {
    if (const auto* r = std::get_if<araplus::BoxRelation>(&c.what)) {
      out += name(r->a) + " <";
      for (int a = 0; a < p.dimensions; ++a) {
        const AxisRelation& x = r->axes[a];
        out += a ? ", " : "";
        if (!x.bounded) {
          out += x.relation.to_string();
          continue;
        }
        out += std::string(araplus::to_string(x.relation.atom()));
        for (int k = 0; k < araplus::info(x.relation.atom()).slot_count; ++k) {
          out += x.slots[k].to_string();
        }
      }
      out += "> " + name(r->b) + "\n";
    } else if (const auto* s = std::get_if<araplus::SizeConstraint>(&c.what)) {
      out += name(s->object) + " Size";
      for (int a = 0; a < p.dimensions; ++a) out += s->length[a].to_string();
      out += "\n";
    } else if (const auto* at = std::get_if<araplus::AtConstraint>(&c.what)) {
      out += name(at->object) + " At";
      for (int a = 0; a < p.dimensions; ++a) out += at->start[a].to_string();
      for (int a = 0; a < p.dimensions; ++a) out += at->end[a].to_string();
      out += "\n";
    }
  }
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (p.fixed[i]) out += p.names[i] + " fixed\n";
  }
  return out;
}

// --- The evaluator ----------------------------------------------------------------

bool contains(const Range& r, Fixed x) {
  const bool above = r.lo.infinite || (r.lo.open ? r.lo.value < x : r.lo.value <= x);
  const bool below = r.hi.infinite || (r.hi.open ? x < r.hi.value : x <= r.hi.value);
  return above && below;
}

Atom atom_of(Fixed a1, Fixed a2, Fixed b1, Fixed b2) {
  if (a2 < b1) return Atom::b;
  if (a2 == b1) return Atom::m;
  if (b2 < a1) return Atom::bi;
  if (b2 == a1) return Atom::mi;
  if (a1 == b1) return a2 == b2 ? Atom::eq : (a2 < b2 ? Atom::s : Atom::si);
  if (a2 == b2) return a1 > b1 ? Atom::f : Atom::fi;
  if (a1 < b1) return a2 < b2 ? Atom::o : Atom::di;
  return a2 < b2 ? Atom::d : Atom::oi;
}

namespace {

// The gaps that the bound slots of `a` bound, in the contract's order
// (docs/ara-format.md, "Atomic relations and their bound slots").
std::vector<Fixed> slot_gaps(Atom a, Fixed a1, Fixed a2, Fixed b1, Fixed b2) {
  switch (a) {
    case Atom::b:
      return {b1 - a2};
    case Atom::bi:
      return {a1 - b2};
    case Atom::o:
      return {b1 - a1, a2 - b1, b2 - a2};
    case Atom::oi:
      return {a1 - b1, b2 - a1, a2 - b2};
    case Atom::s:
      return {b2 - a2};
    case Atom::si:
      return {a2 - b2};
    case Atom::d:
      return {a1 - b1, b2 - a2};
    case Atom::di:
      return {b1 - a1, a2 - b2};
    case Atom::f:
      return {a1 - b1};
    case Atom::fi:
      return {b1 - a1};
    default:
      return {};  // m, mi, eq
  }
}

// The point equalities of `a` (`m`: `A+ = B-`) hold.
bool equalities(Atom a, Fixed a1, Fixed a2, Fixed b1, Fixed b2) {
  switch (a) {
    case Atom::m:
      return a2 == b1;
    case Atom::mi:
      return b2 == a1;
    case Atom::s:
    case Atom::si:
      return a1 == b1;
    case Atom::f:
    case Atom::fi:
      return a2 == b2;
    case Atom::eq:
      return a1 == b1 && a2 == b2;
    default:
      return true;
  }
}

// An unbounded relation holds when the atom of the intervals is one of it. An
// atom with bounds is its point equalities and its slots' gaps, each in its
// range: explicit bounds replace the strict defaults (`b[0,5]` allows touching,
// which is the atom `m`).
std::string axis_violation(const AxisRelation& r, Fixed a1, Fixed a2, Fixed b1, Fixed b2) {
  if (!r.bounded) {
    const Atom at = atom_of(a1, a2, b1, b2);
    if (r.relation.contains(at)) return {};
    return "the atom is " + std::string(araplus::to_string(at)) + ", not in " +
           r.relation.to_string();
  }
  const Atom at = r.relation.atom();
  if (!equalities(at, a1, a2, b1, b2)) {
    return "the equalities of " + std::string(araplus::to_string(at)) + " do not hold";
  }
  const std::vector<Fixed> gaps = slot_gaps(at, a1, a2, b1, b2);
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    if (!contains(r.slots[k], gaps[k])) {
      return "slot " + std::to_string(k) + " gap " + gaps[k].to_string() + " not in " +
             r.slots[k].to_string();
    }
  }
  return {};
}

}  // namespace

std::string violation(const Constraint& c, const std::vector<araplus::Box>& boxes, int dimensions) {
  const auto box = [&](araplus::ObjectId o) -> const araplus::Box& { return boxes[o.index()]; };
  for (const araplus::Box& b : boxes) {
    for (int a = 0; a < dimensions; ++a) {
      if (!(b.start[a] < b.end[a])) return "an interval without positive length";
    }
  }
  const std::string axis = " on axis ";
  if (const auto* r = std::get_if<araplus::BoxRelation>(&c.what)) {
    for (int a = 0; a < dimensions; ++a) {
      const std::string why = axis_violation(r->axes[a], box(r->a).start[a], box(r->a).end[a],
                                             box(r->b).start[a], box(r->b).end[a]);
      if (!why.empty()) return why + axis + std::to_string(a);
    }
  } else if (const auto* s = std::get_if<araplus::SizeConstraint>(&c.what)) {
    for (int a = 0; a < dimensions; ++a) {
      if (!contains(s->length[a], box(s->object).end[a] - box(s->object).start[a])) {
        return "a length outside its Size" + axis + std::to_string(a);
      }
    }
  } else if (const auto* at = std::get_if<araplus::AtConstraint>(&c.what)) {
    for (int a = 0; a < dimensions; ++a) {
      if (!contains(at->start[a], box(at->object).start[a]) ||
          !contains(at->end[a], box(at->object).end[a])) {
        return "a corner outside its At" + axis + std::to_string(a);
      }
    }
  }
  return {};
}

std::string first_violation(const std::vector<Constraint>& cs,
                            const std::vector<araplus::Box>& boxes, int dimensions) {
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const std::string why = violation(cs[k], boxes, dimensions);
    if (!why.empty()) return "constraint " + std::to_string(k) + ": " + why;
  }
  return {};
}

// --- Networks built afresh --------------------------------------------------------

std::vector<Range> bounds(const araplus::Network& net) {
  std::vector<Range> out;
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    for (int a = 0; a < net.dimensions(); ++a) {
      for (araplus::Side s : {araplus::Side::start, araplus::Side::end}) {
        out.push_back(net.range(net.object(i), a, s));
      }
    }
  }
  return out;
}

bool consistent(const araplus::Problem& p, const std::vector<Constraint>& cs) {
  araplus::Network net = p.network();
  return static_cast<bool>(net.add_all(cs));
}

void check_irreducible(const araplus::Problem& p, const std::vector<Constraint>& cs,
                       const char* what) {
  FUZZ_CHECK(!cs.empty(), std::string(what) + ": an empty conflict");
  FUZZ_CHECK(!consistent(p, cs), std::string(what) + ": a conflict that is consistent");
  for (std::size_t k = 0; k < cs.size(); ++k) {
    std::vector<Constraint> rest = cs;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
    FUZZ_CHECK(consistent(p, rest), std::string(what) + ": a conflict still inconsistent without " +
                                        "member " + std::to_string(k));
  }
}

std::string text(const std::vector<Range>& bounds) {
  std::string out;
  for (const Range& r : bounds) out += r.to_string() + " ";
  return out;
}

}  // namespace fuzz
