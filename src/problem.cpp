// SPDX-License-Identifier: MIT
#include "araplus/problem.h"

namespace araplus {

ObjectId Problem::object(std::string_view name) {
  if (auto o = find(name)) return *o;
  names.emplace_back(name);
  fixed.push_back(false);
  return id(names.size() - 1);
}

std::optional<ObjectId> Problem::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return id(i);
  }
  return std::nullopt;
}

ObjectId Problem::id(std::size_t index) const {
  if (index >= names.size()) {
    throw InvalidConstraint("no object " + std::to_string(index) + " in the problem");
  }
  return ObjectId(static_cast<std::uint32_t>(index), family);
}

Network Problem::network(Fixed grid) const {
  Network net(dimensions, grid, family);
  net.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const ObjectId o = net.add_object(names[i]);
    net.set_fixed(o, fixed[i]);
  }
  return net;
}

Problem problem_of(const Network& net, std::span<const Constraint> more) {
  Problem p;
  p.dimensions = net.dimensions();
  p.family = net.family();
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    const ObjectId o = net.object(i);
    p.names.push_back(net.name(o));
    p.fixed.push_back(net.is_fixed(o));
  }
  p.constraints.reserve(net.constraints().size() + more.size());
  // Each unpacked once, and moved in.
  for (ConstraintEntry e : net.constraints()) p.constraints.push_back(std::move(e.constraint));
  p.constraints.insert(p.constraints.end(), more.begin(), more.end());
  return p;
}

}  // namespace araplus
