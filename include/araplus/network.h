// SPDX-License-Identifier: MIT
// An ARA+ network: objects as D-dimensional boxes and constraints between them,
// kept consistent and closed as one Stn per axis (the metric translation).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "araplus/constraint.h"
#include "araplus/stn.h"

namespace araplus {

/// The outcome of adding constraints: the ids the network gave them, in order
/// (also when rejected, so a conflict can be traced back to the input), and on
/// rejection the ids of an irreducible inconsistent subset: the constraints
/// cannot all hold, and without any one of them the rest can. Sorted.
class AddResult {
 public:
  explicit operator bool() const { return conflict_.empty(); }
  std::span<const ConstraintId> ids() const { return ids_; }
  const std::vector<ConstraintId>& conflict() const { return conflict_; }
  /// The axis on which the conflict lies (a negative cycle never leaves its axis).
  int conflict_axis() const { return conflict_axis_; }

  AddResult() = default;
  /// The result of a layer that numbers constraints (a Network, the sparse path
  /// of scene.h): accepted when `conflict` is empty.
  AddResult(std::vector<ConstraintId> ids, std::vector<ConstraintId> conflict = {},
            int conflict_axis = -1)
      : ids_(std::move(ids)), conflict_(std::move(conflict)), conflict_axis_(conflict_axis) {}

 private:
  std::vector<ConstraintId> ids_;
  std::vector<ConstraintId> conflict_;
  int conflict_axis_ = -1;
};

/// A consistent ARA+ network of boxes in 1, 2 or 3 dimensions.
///
/// A box network is D independent interval networks that share object names:
/// each axis has its own Stn over the origin and the two endpoints of every
/// object's interval on that axis (`2n + 1` points). Every constraint is
/// translated to difference edges per axis exactly as the format contract's
/// table says (convex disjunctions through Ligozat's lattice), tagged with the
/// constraint's id.
///
/// Invariants: the network is always consistent and every axis closed; a
/// constraint that would make it inconsistent is rejected and leaves the network
/// exactly as it was. Objects have intervals of positive length on every axis.
/// Copies are deep (O(D N^2)) and independent.
///
/// Grid semantics (`grid > 0`): every strict `x < y` is read as `x + grid <= y`,
/// as an implementation on integer coordinates does. The default 0 is exact.
class Network {
 public:
  explicit Network(int dimensions = 2, Fixed grid = 0);

  int dimensions() const { return dimensions_; }
  Fixed grid() const { return grid_; }

  // --- Objects -------------------------------------------------------------
  /// Makes room for `objects` objects in all, so that adding them does not regrow
  /// the axes' matrices (see Stn::reserve). Changes nothing else.
  void reserve(std::size_t objects);
  /// A new object. Throws InvalidConstraint when the name is taken. O(D N) amortised.
  ObjectId add_object(std::string name);
  std::optional<ObjectId> find(std::string_view name) const;
  std::size_t object_count() const { return names_.size(); }
  ObjectId object(std::size_t index) const;
  const std::string& name(ObjectId o) const { return names_[o.index()]; }
  /// A fixed object is immovable: its `At` constraints are never culprits.
  void set_fixed(ObjectId o, bool fixed = true) { fixed_[o.index()] = fixed; }
  bool is_fixed(ObjectId o) const { return fixed_[o.index()]; }

  // --- Constraints ---------------------------------------------------------
  /// Adds one constraint, propagated incrementally (O(D N^2)). Throws
  /// InvalidConstraint for a malformed one, changing nothing.
  AddResult add(Constraint c);
  /// Adds all the constraints or none. Chooses per axis between incremental
  /// propagation (fewer edges than points) and one full closure (O(N^3)).
  AddResult add_all(std::vector<Constraint> cs);
  /// Removes a kept constraint and recloses (O(D N^3)). Throws InvalidConstraint
  /// when `id` is not kept.
  void remove(ConstraintId id);
  /// The constraint kept under `id`, or nullptr.
  const Constraint* find(ConstraintId id) const;
  struct Entry {
    ConstraintId id;
    Constraint constraint;
  };
  /// The kept constraints, in the order they were added.
  std::span<const Entry> constraints() const { return entries_; }

  /// The difference edges of `c` on each axis, as `add` would impose them
  /// (tagged `Stn::kInternal`). Throws InvalidConstraint for a malformed one.
  std::array<std::vector<Edge>, kMaxDimensions> metric(const Constraint& c) const;

  // --- Bounds --------------------------------------------------------------
  const Stn& axis(int a) const { return axes_[a]; }
  PointId point(ObjectId o, int axis, Side s) const {
    return axes_[axis].point(endpoint(o, s).index());
  }
  /// The admissible values of one endpoint.
  Range range(ObjectId o, int axis, Side s) const { return axes_[axis].range(point(o, axis, s)); }
  /// The admissible lengths of an object's interval on an axis.
  Range length(ObjectId o, int axis) const;
  /// True when all endpoints of `o` are fixed to single values.
  bool is_exact(ObjectId o) const;

 private:
  AddResult commit(std::vector<Constraint> cs, bool batch);
  // Shrinks the tags of a negative cycle on `axis` (among the kept edges and
  // `added`) to an irreducible inconsistent set: without any one, the rest holds
  // on every axis. Sets `axis` to the axis of the final set's cycle.
  std::vector<std::uint32_t> irreducible(
      int& axis, std::vector<std::uint32_t> conflict,
      const std::array<std::vector<Edge>, kMaxDimensions>& added) const;

  int dimensions_;
  Fixed grid_;
  std::array<Stn, kMaxDimensions> axes_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::uint32_t> index_;
  std::vector<bool> fixed_;
  std::vector<Entry> entries_;
  std::uint32_t next_id_ = 0;
};

}  // namespace araplus
