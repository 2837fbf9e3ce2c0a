// SPDX-License-Identifier: MIT
// Problems with disjunctions (non-convex relations, `apart`, bounded disjuncts),
// decided exactly by search: a scenario is one disjunct per Disjunction, and a
// problem is consistent when some scenario is a consistent network.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/problem.h"

namespace araplus {

/// What a search did. `nodes`: decisions tried (a disjunct chosen for a
/// constraint); `backtracks`: decisions undone; `backjumps`: dead ends that
/// jumped back over a decision they do not involve (conflict-directed
/// backjumping); `nogoods`: sets of choices learned not to hold together;
/// `pruned`: disjuncts dropped by forward checking (by the network, a nogood or
/// the labels); `forced`: constraints committed because one disjunct was left;
/// `path_pruned`: those of `pruned` that path consistency over the labels dropped;
/// `restarts`: rounds ended by `SearchOptions::restart_nodes`.
struct SearchStats {
  std::uint64_t nodes = 0;
  std::uint64_t backtracks = 0;
  std::uint64_t backjumps = 0;
  std::uint64_t nogoods = 0;
  std::uint64_t pruned = 0;
  std::uint64_t forced = 0;
  std::uint64_t path_pruned = 0;
  std::uint64_t restarts = 0;
  SearchStats& operator+=(const SearchStats& o);
};

struct SearchOptions {
  /// Drop, after each decision, the disjuncts the closed network refutes, and
  /// commit a constraint left with one; and keep a witness, one placement of
  /// the network so far: the search ends as soon as it satisfies a disjunct of
  /// every constraint left, and (without labels) branches only on the
  /// constraints it does not satisfy, trying first the disjunct it is nearest
  /// to (off: plain chronological backtracking, every disjunct tried by adding
  /// it).
  bool forward_checking = true;
  /// Explain each refuted disjunct by the negative cycle that refutes it (the
  /// constraints on its shortest path), jump back from a dead end to the latest
  /// decision it involves, and keep each dead end as a nogood (needs
  /// forward_checking; off: chronological backtracking).
  bool learning = true;
  /// Keep a label (a set of atoms) per pair of objects per axis, the
  /// intersection of what the constraints on the pair allow (a disjunction: the
  /// union of its live disjuncts), closed under path consistency (composition,
  /// relation.h) after each decision; drop the disjuncts outside a label, and
  /// take the atoms of a disjunct tried and failed out of the pair's label for
  /// its siblings (needs forward_checking). Such a drop is explained by every
  /// decision made so far. Problems without disjunctions never use it, nor
  /// those whose disjunctions allow every atom on each axis (`apart`).
  bool path_consistency = true;
  /// Give up after this many nodes (0: never); the result is then not decided.
  std::uint64_t node_limit = 0;
  /// With labels: restart the search from the top after this many nodes times
  /// the Luby sequence (1 1 2 1 1 2 4 ...), keeping the nogoods and the weights
  /// that order the choices, so that a round takes another path (0: never).
  /// The cutoffs grow without bound, so the search stays complete.
  std::uint64_t restart_nodes = 300;
};

/// The outcome of a search: consistent or not, and the scenario found.
struct SearchResult {
  bool consistent = false;
  /// False only when `SearchOptions::node_limit` stopped the search first
  /// (then `consistent` is false and says nothing).
  bool decided = true;
  /// For each of `Problem::disjunctions`, in order, the index of the disjunct
  /// chosen (empty when inconsistent).
  std::vector<std::size_t> scenario;
  SearchStats stats;
};

/// Decides `p`, disjunctions included, exactly: complete backtracking over the
/// disjunctions on one Stn per axis (the convex constraints closed first),
/// backtracking through the Stn's trail levels (no copy of a matrix per node);
/// the constraint with the fewest disjuncts left is chosen first (then, with
/// path consistency, the one whose objects are in the most disjunctions, then
/// the smallest label), its disjuncts the narrowest in its label first; without
/// path consistency, among the constraints the witness does not satisfy, its
/// disjuncts nearest the witness first. Without disjunctions it is one closure. Throws
/// InvalidConstraint for a malformed constraint, RangeError past the exact range.
SearchResult search(const Problem& p, const SearchOptions& options = {});

/// The network of one scenario as a problem of the convex kind: `p`'s convex
/// constraints, then the chosen disjunct of each disjunction (with the
/// disjunction's source), and no disjunctions. Precondition: one index per
/// disjunction, each in range.
Problem scenario_problem(const Problem& p, std::span<const std::size_t> scenario);

/// The ranges of one object's points: `[axis][0]` its start (`x-`), `[axis][1]`
/// its end (`x+`).
using BoxRanges = std::array<std::array<Range, 2>, kMaxDimensions>;

/// The exact range of every point over all the consistent scenarios of `p`
/// (their union's hull, strictness kept), by object. Each end is found by
/// searches that ask for a value beyond the best so far (past a closed end, or
/// at an open one), until none has one; every scenario found widens every point.
/// Precondition: `search(p)` is consistent. `stats`, when given, gets the
/// statistics of every search, added up.
std::vector<BoxRanges> hull(const Problem& p, SearchStats* stats = nullptr);

/// The scenario on which recovery (recover.h) and pictures of an inconsistent
/// problem are taken, as a problem of the convex kind (see `scenario_problem`):
/// the scenario `search(p)` finds when there is one; otherwise the one found
/// for `p` without the `At`s of the first culprit set that has one (sets of
/// movable objects, not fixed and with an `At`, fewest first, then in object
/// order; at most `max_searches` searches); otherwise the first disjunct of
/// each constraint. So a culprit set of the result restores `p` too, and the
/// fewest culprits of the result are the fewest of `p` when such a set was
/// found.
Problem recovery_scenario(const Problem& p, std::size_t max_searches = 4096);

/// An input constraint of a problem: `Problem::disjunctions[index]` when
/// `disjunctive`, else `Problem::constraints[index]`.
struct ConstraintRef {
  bool disjunctive = false;
  std::size_t index = 0;
  friend bool operator==(const ConstraintRef&, const ConstraintRef&) = default;
};

/// The source line of a constraint (0 for one built in code).
std::int64_t line_of(const Problem& p, ConstraintRef c);

/// `p` with only the constraints `keep` (same objects, ids and fixed flags).
Problem subproblem(const Problem& p, std::span<const ConstraintRef> keep);

/// An irreducible set of `p`'s constraints, convex and disjunctive, with no
/// consistent scenario: without any one of them the rest has one. In input
/// order (by line). Each test is a search (a deletion filter over blocks that
/// halve). Precondition: `search(p)` is inconsistent. `stats`, when given, gets
/// the statistics of every search it ran, added up.
std::vector<ConstraintRef> irreducible_conflict(const Problem& p, SearchStats* stats = nullptr);

}  // namespace araplus
