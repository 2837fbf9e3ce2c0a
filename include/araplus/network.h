// SPDX-License-Identifier: MIT
// An ARA+ network: objects as D-dimensional boxes and constraints between them,
// kept consistent per axis (the metric translation) by potentials, and closed
// into a Stn per axis when a question needs all pairs.
#pragma once

#include <array>
#include <cstddef>
#include <iterator>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/constraint.h"
#include "araplus/johnson.h"
#include "araplus/names.h"
#include "araplus/packed.h"
#include "araplus/potentials.h"
#include "araplus/stn.h"

namespace araplus {

/// `start` or `end` (Side is in edges.h).
std::string_view to_string(Side s);

/// A constraint as a network numbered it.
struct ConstraintEntry {
  ConstraintId id;
  Constraint constraint;
};

/// The constraints a network keeps, in the order added: a view of the network,
/// valid until it changes. Each element is a ConstraintEntry (`e.id`,
/// `e.constraint`), unpacked from the network's packed form on access: a value,
/// whose source's strings are allocated afresh.
class KeptConstraints {
 public:
  class iterator {
   public:
    using iterator_concept = std::random_access_iterator_tag;
    using iterator_category = std::input_iterator_tag;  // its reference is a value
    using value_type = ConstraintEntry;
    using reference = ConstraintEntry;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    ConstraintEntry operator*() const { return {ids_[i_], (*constraints_)[i_]}; }
    ConstraintEntry operator[](difference_type k) const { return *(*this + k); }
    iterator& operator++() { return ++i_, *this; }
    iterator operator++(int) { return {ids_, constraints_, i_++}; }
    iterator& operator--() { return --i_, *this; }
    iterator operator--(int) { return {ids_, constraints_, i_--}; }
    iterator& operator+=(difference_type k) { return i_ += static_cast<std::size_t>(k), *this; }
    iterator& operator-=(difference_type k) { return i_ -= static_cast<std::size_t>(k), *this; }
    friend iterator operator+(iterator x, difference_type k) { return x += k; }
    friend iterator operator+(difference_type k, iterator x) { return x += k; }
    friend iterator operator-(iterator x, difference_type k) { return x -= k; }
    friend difference_type operator-(iterator x, iterator y) {
      return static_cast<difference_type>(x.i_) - static_cast<difference_type>(y.i_);
    }
    friend bool operator==(iterator x, iterator y) { return x.i_ == y.i_; }
    friend auto operator<=>(iterator x, iterator y) { return x.i_ <=> y.i_; }

   private:
    friend class KeptConstraints;
    // The network's own members: an iterator outlives the view it came from.
    iterator(const ConstraintId* ids, const detail::PackedConstraints* constraints, std::size_t i)
        : ids_(ids), constraints_(constraints), i_(i) {}
    const ConstraintId* ids_ = nullptr;
    const detail::PackedConstraints* constraints_ = nullptr;
    std::size_t i_ = 0;
  };

  KeptConstraints(std::span<const ConstraintId> ids, const detail::PackedConstraints& constraints)
      : ids_(ids), constraints_(&constraints) {}
  std::size_t size() const { return ids_.size(); }
  bool empty() const { return ids_.empty(); }
  ConstraintEntry operator[](std::size_t i) const { return {ids_[i], (*constraints_)[i]}; }
  ConstraintEntry front() const { return (*this)[0]; }
  ConstraintEntry back() const { return (*this)[size() - 1]; }
  iterator begin() const { return {ids_.data(), constraints_, 0}; }
  iterator end() const { return {ids_.data(), constraints_, size()}; }

 private:
  std::span<const ConstraintId> ids_;
  const detail::PackedConstraints* constraints_;
};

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
  /// The constraints of the conflict themselves, in the order of `conflict()`:
  /// the kept ones and the refused ones alike, each with its source when it was
  /// read from text. (A refused constraint is not in the network, which is left
  /// exactly as it was; its record travels with the result.)
  std::span<const ConstraintEntry> conflicting() const { return conflicting_; }
  /// The constraint of the conflict with this id, or nullptr.
  const ConstraintEntry* find(ConstraintId id) const;

  AddResult() = default;
  /// The result of a layer that numbers constraints (a Network, the sparse path
  /// of scene.h): accepted when `conflict` is empty.
  /// `conflicting` holds the constraints of `conflict`, in its order.
  AddResult(std::vector<ConstraintId> ids, std::vector<ConstraintId> conflict = {},
            int conflict_axis = -1, std::vector<ConstraintEntry> conflicting = {})
      : ids_(std::move(ids)),
        conflict_(std::move(conflict)),
        conflicting_(std::move(conflicting)),
        conflict_axis_(conflict_axis) {}

 private:
  std::vector<ConstraintId> ids_;
  std::vector<ConstraintId> conflict_;
  std::vector<ConstraintEntry> conflicting_;
  int conflict_axis_ = -1;
};

