// SPDX-License-Identifier: MIT
#include "araplus/match.h"

#include <algorithm>
#include <set>

namespace araplus {

MatchResult match(const Network& knowledge, std::span<const Observation> observations) {
  MatchResult result;
  result.network = knowledge;
  Network& net = result.network;
  std::set<std::string> seen;
  for (const Observation& ob : observations) {
    if (ob.knowledge.index() >= knowledge.object_count()) {
      throw InvalidConstraint("observation " + ob.name + " is unified with an unknown object");
    }
    if (knowledge.find(ob.name) || !seen.insert(ob.name).second) {
      throw InvalidConstraint("object " + ob.name + " exists already");
    }
    for (int a = 0; a < knowledge.dimensions(); ++a) {
      if (ob.box.start[a] >= ob.box.end[a]) {
        throw InvalidConstraint("observation " + ob.name +
                                " has an interval of non-positive length");
      }
    }
  }
  // Two constraints per observation: its At, then its unification.
  std::vector<Constraint> cs;
  for (const Observation& ob : observations) {
    const ObjectId o = net.add_object(ob.name);
    net.set_fixed(o, ob.fixed);
    result.observed.push_back(o);
    AtConstraint at{o, {}, {}};
    BoxRelation unify{o, ob.knowledge, {}};
    for (int a = 0; a < net.dimensions(); ++a) {
      at.start[a] = Range::point(ob.box.start[a]);
      at.end[a] = Range::point(ob.box.end[a]);
      unify.axes[a] = AxisRelation::of(Atom::eq);
    }
    cs.push_back(Constraint{at, ob.source});
    cs.push_back(Constraint{unify, ob.source});
  }
  const AddResult r = net.add_all(std::move(cs));
  result.adheres = bool(r);
  if (r) return result;
  result.axis = r.conflict_axis();
  const auto ids = r.ids();
  for (ConstraintId id : r.conflict()) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it != ids.end()) {
      const std::size_t k = static_cast<std::size_t>(it - ids.begin()) / 2;
      if (result.conflicting_observations.empty() || result.conflicting_observations.back() != k) {
        result.conflicting_observations.push_back(k);
      }
    } else {
      result.conflicting_rules.push_back(id);
    }
  }
  return result;
}

}  // namespace araplus
