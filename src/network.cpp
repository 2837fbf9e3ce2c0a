// SPDX-License-Identifier: MIT
#include "araplus/network.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>

namespace araplus {
namespace {

const char* axis_label(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

void check_range(const Range& r, const char* what) {
  for (const Limit* l : {&r.lo, &r.hi}) {
    if (!l->infinite && abs(l->value) > kMaxMagnitude) {
      throw InvalidConstraint(std::string(what) + " bound " + format_fixed(l->value) +
                              " is out of range: at most 1e9 in magnitude");
    }
  }
  if (r.empty())
    throw InvalidConstraint(std::string(what) + " range " + r.to_string() + " is empty");
}

}  // namespace

IdFamily IdFamily::fresh() {
  // Ids only need to differ between families; a counter is the cheapest way.
  static std::atomic<std::uint32_t> next{1};
  return IdFamily(next.fetch_add(1, std::memory_order_relaxed));
}

std::string_view to_string(Side s) { return s == Side::start ? "start" : "end"; }

const ConstraintEntry* AddResult::find(ConstraintId id) const {
  for (const ConstraintEntry& e : conflicting_) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

Network::Network(int dimensions, Fixed grid) : Network(dimensions, grid, IdFamily::fresh()) {}

Network::Network(int dimensions, Fixed grid, IdFamily family)
    : dimensions_(dimensions), grid_(grid), family_(family) {
  if (dimensions < 1 || dimensions > kMaxDimensions) {
    throw InvalidConstraint("a network has 1, 2 or 3 dimensions, not " +
                            std::to_string(dimensions));
  }
  if (grid < Fixed()) throw InvalidConstraint("the grid must not be negative");
}

void Network::reserve(std::size_t objects) {
  for (int a = 0; a < dimensions_; ++a) axes_[a].reserve(2 * objects + 1);
}

ObjectId Network::add_object(std::string name) {
  if (find(name)) throw InvalidConstraint("object " + name + " exists already");
  const ObjectId o(static_cast<std::uint32_t>(names_.size()), family_);
  index_.emplace(name, o.index());
  names_.push_back(std::move(name));
  fixed_.push_back(false);
  for (int a = 0; a < dimensions_; ++a) {
    const PointId s = axes_[a].add_point();
    const PointId e = axes_[a].add_point();
    // Every interval has positive length: x- - x+ < 0.
    const Edge positive = edge(e, s, Bound::lt(Fixed()), Stn::kInternal);
    axes_[a].add(std::span(&positive, 1));
  }
  return o;
}

std::optional<ObjectId> Network::find(std::string_view name) const {
  auto it = index_.find(std::string(name));
  if (it == index_.end()) return std::nullopt;
  return object(it->second);
}

ObjectId Network::object(std::size_t index) const {
  if (index >= names_.size()) {
    throw InvalidConstraint("no object " + std::to_string(index) + " in the network");
  }
  return ObjectId(static_cast<std::uint32_t>(index), family_);
}

void Network::check(ObjectId o) const {
  if (o.family() != family_) {
    throw InvalidConstraint("object " + std::to_string(o.index()) + " belongs to another network");
  }
  if (o.index() >= names_.size()) {
    throw InvalidConstraint("no object " + std::to_string(o.index()) + " in the network");
  }
}

void Network::check_axis(int axis) const {
  if (axis < 0 || axis >= dimensions_) {
    throw InvalidConstraint("no axis " + std::to_string(axis) + " in a " +
                            std::to_string(dimensions_) + "-D network");
  }
}

Range Network::range(ObjectId o, int axis, Side s) const {
  check(o);
  check_axis(axis);
  return axes_[axis].range(point(o, axis, s));
}

Edge Network::edge(PointId from, PointId to, Bound b, std::uint32_t tag) const {
  if (grid_ > Fixed() && b.is_finite() && b.strict()) b = Bound::le(b.value() - grid_);
  return Edge{from, to, b, tag};
}

void Network::check(const Constraint& c) const {
  auto known = [&](ObjectId o) { check(o); };
  // An axis the network lacks must be left as it is by default: a bound there
  // would be silently ignored.
  auto no_axis = [&](int a, const char* what) {
    throw InvalidConstraint(std::string(what) + " on the " + axis_label(a) + " axis, which a " +
                            std::to_string(dimensions_) + "-D network does not have");
  };
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    known(r->a);
    known(r->b);
    for (int a = dimensions_; a < kMaxDimensions; ++a) {
      if (r->axes[a].bounded || !r->axes[a].relation.is_universal()) no_axis(a, "a relation");
    }
    for (int a = 0; a < dimensions_; ++a) {
      const AxisRelation& ar = r->axes[a];
      if (ar.relation.empty()) throw InvalidConstraint("the empty relation is not allowed");
      if (!ar.relation.is_convex()) {
        throw InvalidConstraint("relation " + ar.relation.to_string() +
                                " is not convex; its convex closure is " +
                                ar.relation.convex_closure().to_string());
      }
      if (!ar.bounded) continue;
      if (!ar.relation.is_atomic()) {
        throw InvalidConstraint("bounds on the disjunction " + ar.relation.to_string() +
                                " are not allowed; bounds go on a single atomic relation");
      }
      const AtomInfo& atom = info(ar.relation.atom());
      for (int k = 0; k < atom.slot_count; ++k) check_range(ar.slots[k], "gap");
    }
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    known(s->object);
    for (int a = dimensions_; a < kMaxDimensions; ++a) {
      if (s->length[a] != Range::all()) no_axis(a, "a Size bound");
    }
    for (int a = 0; a < dimensions_; ++a) check_range(s->length[a], "Size");
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    known(at.object);
    for (int a = dimensions_; a < kMaxDimensions; ++a) {
      if (at.start[a] != Range::all() || at.end[a] != Range::all()) no_axis(a, "an At bound");
    }
    for (int a = 0; a < dimensions_; ++a) {
      check_range(at.start[a], "At");
      check_range(at.end[a], "At");
    }
  }
}

void Network::translate(const Constraint& c, std::uint32_t tag,
                        std::array<std::vector<Edge>, kMaxDimensions>& out) const {
  // `to - from` within r.
  auto gap = [&](std::vector<Edge>& edges, PointId from, PointId to, const Range& r) {
    if (!r.hi.infinite) edges.push_back(edge(from, to, r.upper_bound(), tag));
    if (!r.lo.infinite) edges.push_back(edge(to, from, r.lower_bound(), tag));
  };
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    for (int a = 0; a < dimensions_; ++a) {
      std::vector<Edge>& edges = out[a];
      const std::array<PointId, 4> p{point(r->a, a, Side::start), point(r->a, a, Side::end),
                                     point(r->b, a, Side::start), point(r->b, a, Side::end)};
      auto at = [&](Endpoint e) { return p[static_cast<int>(e)]; };
      const AxisRelation& ar = r->axes[a];
      if (ar.bounded) {
        const AtomInfo& atom = info(ar.relation.atom());
        for (int k = 0; k < atom.equal_count; ++k) {
          gap(edges, at(atom.equal[k].from), at(atom.equal[k].to), Range::point(Fixed()));
        }
        for (int k = 0; k < atom.slot_count; ++k) {
          gap(edges, at(atom.slots[k].from), at(atom.slots[k].to), ar.slots[k]);
        }
        continue;
      }
      // A convex relation is a box of Ligozat's lattice: a range of places for
      // A- and one for A+ among B's endpoints; each bounds the point on its own.
      int lo[2] = {4, 4}, hi[2] = {0, 0};
      for (int i = 0; i < kAtomCount; ++i) {
        if (!ar.relation.contains(static_cast<Atom>(i))) continue;
        const AtomInfo& atom = info(static_cast<Atom>(i));
        lo[0] = std::min<int>(lo[0], atom.start_place);
        hi[0] = std::max<int>(hi[0], atom.start_place);
        lo[1] = std::min<int>(lo[1], atom.end_place);
        hi[1] = std::max<int>(hi[1], atom.end_place);
      }
      const PointId bs = p[2], be = p[3];
      for (int k = 0; k < 2; ++k) {
        const PointId x = p[k];
        switch (lo[k]) {  // x above its lowest place
          case 1:
            edges.push_back(edge(x, bs, Bound::le(Fixed()), tag));
            break;
          case 2:
            edges.push_back(edge(x, bs, Bound::lt(Fixed()), tag));
            break;
          case 3:
            edges.push_back(edge(x, be, Bound::le(Fixed()), tag));
            break;
          case 4:
            edges.push_back(edge(x, be, Bound::lt(Fixed()), tag));
            break;
          default:
            break;
        }
        switch (hi[k]) {  // x below its highest place
          case 0:
            edges.push_back(edge(bs, x, Bound::lt(Fixed()), tag));
            break;
          case 1:
            edges.push_back(edge(bs, x, Bound::le(Fixed()), tag));
            break;
          case 2:
            edges.push_back(edge(be, x, Bound::lt(Fixed()), tag));
            break;
          case 3:
            edges.push_back(edge(be, x, Bound::le(Fixed()), tag));
            break;
          default:
            break;
        }
      }
    }
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    for (int a = 0; a < dimensions_; ++a) {
      gap(out[a], point(s->object, a, Side::start), point(s->object, a, Side::end), s->length[a]);
    }
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    for (int a = 0; a < dimensions_; ++a) {
      const PointId origin = axes_[a].origin();
      gap(out[a], origin, point(at.object, a, Side::start), at.start[a]);
      gap(out[a], origin, point(at.object, a, Side::end), at.end[a]);
    }
  }
}

std::array<std::vector<Edge>, kMaxDimensions> Network::metric(const Constraint& c) const {
  check(c);
  std::array<std::vector<Edge>, kMaxDimensions> out;
  translate(c, Stn::kInternal, out);
  return out;
}

AddResult Network::add(Constraint c) {
  std::vector<Constraint> one;
  one.push_back(std::move(c));
  return commit(std::move(one), false);
}

AddResult Network::add_all(std::vector<Constraint> cs) { return commit(std::move(cs), true); }

AddResult Network::commit(std::vector<Constraint> cs, bool batch) {
  for (const Constraint& c : cs) check(c);
  AddResult result;
  std::array<std::vector<Edge>, kMaxDimensions> edges;
  for (const Constraint& c : cs) {
    result.ids_.push_back(ConstraintId(next_id_++));
    translate(c, result.ids_.back().value(), edges);
  }
  for (int a = 0; a < dimensions_; ++a) {
    Status s;
    try {
      s = batch && edges[a].size() >= axes_[a].size() ? axes_[a].add_batch(edges[a])
                                                      : axes_[a].add(edges[a]);
    } catch (...) {
      for (int b = 0; b < a; ++b) axes_[b].undo();
      throw;
    }
    if (!s) {
      for (int b = 0; b < a; ++b) axes_[b].undo();
      int axis = a;  // the shrunk conflict's cycle may lie on another axis
      for (std::uint32_t tag : irreducible(axis, s.conflict(), edges)) {
        result.conflict_.push_back(ConstraintId(tag));
      }
      result.conflict_axis_ = axis;
      keep_conflicting(cs, result);
      return result;
    }
  }
  for (std::size_t i = 0; i < cs.size(); ++i) {
    entries_.push_back(Entry{result.ids_[i], std::move(cs[i])});
  }
  return result;
}

void Network::keep_conflicting(const std::vector<Constraint>& added, AddResult& result) const {
  const std::uint32_t first = result.ids_.empty() ? 0 : result.ids_.front().value();
  for (ConstraintId id : result.conflict_) {
    if (const Constraint* kept = find(id)) {
      result.conflicting_.push_back(ConstraintEntry{id, *kept});
    } else {
      result.conflicting_.push_back(ConstraintEntry{id, added[id.value() - first]});
    }
  }
}

std::vector<std::uint32_t> Network::irreducible(
    int& axis, std::vector<std::uint32_t> conflict,
    const std::array<std::vector<Edge>, kMaxDimensions>& added) const {
  std::vector<std::vector<Edge>> pools(static_cast<std::size_t>(dimensions_));
  for (int b = 0; b < dimensions_; ++b) {
    pools[b].assign(axes_[b].edges().begin(), axes_[b].edges().end());
    pools[b].insert(pools[b].end(), added[b].begin(), added[b].end());
  }
  return Stn::irreducible(std::move(conflict), pools, axes_[0].size(), axis);
}

void Network::remove(ConstraintId id) {
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [id](const Entry& e) { return e.id == id; });
  if (it == entries_.end()) {
    throw InvalidConstraint("no constraint " + std::to_string(id.value()) + " in the network");
  }
  entries_.erase(it);
  for (int a = 0; a < dimensions_; ++a) axes_[a].remove(id.value());
}

const Constraint* Network::find(ConstraintId id) const {
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [id](const Entry& e) { return e.id == id; });
  return it == entries_.end() ? nullptr : &it->constraint;
}

Range Network::length(ObjectId o, int axis) const {
  check(o);
  check_axis(axis);
  const Stn& stn = axes_[axis];
  const PointId s = point(o, axis, Side::start), e = point(o, axis, Side::end);
  return Range::from_bounds(stn.distance(e, s), stn.distance(s, e));
}

bool Network::is_exact(ObjectId o) const {
  check(o);
  for (int a = 0; a < dimensions_; ++a) {
    for (Side s : {Side::start, Side::end}) {
      const Range r = range(o, a, s);
      if (r.lo.infinite || r.hi.infinite || r.lo.value != r.hi.value) return false;
    }
  }
  return true;
}

}  // namespace araplus
