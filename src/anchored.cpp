// SPDX-License-Identifier: MIT
#include "araplus/anchored.h"

#include <algorithm>
#include <cassert>

namespace araplus {

AnchoredStn::AnchoredStn(const Stn& base) : base_(&base) {
  const std::size_t n = base.size();
  up_.resize(n);
  down_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    up_[i] = base.distance(base.origin(), base.point(i));
    down_[i] = base.distance(base.point(i), base.origin());
  }
}

Bound AnchoredStn::distance(PointId from, PointId to) const {
  // down + up is a sum of two simple-path bounds of the base and the added
  // edges, both inside the magnitude budget the base guarantees.
  return std::min(base_->distance(from, to), down_[from.index()] + up_[to.index()]);
}

bool AnchoredStn::add(const Edge& e) {
  const PointId origin = base_->origin();
  assert(e.from == origin || e.to == origin);
  if (e.bound.is_infinite()) return true;
  const std::size_t n = base_->size();
  if (e.from == origin) {  // x_q - x_0 <= w
    const std::size_t q = e.to.index();
    if (e.bound + down_[q] < Bound::zero()) return false;
    if (e.bound >= up_[q]) return true;
    for (std::size_t j = 0; j < n; ++j) {
      up_[j] = std::min(up_[j], e.bound + base_->distance(e.to, base_->point(j)));
    }
  } else {  // x_0 - x_p <= w
    const std::size_t p = e.from.index();
    if (up_[p] + e.bound < Bound::zero()) return false;
    if (e.bound >= down_[p]) return true;
    for (std::size_t i = 0; i < n; ++i) {
      down_[i] = std::min(down_[i], base_->distance(base_->point(i), e.from) + e.bound);
    }
  }
  return true;
}

bool AnchoredStn::add(std::span<const Edge> edges) {
  const std::vector<Bound> up = up_, down = down_;
  for (const Edge& e : edges) {
    if (!add(e)) {
      up_ = up;
      down_ = down;
      return false;
    }
  }
  return true;
}

}  // namespace araplus
