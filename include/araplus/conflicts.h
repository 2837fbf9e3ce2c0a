// SPDX-License-Identifier: MIT
// Every conflict of an inconsistent problem, each with the amount by which it
// fails: disjoint irreducible sets of constraints, found greedily, and for each
// the least total relaxation of its bounds that would make it consistent.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "araplus/problem.h"

namespace araplus {

/// One bound of a conflict, as a difference edge `x_to - x_from <= bound` of
/// constraint `constraint` on the conflict's axis, and what the conflict's other
/// constraints imply against it: `x_from - x_to <= implied` (so the bound must be
/// at least `-implied` for the conflict to hold).
struct ConflictBound {
  std::size_t constraint = 0;  ///< index into the problem's constraints
  PointId from = PointId::at(0);
  PointId to = PointId::at(0);
  Bound bound;
  Bound implied;
  /// `-(bound + implied)`: how much this bound alone must be relaxed.
  Fixed shortfall;
};

/// An irreducible inconsistent set of constraints and by how much it fails.
struct ConflictAmount {
  /// Indices into the problem's constraints, in input order: inconsistent
  /// together, consistent without any one of them.
  std::vector<std::size_t> constraints;
  /// The axis of its negative cycle.
  int axis = -1;
  /// The least total relaxation of its bounds (over every axis) that makes it
  /// consistent: with a strict bound on the way (`strict`), any relaxation above
  /// `amount` does, and `amount` itself does not.
  Fixed amount;
  bool strict = false;
  /// The bound the words name: the one a user would most likely change among
  /// those that alone can absorb the least shortfall (an observation's `At`
  /// before a `Size` before a relation; then input order).
  ConflictBound blamed;
  /// "Bowl.x- must be at least 56; it is observed at 50: 6 short".
  std::string words;
};

/// How many conflicts to look for, and the grid of the network (`Network`'s).
struct ConflictOptions {
  /// At most this many conflicts; 0: all that the greedy pass finds.
  std::size_t limit = 0;
  Fixed grid = Fixed();
};

/// Disjoint irreducible conflicts of `problem`, greedily: the conflict the
/// Network (and the sparse path, scene.h) reports first, then, with its
/// constraints taken out, the next one, and so on until the rest is consistent
/// or `limit` are found. Empty when the problem is consistent.
///
/// The amount is exact: the least total relaxation `sum r_e` of the bounds
/// (each difference edge of a constraint, `x_to - x_from <= w_e + r_e`) is a
/// linear program whose dual is a minimum-cost circulation over the conflict's
/// edges, each user bound with capacity 1 and the intervals' positive lengths
/// unbounded; it is solved by cancelling negative cycles (docs/ara-format.md).
///
/// Cost: per conflict one label-correcting pass over the rest of the scene and
/// the deletion filter; the amount and the blame work on the conflict's edges
/// only (docs/design.md).
/// Throws InvalidConstraint for a malformed constraint, RangeError past the
/// exact range.
std::vector<ConflictAmount> find_conflicts(const Problem& problem,
                                           const ConflictOptions& options = {});

/// The same, from the first conflict already found by the caller's own check
/// of `problem` (`first`, indices into its constraints, on axis `first_axis`,
/// as `Network::add_all` or `SparseScene` reported it), so that the check is
/// not done twice. Precondition: the constraints were checked (that check).
std::vector<ConflictAmount> find_conflicts(const Problem& problem,
                                           std::span<const std::size_t> first, int first_axis,
                                           const ConflictOptions& options = {});

}  // namespace araplus
