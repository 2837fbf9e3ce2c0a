// SPDX-License-Identifier: MIT
// Bounds against the origin added on top of a closed Stn in O(N) each: the fast
// path for pinning points (centred placement) and for At constraints (culprit
// search), whose edges all touch the origin.
#pragma once

#include <span>
#include <vector>

#include "araplus/stn.h"

namespace araplus {

/// A closed Stn plus edges that each start or end at the origin, kept closed.
///
/// Why it is exact: a simple path that uses an added edge passes through the
/// origin, so it is a path to the origin followed by a path from it. With
/// `down[i]` the tightest bound on `x_0 - x_i` and `up[j]` the tightest on
/// `x_j - x_0`, the closure is `d'(i,j) = min(d(i,j), down[i] + up[j])`, and an
/// added edge `p -> 0` of weight `w` only lowers `down[i]` to `d(i,p) + w`
/// (symmetrically `0 -> q`). So an addition costs O(N), and a query O(1),
/// against O(N^2) for an addition to the Stn itself.
///
/// Holds a reference to the base, which must outlive it and not change. Copies
/// are cheap (two vectors of N words). A rejected addition changes nothing.
class AnchoredStn {
 public:
  explicit AnchoredStn(const Stn& base);

  /// Adds `e`, which must start or end at the origin. Returns false, changing
  /// nothing, when it would close a negative cycle.
  bool add(const Edge& e);
  /// Adds all edges or none.
  bool add(std::span<const Edge> edges);

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const;
  /// The admissible values of `x_p`.
  Range range(PointId p) const { return Range::from_bounds(down_[p.index()], up_[p.index()]); }
  const Stn& base() const { return *base_; }

 private:
  const Stn* base_;
  std::vector<Bound> up_;    // x_j - x_0 <= up_[j]
  std::vector<Bound> down_;  // x_0 - x_i <= down_[i]
};

}  // namespace araplus
