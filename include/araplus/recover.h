// SPDX-License-Identifier: MIT
// Culprit detection and recovery recommendation (the paper's Section VI): when a
// scene contradicts the rules, which observed objects to move, and where.
#pragma once

#include <chrono>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/problem.h"
#include "araplus/rigidity.h"
#include "araplus/solve.h"

namespace araplus {

/// Where a recovery puts the culprits (docs/recover.md).
enum class Place {
  /// The least displacement from where each culprit was observed, its size kept
  /// when the knowledge admits it: what an arm can execute.
  nearest,
  /// The centred solution of the repaired network (the paper's Section V).
  centred,
};

/// `nearest`, `centred`.
std::string_view to_string(Place p);
/// `nearest`, `centred` (also `centered`). Throws Error for anything else.
Place parse_place(std::string_view text);

/// How to search: the rigidity heuristic and the grid semantics of the networks
/// (`Network`'s `grid`: strict `x < y` read as `x + grid <= y`; 0 is exact);
/// where to put the culprits; and the limits of the search.
struct RecoverOptions {
  Rigidity rigidity = Rigidity::pairwise;
  Fixed grid = Fixed();
  Place place = Place::nearest;
  /// At most this many culprit sets are listed: past it, independent groups are
  /// answered as a product (see `Culprits::groups`), and a single group with
  /// more sets than this stops the search with SearchLimitError. 0: no limit.
  std::size_t max_candidates = 1000;
  /// The search's budget of wall-clock time; past it, SearchLimitError. Zero: none.
  std::chrono::milliseconds timeout{0};
};

/// One culprit set that restores consistency, and the rigidity of the network
/// without it.
struct Candidate {
  /// Objects whose `At` constraints are dropped, sorted by name.
  std::vector<ObjectId> remove;
  double rigidity = 0;
};

/// Candidates whose culprit sets are chosen independently of every other
/// group's: no constraint set that cannot hold together involves two groups.
struct CulpritGroup {
  /// Its movable objects, sorted by name.
  std::vector<ObjectId> objects;
  /// Its culprit sets of the least size, in name order. With several groups,
  /// each rigidity is that of the network without this set and without the
  /// other groups' objects' `At`s (docs/recover.md).
  std::vector<Candidate> candidates;
  std::size_t chosen = 0;
};

/// What a culprit search found.
struct Culprits {
  enum class Outcome {
    consistent,  ///< the problem holds as given; nothing to move
    recovered,   ///< dropping the `At`s of `culprits()` restores consistency
    impossible,  ///< inconsistent even without any candidate `At`
  };
  Outcome outcome = Outcome::consistent;
  /// The movable objects: not fixed and with at least one `At`, sorted by name.
  std::vector<ObjectId> movable;
  /// When not consistent: one set of constraints that cannot hold together
  /// (indices into the problem's constraints, in input order), and its axis. For
  /// `impossible` the set has no `At` of a movable object.
  std::vector<std::size_t> conflict;
  int conflict_axis = -1;
  /// Every culprit set of the least size that restores consistency, in the
  /// order of their sorted object names (empty unless `recovered`). Empty too
  /// when there are more than `RecoverOptions::max_candidates`: the sets are then
  /// the product of `groups` (one set of each group, united), not enumerated.
  std::vector<Candidate> candidates;
  /// The index in `candidates` of the chosen set: least rigidity, ties to the
  /// first in name order. Meaningful only when `recovered` and listed.
  std::size_t chosen = 0;
  /// When `recovered`: the independent groups of candidates, sorted by their
  /// first object's name; the culprit sets are one set of each group, united.
  /// With one group, its candidates are `candidates`.
  std::vector<CulpritGroup> groups;
  /// The chosen culprits, sorted by name: `candidates[chosen]`, or, when the sets
  /// are not listed, the union of every group's chosen set (empty unless `recovered`).
  std::vector<ObjectId> chosen_set;

