// SPDX-License-Identifier: MIT
// Solution extraction (the paper's Section V): lower, upper and centred
// placements of every object of a consistent network, and the admissible region
// of an object to be placed.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "araplus/network.h"

namespace araplus {

enum class Method { lower, upper, centered };

/// One placement of an object: the start and end coordinate on each axis
/// (`start` is the lower corner, `end` the upper one).
struct Box {
  std::array<Fixed, kMaxDimensions> start{};
  std::array<Fixed, kMaxDimensions> end{};
};

/// A placement of every object (`boxes[id.index()]`).
struct Solution {
  Method method = Method::centered;
  std::vector<Box> boxes;
  /// False when a value is the infimum (supremum) of an open set, so that the
  /// placement sits on a bound it may not touch; `notes` then says which points.
  bool exact = true;
  std::vector<std::string> notes;
};

/// One placement of every object of `net` by `method`.
Solution solve(const Network& net, Method method);

/// The admissible region of an object after closure: the ranges of its lower
/// corner and of its upper corner on each axis, as an executive searches them.
struct Region {
  std::array<Range, kMaxDimensions> lower;
  std::array<Range, kMaxDimensions> upper;
};
Region region(const Network& net, ObjectId o);

}  // namespace araplus
