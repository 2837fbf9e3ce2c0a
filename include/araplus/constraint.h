// SPDX-License-Identifier: MIT
// The constraints of an ARA+ network as values: a box relation between two
// objects (one interval relation per axis), `Size`, and `At`.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "araplus/bound.h"
#include "araplus/relation.h"

namespace araplus {

inline constexpr int kMaxDimensions = 3;

/// An object of a network: a box. Created only by a Network or a Problem.
class ObjectId {
 public:
  constexpr std::uint32_t index() const { return index_; }
  friend constexpr auto operator<=>(ObjectId, ObjectId) = default;

 private:
  friend class Network;
  friend struct Problem;
  constexpr explicit ObjectId(std::uint32_t index) : index_(index) {}
  std::uint32_t index_;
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

/// Where a constraint was written: a line of a file, and the line's text.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string text;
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
};

/// `a <r_x, r_y, ...> b`: one axis relation per axis of the network.
struct BoxRelation {
  ObjectId a;
  ObjectId b;
  std::array<AxisRelation, kMaxDimensions> axes{};
};

/// `object Size[...]`: the length of the object's interval on each axis.
struct SizeConstraint {
  ObjectId object;
  std::array<Range, kMaxDimensions> length{};
};

/// `object At[...]`: the coordinates of the lower corner (`start`, each axis's
/// `-` point) and of the upper corner (`end`, each axis's `+` point).
struct AtConstraint {
  ObjectId object;
  std::array<Range, kMaxDimensions> start{};
  std::array<Range, kMaxDimensions> end{};
};

/// A constraint and where it was written (nothing for one built in code).
struct Constraint {
  std::variant<BoxRelation, SizeConstraint, AtConstraint> what;
  std::optional<SourceLocation> source;
};

}  // namespace araplus
