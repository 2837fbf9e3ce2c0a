// SPDX-License-Identifier: MIT
// A problem as written: the objects and constraints of a `.ara` file, before any
// reasoning. Recovery and the command line work on problems; a Network is built
// from one.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/constraint.h"
#include "araplus/network.h"

namespace araplus {

/// Objects by name (index = ObjectId, the same ids as in `network()`), the fixed
/// ones, and the constraints in the order written.
struct Problem {
  int dimensions = 2;
  std::vector<std::string> names;
  std::vector<bool> fixed;
  std::vector<Constraint> constraints;
  /// The family of the problem's object ids, shared by `network()` (and copies).
  IdFamily family = IdFamily::fresh();

  /// The object of that name, declared now if new.
  ObjectId object(std::string_view name);
  std::optional<ObjectId> find(std::string_view name) const;
  /// The object with this index. Throws InvalidConstraint when there is none.
  ObjectId id(std::size_t index) const;
  /// A network with the problem's objects (same ids, same fixed flags) and no
  /// constraints yet.
  Network network(Fixed grid = Fixed()) const;
};

/// The problem a network says: its dimensions, objects (same ids, same fixed
/// flags) and kept constraints in the order they were added, followed by `more`
/// (for example the constraints an addition refused, to recover from them).
Problem problem_of(const Network& net, std::span<const Constraint> more = {});

}  // namespace araplus
