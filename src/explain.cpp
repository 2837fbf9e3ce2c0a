// SPDX-License-Identifier: MIT
#include "araplus/explain.h"

namespace araplus {
namespace {

// How an atom reads on an axis: on x "left of", on y "below", as in a table's frame.
std::string phrase(Atom a, int axis) {
  switch (a) {
    case Atom::b:
      return axis == 0 ? "is left of" : axis == 1 ? "is below" : "is beneath";
    case Atom::bi:
      return axis == 0 ? "is right of" : axis == 1 ? "is above" : "is on top of, apart from,";
    case Atom::m:
      return "meets (ends where it starts)";
    case Atom::mi:
      return "is met by (starts where it ends)";
    case Atom::o:
      return "overlaps the start of";
    case Atom::oi:
      return "overlaps the end of";
    case Atom::s:
      return "starts with and ends inside";
    case Atom::si:
      return "starts with and extends past";
    case Atom::d:
      return "lies strictly inside";
    case Atom::di:
      return "strictly contains";
    case Atom::f:
      return "ends with and starts inside";
    case Atom::fi:
      return "ends with and starts before";
    case Atom::eq:
      return "coincides with";
  }
  return "";
}

std::string endpoint(Endpoint e, const std::string& a, const std::string& b, int axis) {
  const std::string x(1, axis_name(axis));
  switch (e) {
    case Endpoint::a_start:
      return a + "." + x + "-";
    case Endpoint::a_end:
      return a + "." + x + "+";
    case Endpoint::b_start:
      return b + "." + x + "-";
    case Endpoint::b_end:
      return b + "." + x + "+";
  }
  return "";
}

std::string corner(const std::array<Range, kMaxDimensions>& c, int dims) {
  bool exact = true;
  for (int a = 0; a < dims; ++a) exact = exact && !c[a].lo.infinite && c[a].lo == c[a].hi;
  std::string s = "(";
  for (int a = 0; a < dims; ++a) {
    if (a) s += ", ";
    s += exact ? format_fixed(c[a].lo.value)
               : std::string(1, axis_name(a)) + " in " + c[a].to_string();
  }
  return s + ")";
}

}  // namespace

char axis_name(int a) { return "xyz"[a]; }

std::string explain(const Constraint& c, std::span<const std::string> names, int dims) {
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    const std::string& a = names[r->a.index()];
    const std::string& b = names[r->b.index()];
    std::string s;
    for (int k = 0; k < dims; ++k) {
      const AxisRelation& ar = r->axes[k];
      if (ar.relation.is_universal()) continue;
      if (!s.empty()) s += "; ";
      s += "on " + std::string(1, axis_name(k)) + ", " + a + " ";
      if (ar.relation.is_atomic()) {
        s += phrase(ar.relation.atom(), k) + " " + b;
        if (ar.bounded) {
          const AtomInfo& atom = info(ar.relation.atom());
          for (int i = 0; i < atom.slot_count; ++i) {
            s += i ? ", " : " with ";
            s += endpoint(atom.slots[i].to, a, b, k) + " - " +
                 endpoint(atom.slots[i].from, a, b, k) + " in " + ar.slots[i].to_string();
          }
        }
      } else {
        std::string alternatives;
        for (int i = 0; i < kAtomCount; ++i) {
          if (!ar.relation.contains(static_cast<Atom>(i))) continue;
          if (!alternatives.empty()) alternatives += " or ";
          alternatives += phrase(static_cast<Atom>(i), k);
        }
        s += alternatives + " " + b;
      }
    }
    return s.empty() ? a + " and " + b + " may be placed in any way" : s;
  }
  if (const auto* z = std::get_if<SizeConstraint>(&c.what)) {
    std::string s = names[z->object.index()] + " measures ";
    for (int k = 0; k < dims; ++k) {
      if (k) s += k + 1 == dims ? " and " : ", ";
      s += z->length[k].to_string() + " along " + axis_name(k);
    }
    return s;
  }
  const auto& at = std::get<AtConstraint>(c.what);
  if (dims == 1) {
    // An interval has a start and an end, not corners; a window is shown as
    // written, never as its middle.
    auto where = [](const Range& r) {
      return !r.lo.infinite && r.lo == r.hi ? "at " + format_fixed(r.lo.value)
                                            : "in " + r.to_string();
    };
    return names[at.object.index()] + " is observed to start " + where(at.start[0]) + " and end " +
           where(at.end[0]);
  }
  return names[at.object.index()] + " is observed with its lower corner at " +
         corner(at.start, dims) + " and its upper corner at " + corner(at.end, dims);
}

}  // namespace araplus
