// SPDX-License-Identifier: MIT
// The scene layer above the network: a whole problem checked on the sparse path
// (`SparseScene`), from the same translation and the same rules as a Network but
// without any N^2 matrix, for scenes too large for dense closures.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "araplus/edges.h"
#include "araplus/johnson.h"
#include "araplus/network.h"
#include "araplus/problem.h"

namespace araplus {

/// Which path `ara check` takes: above this many objects, `SparseScene` (dense
/// matrices of (2n + 1)^2 words per axis, 3.2 GB per axis at 10,000 objects, are
/// not built); at or below it, a Network.
inline constexpr std::size_t kSparseObjects = 2000;
/// True when a check of `objects` objects, asking only for consistency, conflicts
/// and bounds against the origin, goes to `SparseScene` (more than kSparseObjects).
/// Rigidity, pairwise distances, placement and recovery need the dense closure.
inline bool use_sparse_check(std::size_t objects) { return objects > kSparseObjects; }

/// A problem checked on the sparse path: the edges of every axis, exactly as a
/// Network would translate them, and from them, without any N^2 matrix, the
/// answers of `Network::add_all` on a fresh network: consistency, the same
/// irreducible conflict (the same ids, the same axis), and every endpoint's range.
/// Memory linear in the number of constraints.
class SparseScene {
 public:
  /// Translates and checks `p` (with grid semantics `grid`, as `Network`).
  /// Throws what `p.network(grid).add_all(p.constraints)` would throw, with the
  /// same message: InvalidConstraint for a malformed constraint, RangeError when
  /// an axis's bounds sum past the exact range (naming the constraint as
  /// Network does). Cost: one label-correcting pass and two Dijkstras per axis
  /// when consistent; a conflict costs what the Network's does (one more pass
  /// for the cycle, then the deletion filter on the cycle's constraints only).
  explicit SparseScene(const Problem& p, Fixed grid = Fixed());

  explicit operator bool() const { return static_cast<bool>(result_); }
  /// The ids (constraint `i` of the problem has id `i`) and, when inconsistent,
  /// the conflict and its axis, equal to those of `Network::add_all`.
  const AddResult& result() const { return result_; }
  int dimensions() const { return dimensions_; }
  std::size_t object_count() const { return objects_; }
  /// The admissible values of one endpoint, as `Network::range`. Precondition:
  /// consistent, `o` below `object_count()`, `axis` below `dimensions()`.
  Range range(ObjectId o, int axis, Side s) const {
    return bounds_[axis].range(2 * o.index() + (s == Side::start ? 1 : 2));
  }
  /// The difference edges of one axis: each object's positive length first
  /// (tagged kInternal), then the constraints' in order, tagged by index.
  std::span<const Edge> edges(int axis) const { return edges_[axis]; }

 private:
  int dimensions_;
  std::size_t objects_;
  std::array<std::vector<Edge>, kMaxDimensions> edges_;
  std::array<OriginBounds, kMaxDimensions> bounds_;
  AddResult result_;
};

}  // namespace araplus
