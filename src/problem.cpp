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

Network Problem::network(Fixed grid) const {
  Network net(dimensions, grid);
  net.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const ObjectId o = net.add_object(names[i]);
    net.set_fixed(o, fixed[i]);
  }
  return net;
}

}  // namespace araplus
