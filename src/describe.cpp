// SPDX-License-Identifier: MIT
#include "araplus/describe.h"

namespace araplus {

Atom atom_between(Fixed a1, Fixed a2, Fixed b1, Fixed b2) {
  if (!(a1 < a2 && b1 < b2)) throw InvalidConstraint("an interval must have positive length");
  if (a2 < b1) return Atom::b;
  if (a2 == b1) return Atom::m;
  if (b2 < a1) return Atom::bi;
  if (b2 == a1) return Atom::mi;
  // The intervals overlap: compare the starts, then the ends.
  if (a1 == b1) return a2 == b2 ? Atom::eq : a2 < b2 ? Atom::s : Atom::si;
  if (a2 == b2) return a1 < b1 ? Atom::fi : Atom::f;
  if (a1 < b1) return a2 < b2 ? Atom::o : Atom::di;
  return a2 < b2 ? Atom::d : Atom::oi;
}

std::vector<PairRelation> describe(const Network& net) {
  std::vector<ObjectId> exact;
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    if (net.is_exact(net.object(i))) exact.push_back(net.object(i));
  }
  auto at = [&](ObjectId o, int a, Side s) { return net.range(o, a, s).lo.value; };
  std::vector<PairRelation> out;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    for (std::size_t j = i + 1; j < exact.size(); ++j) {
      PairRelation r{exact[i], exact[j], {}};
      for (int a = 0; a < net.dimensions(); ++a) {
        r.atoms[a] = atom_between(at(r.a, a, Side::start), at(r.a, a, Side::end),
                                  at(r.b, a, Side::start), at(r.b, a, Side::end));
      }
      out.push_back(r);
    }
  }
  return out;
}

std::string to_string(const PairRelation& r, int dimensions) {
  std::string s = "<";
  for (int a = 0; a < dimensions; ++a) {
    if (a > 0) s += ", ";
    s += info(r.atoms[a]).short_name;
  }
  return s + ">";
}

}  // namespace araplus
