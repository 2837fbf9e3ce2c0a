// SPDX-License-Identifier: MIT
#include "araplus/network.h"

#include <algorithm>
#include <atomic>

namespace araplus {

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
  check_network_shape(dimensions, grid);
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
    // The two points land where `endpoint` says: 2 o + 1 and 2 o + 2.
    axes_[a].add_point();
    axes_[a].add_point();
    // Every interval has positive length: x- - x+ < 0.
    const Edge positive = positive_length(o, grid_);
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

void Network::check(ObjectId o) const { check_object(o, family_, names_.size()); }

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

std::array<std::vector<Edge>, kMaxDimensions> Network::metric(const Constraint& c) const {
  check_constraint(c, dimensions_, names_.size(), family_);
  std::array<std::vector<Edge>, kMaxDimensions> out;
  translate(c, dimensions_, grid_, kInternal, out);
  return out;
}

AddResult Network::add(Constraint c) {
  std::vector<Constraint> one;
  one.push_back(std::move(c));
  return commit(std::move(one), false);
}

AddResult Network::add_all(std::vector<Constraint> cs) { return commit(std::move(cs), true); }

AddResult Network::commit(std::vector<Constraint> cs, bool batch) {
  for (const Constraint& c : cs) check_constraint(c, dimensions_, names_.size(), family_);
  const std::uint32_t first = next_id_;
  std::vector<ConstraintId> ids;
  std::array<std::vector<Edge>, kMaxDimensions> edges;
  for (const Constraint& c : cs) {
    ids.push_back(ConstraintId::from_tag(next_id_++));
    translate(c, dimensions_, grid_, ids.back().value(), edges);
  }
  // One level per axis makes the addition atomic across the axes.
  for (int a = 0; a < dimensions_; ++a) axes_[a].push_level();
  auto abandon = [&] {
    for (int a = 0; a < dimensions_; ++a) axes_[a].pop_level();
  };
  for (int a = 0; a < dimensions_; ++a) {
    Status s;
    try {
      s = batch && Stn::batch_pays(edges[a].size(), axes_[a].size()) ? axes_[a].add_batch(edges[a])
                                                                     : axes_[a].add(edges[a]);
    } catch (const ExactRangeError& e) {
      abandon();
      throw_located(e, cs, first);
    } catch (...) {
      abandon();
      throw;
    }
    if (!s) {
      abandon();
      int axis = a;  // the shrunk conflict's cycle may lie on another axis
      std::vector<ConstraintId> conflict;
      for (std::uint32_t tag : irreducible(axis, s.conflict(), edges)) {
        conflict.push_back(ConstraintId::from_tag(tag));
      }
      std::vector<ConstraintEntry> entries = conflicting(cs, first, conflict);
      return AddResult(std::move(ids), std::move(conflict), axis, std::move(entries));
    }
  }
  for (int a = 0; a < dimensions_; ++a) axes_[a].commit_level();
  for (std::size_t i = 0; i < cs.size(); ++i) {
    entries_.push_back(Entry{ids[i], std::move(cs[i])});
  }
  return AddResult(std::move(ids));
}

std::vector<ConstraintEntry> Network::conflicting(const std::vector<Constraint>& added,
                                                  std::uint32_t first,
                                                  const std::vector<ConstraintId>& conflict) const {
  std::vector<ConstraintEntry> out;
  for (ConstraintId id : conflict) {
    const Constraint* kept = find(id);
    out.push_back(ConstraintEntry{id, kept ? *kept : added[id.value() - first]});
  }
  return out;
}

std::vector<std::uint32_t> Network::irreducible(
    int& axis, std::vector<std::uint32_t> conflict,
    const std::array<std::vector<Edge>, kMaxDimensions>& added) const {
  std::vector<std::vector<Edge>> pools(static_cast<std::size_t>(dimensions_));
  for (int b = 0; b < dimensions_; ++b) {
    pools[b].assign(axes_[b].edges().begin(), axes_[b].edges().end());
    pools[b].insert(pools[b].end(), added[b].begin(), added[b].end());
  }
  return araplus::irreducible(std::move(conflict), pools, axes_[0].size(), axis);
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