/// A consistent ARA+ network of boxes in 1, 2 or 3 dimensions.
///
/// A box network is D independent interval networks that share object names:
/// each axis is a network of difference constraints over the origin and the
/// two endpoints of every object's interval on that axis (`2n + 1` points).
/// Every constraint is translated to difference edges per axis exactly as the
/// format contract's table says (convex disjunctions through Ligozat's
/// lattice), tagged with the constraint's id.
///
/// Each question is answered by the cheapest exact method. An axis keeps its
/// edges and their potentials, up to date as constraints come (Cotton and
/// Maler's propagation touches only the points an edge lowers, a large batch
/// takes one label-correcting pass): that decides consistency. The ranges
/// against the origin come from two Dijkstras on reduced weights, once per
/// change; one pairwise distance (`length`) from one. The closed all-pairs
/// matrix of an axis (`axis`, a Stn) is built only when a question needs all
/// pairs (rigidity, placement, recovery), by the kernel Stn::add_batch finds
/// cheaper for its size and density, and from then on kept closed as
/// constraints come. So checking a scene of any size costs memory linear in
/// its constraints.
///
/// Invariants: the network is always consistent; a constraint that would make
/// it inconsistent is rejected and leaves the network exactly as it was.
/// Objects have intervals of positive length on every axis. Copies are deep and
/// independent. Const questions fill those caches, so a Network shared between
/// threads needs a lock even when only read.
///
/// Grid semantics (`grid > 0`): every strict `x < y` is read as `x + grid <= y`,
/// as an implementation on integer coordinates does. The default 0 is exact.
class Network {
 public:
  /// An empty network. Throws InvalidConstraint for dimensions other than 1, 2, 3
  /// or a negative grid.
  explicit Network(int dimensions = 2, Fixed grid = Fixed());
  /// The same, with object ids of `family` (how `Problem::network` makes a network
  /// whose ids are the problem's).
  Network(int dimensions, Fixed grid, IdFamily family);

  int dimensions() const { return dimensions_; }
  Fixed grid() const { return grid_; }
  IdFamily family() const { return family_; }

  // --- Objects -------------------------------------------------------------
  /// Makes room for `objects` objects in all (and in the closed matrices, once
  /// built: see Stn::reserve). Changes nothing else.
  void reserve(std::size_t objects);
  /// A new object. Throws InvalidConstraint when the name is taken. O(D) amortised
  /// (O(D N) once a closed matrix is built).
  ObjectId add_object(std::string name);
  std::optional<ObjectId> find(std::string_view name) const;
  std::size_t object_count() const { return names_.size(); }
  /// The object with this index. Throws InvalidConstraint when there is none.
  ObjectId object(std::size_t index) const;
  /// Throws InvalidConstraint unless `o` is an object of this network: an id of
  /// another network (another family), or beyond the objects, is refused.
  void check(ObjectId o) const;
  /// Throws InvalidConstraint for an axis the network does not have.
  void check_axis(int axis) const;
  const std::string& name(ObjectId o) const {
    check(o);
    return names_[o.index()];
  }
  /// A fixed object is immovable: its `At` constraints are never culprits.
  void set_fixed(ObjectId o, bool fixed = true) {
    check(o);
    fixed_[o.index()] = fixed;
  }
  bool is_fixed(ObjectId o) const {
    check(o);
    return fixed_[o.index()];
  }

  // --- Constraints ---------------------------------------------------------
  /// Adds one constraint, its edges' potentials propagated incrementally (about
  /// the points they lower; O(D N^2) more per axis whose matrix is built). Throws
  /// InvalidConstraint for a malformed one, changing nothing: an empty or
  /// non-convex relation, bounds on a disjunction, an empty range, a relation,
  /// `Size` or `At` bound on an axis the network does not have (a `y` relation in
  /// a 1-D network), or an object of another network.
  AddResult add(Constraint c);
  /// Adds all the constraints or none. Chooses per axis between incremental
  /// propagation (fewer edges than points) and one label-correcting pass over
  /// the axis (and one reclosure of a built matrix). Refused, `cs` is left as
  /// it was; accepted, it is emptied and its memory given back (the network
  /// keeps the constraints packed, in about a tenth of a vector's bytes).
  AddResult add_all(std::vector<Constraint>&& cs);
  /// The same, packing a copy of each constraint kept (none when refused).
  AddResult add_all(std::span<const Constraint> cs);
  /// Removes a kept constraint: O(edges) per axis (the potentials stay valid;
  /// no pass), and the closed matrices dropped (built again when asked).
  /// Throws InvalidConstraint when `id` is not kept, and RangeError (naming
  /// it), changing nothing, when the bounds left would sum past the exact
  /// range: a pair that loses its tightest bound counts its next one, which
  /// may be larger in magnitude.
  void remove(ConstraintId id);
  /// Removes all of `ids` or none, at the cost of one `remove` (a frame's
  /// observations taken back out, say); an id given twice counts once. Throws
  /// as `remove` does, changing nothing: InvalidConstraint naming the first id
  /// not kept, RangeError naming the first id, in the order given, whose
  /// removal with those before it passes the range.
  void remove_all(std::span<const ConstraintId> ids);
  /// The constraint kept under `id` (its `source` says where it was written), or
  /// nothing when the network does not keep it (refused constraints travel in
  /// their AddResult: `AddResult::find`). O(log kept) and the unpacking.
  std::optional<Constraint> find(ConstraintId id) const;
  /// The kept constraints, in the order they were added.
  KeptConstraints constraints() const { return {kept_ids_, kept_}; }