  /// The chosen set's objects (empty unless `recovered`).
  std::span<const ObjectId> culprits() const {
    if (outcome != Outcome::recovered) return {};
    return chosen_set;
  }
  /// How many culprit sets of the least size there are: the product of the
  /// groups' counts, in decimal (it can pass 2^64).
  std::string candidate_count() const;
};

/// `consistent`, `recovered`, `impossible`.
std::string_view to_string(Culprits::Outcome o);

/// The culprit search of the paper's `RecommendRecovery`.
///
/// Candidates are the movable objects; a culprit set drops every `At` of its
/// objects (an object with several `At`s is moved as a whole, never half-kept).
/// For k = 1, 2, ... every set of k candidates whose removal makes the problem
/// consistent is found, each with the rigidity of the network without it; the
/// search stops at the first k with at least one. Unlike the paper's pseudocode,
/// which takes the argmin of rigidity over all sets of size k and only then tests
/// the winner for consistency (and so can pick an inconsistent set and give up),
/// the inconsistent sets are filtered out first and the argmin is taken over the
/// consistent ones.
///
/// How: the network of every constraint but the candidates' `At`s (the base) is
/// closed once; a depth-first search over the candidates, in name order, decides
/// for each whether it is kept or dropped. `At` edges all touch the origin, so a
/// node's network is the base plus each point's tightest bounds against the
/// origin (as in AnchoredStn): keeping a candidate adds its edges in O(N) each,
/// dropping copies O(D N) bounds (k + 1 copies live at once), and rigidity reads
/// d'(p,q) = min(d(p,q), down[p] + up[q]) in O(1). Once no drop is left, the
/// remaining `At`s are added in one go. Every rejected edge names a conflict: its
/// candidate and the one (if any) whose edge set the bound it hit, which cannot
/// both be kept.
/// A branch is cut as soon as the drops it has left cannot hit every known
/// conflict (more pairwise disjoint unhit conflicts than drops left; with at most
/// four drops left, an exact hitting-set test), so most subsets are never closed.
/// The result is exactly that of `find_culprits_reference`, rigidities bit for bit
/// (both come from the same unique closure).
///
/// Independent groups: since every `At` edge touches the origin, a simple
/// negative cycle holds at most two of them, so the candidate sets that cannot
/// hold together are single candidates (which every culprit set drops) and
/// pairs; the groups are the connected parts of that graph of pairs (a single
/// candidate that must go is a group of its own), and the least culprit sets
/// are exactly one least set of each group, united. Up to `max_candidates`
/// sets they are listed and chosen as above; past it each group is searched and
/// chosen on its own, and the answer is their product.
///
/// Throws InvalidConstraint for a malformed constraint, RangeError when the
/// bounds leave the exact range, SearchLimitError past `max_candidates` sets in
/// one group or past `timeout`; nothing else.
Culprits find_culprits(const Problem& problem, const RecoverOptions& options = {});

/// The same search for a network built in code and constraints it refused (or
/// any more to add): on `problem_of(net, more)`, whose constraints are the
/// network's kept ones in order followed by `more`, so `conflict` indices count
/// those. The ids in the answer are the network's.
Culprits find_culprits(const Network& net, std::span<const Constraint> more,
                       const RecoverOptions& options = {});

/// The plain reference enumeration: for k = 1, 2, ... every set of k candidates
/// in name order, each tested by building and closing its network from scratch.
/// Exponential and slow; kept to check `find_culprits` against.
Culprits find_culprits_reference(const Problem& problem, const RecoverOptions& options = {});

/// The problem's constraints, in order, without the `At` constraints of `remove`.
std::vector<Constraint> without_at(const Problem& problem, std::span<const ObjectId> remove);

/// Where to move one culprit object.
struct Move {
  ObjectId object;
  /// Where it was observed: the middle of each bound of its first `At` (an
  /// unbounded end counts as the other end; 0 when both are unbounded).
  Box from;
  /// Where it was observed, as written: per point, the range its `At`s allow
  /// (intersected when it has several; their hull when those disagree).
  Region observed;
  /// Its new placement: with `Place::nearest` the nearest box (see
  /// `recommend_recovery`), with `Place::centred` its box in the centred solution.
  Box to;
  /// Per point, `to` minus the nearest value of `observed` (0 inside it).
  Box shift;
  /// The largest `|shift|` of its points: how far it moves.
  Fixed displacement;
  /// Whether its length on every axis is one the observation allows.
  bool size_kept = true;
  /// Its admissible region in the repaired network, as an executive searches it.
  Region region;
};

/// A recovery recommendation: the search, the repaired network and where to put
/// every object.
struct Recovery {
  Culprits search;
  /// The problem without the culprits' `At`s (the problem itself when consistent);
  /// empty, with the problem's objects only, when `impossible`. When `recovered`,
  /// its constraints are those of the problem in order, except that the `At`s of
  /// the movable objects that stay come last (still in problem order).
  Network repaired;
  /// The centred solution (Section V) of `repaired` with every culprit put at
  /// its `Move::to` (so the objects still loose are centred around the moved
  /// ones; with `Place::centred`, simply the centred solution of `repaired`); no
  /// boxes when `impossible`.
  Solution solution;
  /// One per culprit, in the order of `search.culprits()`.
  std::vector<Move> moves;
  Place place = Place::nearest;
  /// The largest displacement of the moves (0 without moves).
  Fixed displacement;
};

/// `find_culprits`, then where to put the chosen culprits (`options.place`) and
/// every other object (`solution`). Throws like `find_culprits`.
///
/// `Place::nearest` decides each axis on its own (the axes share no constraint),
/// on the 1e-6 grid (the repaired network read with strict `x < c` as
/// `x <= c - 1e-6`, as `solve` does, so the boxes satisfy strict bounds), in
/// three steps, each exact and each keeping what the earlier ones chose:
///  1. sizes: for each culprit in order, its length as near as the knowledge
///     allows to the lengths its observation allows (kept when they meet);
///  2. the largest shift of any culprit point on the axis, least;
///  3. each point in turn (culprits in order, start then end), the value nearest
///     its observation.
/// Every step reads bounds of the closed network restricted to the culprits'
/// points and the origin, to which it adds difference edges (docs/recover.md).
/// On an axis with no placement on the grid (a gap below 1e-6), or whose nearest
/// values lie beyond 1e9 in magnitude (the format's range, which the pins must
/// keep), the culprits keep their centred places there and a note says so.
Recovery recommend_recovery(const Problem& problem, const RecoverOptions& options = {});
/// The same, with the problem's check already made, so that it is not made
/// twice: `checked` is what `problem.network(options.grid).add_all(problem.constraints)`
/// answered (a refusal is taken as it is; an acceptance is checked again, to
/// build the network). Throws InvalidConstraint when `checked` does not hold one
/// id per constraint of the problem.
Recovery recommend_recovery(const Problem& problem, const AddResult& checked,
                            const RecoverOptions& options = {});
/// The same for a network and the constraints it refused: see `find_culprits`.
Recovery recommend_recovery(const Network& net, std::span<const Constraint> more,
                            const RecoverOptions& options = {});

}  // namespace araplus
