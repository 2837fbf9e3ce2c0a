// SPDX-License-Identifier: MIT
// Bounds against the origin added on top of a closed Stn in O(N) each: the fast
// path for pinning points (centred placement) and for At constraints (culprit
// search), whose edges all touch the origin.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "araplus/stn.h"

namespace araplus {

/// A closed Stn plus edges that each start or end at the origin, kept closed,
/// backtrackable.
///
/// Why it is exact: a simple path that uses an added edge passes through the
/// origin, so it is a path to the origin followed by a path from it. With
/// `down[i]` the tightest bound on `x_0 - x_i` and `up[j]` the tightest on
/// `x_j - x_0`, the closure is `d'(i,j) = min(d(i,j), down[i] + up[j])`, and an
/// added edge `p -> 0` of weight `w` only lowers `down[i]` to `d(i,p) + w`
/// (symmetrically `0 -> q`). So an addition costs O(N), and a query O(1),
/// against O(N^2) for an addition to the Stn itself.
///
/// Each bound remembers the tag of the edge that set it (kInternal: the base's
/// own), so that a rejected edge names the other end of its negative cycle (the
/// culprit search learns its conflicts so). Levels as in Stn: `pop_level()`
/// restores every bound and tag as at the matching `push_level()`, in
/// O(changes). Holds a reference to the base, which must outlive it and not
/// change. Copies are cheap (vectors of N words). A rejected addition changes
/// nothing.
class AnchoredStn {
 public:
  explicit AnchoredStn(const Stn& base);

  /// Adds `e`, which must start or end at the origin. Returns false, changing
  /// nothing, when it would close a negative cycle; then sets `*blocker` (when
  /// given) to the tag of the bound the cycle runs through.
  bool add(const Edge& e, std::uint32_t* blocker = nullptr);
  /// Adds all edges or none.
  bool add(std::span<const Edge> edges);

  /// The tightest bound on `x_to - x_from`.
  Bound distance(PointId from, PointId to) const {
    return std::min(base_->distance(from, to), down_[from.index()] + up_[to.index()]);
  }
  /// The admissible values of `x_p`.
  Range range(PointId p) const { return Range::from_bounds(down_[p.index()], up_[p.index()]); }
  const Stn& base() const { return *base_; }

  // --- Backtracking --------------------------------------------------------
  void push_level() { levels_.push_back(trail_.size()); }
  /// Precondition: `levels() > 0`.
  void pop_level();
  /// Keeps the changes since the matching push. Precondition: `levels() > 0`.
  void commit_level();
  std::size_t levels() const { return levels_.size(); }

 private:
  // Lowers up_[j] (or down_[j]) to `b`, set by `tag`, recording the old values.
  void lower(bool up, std::size_t j, Bound b, std::uint32_t tag);

  struct Change {
    std::uint32_t index;  // the point, with kUpBit set for up_
    std::uint32_t tag;
    Bound old;
  };
  static constexpr std::uint32_t kUpBit = 0x80000000u;

  const Stn* base_;
  std::vector<Bound> up_;    // x_j - x_0 <= up_[j]
  std::vector<Bound> down_;  // x_0 - x_i <= down_[i]
  std::vector<std::uint32_t> up_tag_, down_tag_;
  std::vector<Change> trail_;
  std::vector<std::size_t> levels_;
};

}  // namespace araplus
