// SPDX-License-Identifier: MIT
// A problem as written: the objects and constraints of a `.ara` file, before any
// reasoning. Recovery and the command line work on problems; a Network is built
// from one.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/constraint.h"
#include "araplus/error.h"
#include "araplus/network.h"

namespace araplus {

/// Objects by name (index = ObjectId, the same ids as in `network()`), the fixed
/// ones, and the constraints in the order written; the names of the axes, for
/// text and pictures; and the reader's warnings, in order.
struct Problem {
  int dimensions = 2;
  /// The first `dimensions` are used; a 1-D file may rename its axis (`axis t`).
  std::array<std::string, kMaxDimensions> axis_names{"x", "y", "z"};
  std::vector<std::string> names;
  std::vector<bool> fixed;
  std::vector<Constraint> constraints;
  /// The non-convex constraints (disjunctions), in the order written; empty for
  /// a network of the paper's convex kind, which is decided without search.
  std::vector<Disjunction> disjunctions;
  /// Likely slips that do not stop the read (severity `warning`), in order.
  std::vector<Diagnostic> warnings;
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