  /// The difference edges of `c` on each axis, as `add` would impose them
  /// (tagged `Stn::kInternal`). Throws InvalidConstraint for a malformed one.
  std::array<std::vector<Edge>, kMaxDimensions> metric(const Constraint& c) const;

  // --- Bounds --------------------------------------------------------------
  /// The closed all-pairs matrix of an axis, built at the first call after a
  /// removal or since the network was made (O(N^3) by the dense kernel, or
  /// Johnson's method on sparse axes), then kept closed. Throws
  /// InvalidConstraint for an axis the network does not have.
  const Stn& axis(int a) const;
  /// True when the closed matrix of axis `a` is built (a question of cost only).
  bool is_closed(int a) const { return axes_[a].closed.has_value(); }
  /// The point of an endpoint on every axis (the layout of edges.h).
  PointId point(ObjectId o, int /*axis*/, Side s) const { return endpoint(o, s); }
  /// The edges of an axis, in the order added: every object's positive length
  /// (tagged kInternal) when it was added, and each kept constraint's.
  std::span<const Edge> edges(int a) const { return axes_[a].potentials.edges(); }
  /// Feasible potentials of an axis's edges, one per point: packed PathWeights
  /// with `h[v] <= h[u] + w` for every edge `u -> v` of weight `w`, kept as
  /// edges come (what `origin_bounds` and AnchoredEdges search with).
  std::span<const Wide> potentials(int a) const { return axes_[a].potentials.potentials(); }
  /// The admissible values of one endpoint: the matrix's entry when built, else
  /// from the axis's bounds against the origin (two Dijkstras after a change,
  /// then O(1)). Throws InvalidConstraint for an object of another network or
  /// an axis the network does not have.
  Range range(ObjectId o, int axis, Side s) const;
  /// The admissible lengths of an object's interval on an axis (two Dijkstras,
  /// or the matrix's entries when built).
  Range length(ObjectId o, int axis) const;
  /// True when all endpoints of `o` are fixed to single values.
  bool is_exact(ObjectId o) const;

 private:
  // The index of `id` among the kept constraints, or their count.
  std::size_t index_of(ConstraintId id) const;
  // Checks, numbers and adds the edges of `cs`, and keeps them when accepted.
  AddResult commit(std::span<const Constraint> cs, bool batch);
  // Packs `cs` under `ids`; on a throw changes nothing.
  void keep(std::span<const ConstraintId> ids, std::span<const Constraint> cs);
  // The constraints named by `conflict`: kept ones, and those of `added`, whose
  // ids start at `first`.
  std::vector<ConstraintEntry> conflicting(std::span<const Constraint> added, std::uint32_t first,
                                           const std::vector<ConstraintId>& conflict) const;

  int dimensions_;
  Fixed grid_;
  IdFamily family_;
  // One axis: its edges in the order added (as one Stn would hold them) with
  // their potentials and the magnitude guard, and two answers built when asked:
  // the bounds against the origin (dropped on every change) and the closed
  // matrix (kept closed once built, dropped on removal).
  struct Axis {
    mutable detail::IncrementalPotentials potentials;  // mutable: its Dijkstra's scratch
    LazyMagnitudeGuard guard;
    mutable std::optional<OriginBounds> bounds;
    mutable std::optional<Stn> closed;
  };
  // Whether a batch of `added` new edges on an axis of `edges` edges in all
  // (new ones included) is checked by one label-correcting pass rather than
  // edge by edge: from a quarter of the axis on. One edge at a time can lower
  // every earlier point (a chain written from its end), which makes it
  // quadratic; the pass costs about the axis's edges.
  static bool one_pass(bool batch, std::size_t added, std::size_t edges);
  // What an addition changed in the guards, per axis: the trail of changes, or,
  // where a batch is a quarter of the axis or more (its trail would outweigh
  // counting the rest again), a recount of the kept edges.
  struct Counted {
    std::array<LazyMagnitudeGuard::Change, kMaxDimensions> change;
    std::array<bool, kMaxDimensions> recount{};
  };
  // Undoes an addition to axes 0..last: the edges past `kept[a]`, and the
  // guard's changes.
  void abandon(int last, const std::array<std::size_t, kMaxDimensions>& kept,
               const Counted& counted);

  std::array<Axis, kMaxDimensions> axes_;
  std::vector<std::string> names_;
  detail::NameTable index_;  // names_ by name
  std::vector<bool> fixed_;
  // The kept constraints and their ids, in the order added (ids increase).
  detail::PackedConstraints kept_;
  std::vector<ConstraintId> kept_ids_;
  std::uint32_t next_id_ = 0;
};

}  // namespace araplus
