// SPDX-License-Identifier: MIT
// The constraints of an ARA+ network as values: a box relation between two
// objects (one interval relation per axis), `Size`, and `At`.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "araplus/bound.h"
#include "araplus/relation.h"

namespace araplus {

inline constexpr int kMaxDimensions = 3;

/// The family of a set of object ids: a Problem, the networks made from it and
/// all their copies share one; every other network or problem has its own, so
/// that an id of one is refused by another (with InvalidConstraint).
class IdFamily {
 public:
  /// A family no other has: drawn from a process-wide counter (thread-safe).
  static IdFamily fresh();
  constexpr std::uint32_t value() const { return value_; }
  friend constexpr bool operator==(IdFamily, IdFamily) = default;

 private:
  constexpr explicit IdFamily(std::uint32_t v) : value_(v) {}
  std::uint32_t value_;
};

/// An object of a network: a box. Created only by a Network or a Problem; valid
/// in the networks and problems of its family.
class ObjectId {
 public:
  constexpr std::uint32_t index() const { return index_; }
  constexpr IdFamily family() const { return family_; }
  /// Ordered by index (ids of one family are compared).
  friend constexpr auto operator<=>(ObjectId x, ObjectId y) { return x.index_ <=> y.index_; }
  friend constexpr bool operator==(ObjectId x, ObjectId y) {
    return x.index_ == y.index_ && x.family_ == y.family_;
  }

 private:
  friend class Network;
  friend struct Problem;
  constexpr ObjectId(std::uint32_t index, IdFamily family) : index_(index), family_(family) {}
  std::uint32_t index_;
  IdFamily family_;
};

/// A constraint of a network, as the network numbered it. Made by the layers that
/// number constraints (a Network, the sparse path), each with `from_tag`.
class ConstraintId {
 public:
  /// The id of the constraint whose difference edges carry `tag` (edges.h).
  static constexpr ConstraintId from_tag(std::uint32_t tag) { return ConstraintId(tag); }
  constexpr std::uint32_t value() const { return value_; }
  friend constexpr auto operator<=>(ConstraintId, ConstraintId) = default;

 private:
  constexpr explicit ConstraintId(std::uint32_t value) : value_(value) {}
  std::uint32_t value_;
};

/// Where a constraint was written: a line of a file (64-bit, as in Diagnostic),
/// and the line's text.
struct SourceLocation {
  std::string file;
  std::int64_t line = 0;
  std::int64_t column = 0;
  std::string text;
  friend bool operator==(const SourceLocation&, const SourceLocation&) = default;
};

/// The relation on one axis: a convex set of atoms, and for an atom optionally
/// one range per bound slot (see `AtomInfo::slots`).
///
/// Without bounds every slot takes its default `(0, inf)`; with bounds,
/// `relation` must be atomic and the first `info(atom).slot_count` entries of
/// `slots` are used.
struct AxisRelation {
  Relation relation = Relation::all();
  bool bounded = false;
  std::array<Range, 3> slots{};

  static AxisRelation of(Relation r) { return {r, false, {}}; }
  static AxisRelation atom(Atom a, std::array<Range, 3> slots) { return {a, true, slots}; }
  friend bool operator==(const AxisRelation&, const AxisRelation&) = default;
};

/// `a <r_x, r_y, ...> b`: one axis relation per axis of the network.
struct BoxRelation {
  ObjectId a;
  ObjectId b;
  std::array<AxisRelation, kMaxDimensions> axes{};
  friend bool operator==(const BoxRelation&, const BoxRelation&) = default;
};

/// `object Size[...]`: the length of the object's interval on each axis.
struct SizeConstraint {
  ObjectId object;
  std::array<Range, kMaxDimensions> length{};
  friend bool operator==(const SizeConstraint&, const SizeConstraint&) = default;
};

/// `object At[...]`: the coordinates of the lower corner (`start`, each axis's
/// `-` point) and of the upper corner (`end`, each axis's `+` point).
struct AtConstraint {
  ObjectId object;
  std::array<Range, kMaxDimensions> start{};
  std::array<Range, kMaxDimensions> end{};
  friend bool operator==(const AtConstraint&, const AtConstraint&) = default;
};

/// A constraint and where it was written (nothing for one built in code).
struct Constraint {
  std::variant<BoxRelation, SizeConstraint, AtConstraint> what;
  std::optional<SourceLocation> source;
  /// Field by field, the source included.
  friend bool operator==(const Constraint&, const Constraint&) = default;
};

/// The axis relations of one disjunct of a Disjunction: one convex relation per
/// axis (an atom may carry bounds), as in a BoxRelation.
using Disjunct = std::array<AxisRelation, kMaxDimensions>;

/// `a r b` where r is not convex: the constraint holds when one of its disjuncts
/// holds (`A <{b,bi}, *> B`, `A apart B`). Each disjunct is a convex box
/// relation, so a choice of one disjunct per Disjunction (a scenario) is a
/// network of the convex kind. Decided by search (search.h).
struct Disjunction {
  ObjectId a;
  ObjectId b;
  std::vector<Disjunct> disjuncts;
  std::optional<SourceLocation> source;

  /// The disjunct `k` as a convex constraint, with the disjunction's source.
  Constraint choose(std::size_t k) const { return {BoxRelation{a, b, disjuncts[k]}, source}; }
};

}  // namespace araplus
