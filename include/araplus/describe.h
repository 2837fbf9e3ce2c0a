// SPDX-License-Identifier: MIT
// Scene description: the atomic relation that holds between each pair of objects
// whose boxes are exactly known, in the notation of the `.ara` format.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "araplus/network.h"

namespace araplus {

/// The atom of `A r B` for the intervals `A = [a1, a2]`, `B = [b1, b2]`, decided by
/// comparing endpoints. Precondition: `a1 < a2` and `b1 < b2` (else InvalidConstraint).
Atom atom_between(Fixed a1, Fixed a2, Fixed b1, Fixed b2);

/// `a <atoms[0], atoms[1], ...> b` with both objects exactly placed.
struct PairRelation {
  ObjectId a;
  ObjectId b;
  std::array<Atom, kMaxDimensions> atoms{};
};

/// The relation between every pair of objects for which `Network::is_exact` holds
/// (all coordinates fixed by `At` or by propagation), `a` before `b` in id order,
/// pairs in lexicographic order of ids. O(n^2 D) for n exact objects.
std::vector<PairRelation> describe(const Network& net);

/// `<b, di>` (as many atoms as `dimensions`), short names.
std::string to_string(const PairRelation& r, int dimensions);

}  // namespace araplus
