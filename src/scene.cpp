// SPDX-License-Identifier: MIT
#include "araplus/scene.h"

namespace araplus {

SparseScene::SparseScene(const Problem& p, Fixed grid)
    : dimensions_(p.dimensions), objects_(p.names.size()) {
  check_network_shape(p.dimensions, grid);
  const std::size_t points = point_count(objects_);
  for (int ax = 0; ax < dimensions_; ++ax) {
    std::vector<Edge>& out = edges_[ax];
    out.reserve(objects_ + 4 * p.constraints.size());
    for (std::size_t k = 0; k < objects_; ++k) out.push_back(positive_length(p.id(k), grid));
  }
  // The Network's own translation and checks, constraint i tagged i.
  std::vector<ConstraintId> all_ids;
  all_ids.reserve(p.constraints.size());
  for (std::size_t i = 0; i < p.constraints.size(); ++i) {
    check_constraint(p.constraints[i], dimensions_, objects_, p.family);
    const auto tag = static_cast<std::uint32_t>(i);
    translate(p.constraints[i], dimensions_, grid, tag,
              std::span(edges_.data(), static_cast<std::size_t>(dimensions_)));
    all_ids.push_back(ConstraintId::from_tag(tag));
  }
  // Axis by axis as Network::commit does: the magnitude guard, then consistency;
  // the first inconsistent axis gives the conflict.
  for (int ax = 0; ax < dimensions_; ++ax) {
    const std::span<const Edge> all = edges_[ax];
    MagnitudeGuard guard;
    std::vector<MagnitudeGuard::Change> changes;
    try {
      for (const Edge& e : all) guard.count(e, changes);
    } catch (const ExactRangeError& e) {
      throw_located(e, p.constraints, 0);
    }
    bounds_[ax] = origin_bounds(all, points);
    if (bounds_[ax].consistent) continue;
    // The edges Stn::reject would search: all of them after a batch, or, when the
    // Network propagates one at a time (fewer constraint edges than points), those
    // up to the first one that closes a cycle.
    std::size_t used = all.size();
    if (!Stn::batch_pays(all.size() - objects_, points)) {
      std::size_t lo = objects_, hi = all.size();  // prefix of `lo` consistent, of `hi` not
      while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        (edges_consistent(all.first(mid), points) ? lo : hi) = mid;
      }
      used = hi;
    }
    std::vector<std::uint32_t> conflict = negative_cycle(all.first(used), points);
    // The same irreducible conflict as Network::add_all, from the same edges.
    int axis = ax;
    conflict =
        irreducible(std::move(conflict),
                    std::span(edges_.data(), static_cast<std::size_t>(dimensions_)), points, axis);
    std::vector<ConstraintId> ids;
    for (std::uint32_t t : conflict) ids.push_back(ConstraintId::from_tag(t));
    result_ = AddResult(std::move(all_ids), std::move(ids), axis);
    for (int bx = 0; bx < dimensions_; ++bx) bounds_[bx] = {};
    return;
  }
  result_ = AddResult(std::move(all_ids));
}

}  // namespace araplus
