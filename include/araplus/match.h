// SPDX-License-Identifier: MIT
// Scene matching (the paper's process 1): does an observed scene adhere to the
// robot's general knowledge? Observations are boxes unified with knowledge
// objects by `<eq, ..., eq>`; no `.ara` text is needed.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "araplus/network.h"
#include "araplus/solve.h"

namespace araplus {

/// One observed object: where it was seen and which object of the knowledge it is.
struct Observation {
  /// The name of the new object made for it (must not be taken in the knowledge).
  std::string name;
  /// The observed placement; `start[a] < end[a]` on every axis of the knowledge.
  Box box;
  /// The knowledge object it is unified with (`name <eq, eq> knowledge`).
  ObjectId knowledge;
  /// An immovable object (the paper's table): its `At` is never a culprit.
  bool fixed = false;
  /// Where the observation was written, if anywhere; kept on its `At` and its
  /// unification so that a conflict can name it.
  std::optional<SourceLocation> source;
};

/// The answer of `match`.
struct MatchResult {
  /// True when the knowledge and the observations are consistent together.
  bool adheres = false;
  explicit operator bool() const { return adheres; }
  /// The knowledge with one object per observation; with the observations' `At`
  /// and unification constraints when the scene adheres, without them when not.
  Network network;
  /// The object made for each observation, in order.
  std::vector<ObjectId> observed;
  /// When the scene does not adhere, an irreducible inconsistent subset of the
  /// constraints (on axis `axis`; see AddResult): the observations it involves (indices into
  /// the input, sorted) and the knowledge constraints (ids in `network`, whose
  /// `source` gives the rule's line), sorted.
  std::vector<std::size_t> conflicting_observations;
  std::vector<ConstraintId> conflicting_rules;
  int axis = -1;
};

/// Matches `observations` against `knowledge` (which is not changed): each becomes
/// an object with an exact `At` and an `<eq, ...>` unification with its knowledge
/// object, all added at once. O(D N^3).
///
/// Throws InvalidConstraint, before anything is matched, when an observation's
/// name is taken or repeated, its knowledge object is not in `knowledge`, or its
/// box has an interval of non-positive length or a coordinate out of range.
MatchResult match(const Network& knowledge, std::span<const Observation> observations);

}  // namespace araplus
