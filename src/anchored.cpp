// SPDX-License-Identifier: MIT
#include "araplus/anchored.h"

#include <algorithm>
#include <cassert>

namespace araplus {

AnchoredStn::AnchoredStn(const Stn& base) : base_(&base) {
  const std::size_t n = base.size();
  up_.resize(n);
  down_.resize(n);
  up_tag_.assign(n, kInternal);
  down_tag_.assign(n, kInternal);
  for (std::size_t i = 0; i < n; ++i) {
    up_[i] = base.distance(base.origin(), base.point(i));
    down_[i] = base.distance(base.point(i), base.origin());
  }
}

void AnchoredStn::lower(bool up, std::size_t j, Bound b, std::uint32_t tag) {
  std::vector<Bound>& bound = up ? up_ : down_;
  std::vector<std::uint32_t>& by = up ? up_tag_ : down_tag_;
  if (!levels_.empty()) {
    trail_.push_back(Change{static_cast<std::uint32_t>(j) | (up ? kUpBit : 0u), by[j], bound[j]});
  }
  bound[j] = b;
  by[j] = tag;
}

bool AnchoredStn::add(const Edge& e, std::uint32_t* blocker) {
  // Sums below are of two simple-path bounds of the base and the added edges,
  // both inside the magnitude budget the base guarantees (Bound's + checks).
  const PointId origin = base_->origin();
  assert(e.from == origin || e.to == origin);
  if (e.bound.is_infinite()) return true;
  const std::size_t n = base_->size();
  if (e.from == origin) {  // x_q - x_0 <= w: a path 0 -> q -> j
    const std::size_t q = e.to.index();
    if (e.bound + down_[q] < Bound::zero()) {
      if (blocker) *blocker = down_tag_[q];
      return false;
    }
    if (e.bound >= up_[q]) return true;
    for (std::size_t j = 0; j < n; ++j) {
      const Bound b = e.bound + base_->distance(e.to, base_->point(j));
      if (b < up_[j]) lower(true, j, b, e.tag);
    }
  } else {  // x_0 - x_p <= w: a path i -> p -> 0
    const std::size_t p = e.from.index();
    if (up_[p] + e.bound < Bound::zero()) {
      if (blocker) *blocker = up_tag_[p];
      return false;
    }
    if (e.bound >= down_[p]) return true;
    for (std::size_t i = 0; i < n; ++i) {
      const Bound b = base_->distance(base_->point(i), e.from) + e.bound;
      if (b < down_[i]) lower(false, i, b, e.tag);
    }
  }
  return true;
}

bool AnchoredStn::add(std::span<const Edge> edges) {
  push_level();
  for (const Edge& e : edges) {
    if (!add(e)) {
      pop_level();
      return false;
    }
  }
  commit_level();
  return true;
}

void AnchoredStn::pop_level() {
  assert(!levels_.empty());
  const std::size_t mark = levels_.back();
  levels_.pop_back();
  while (trail_.size() > mark) {
    const Change& c = trail_.back();
    const std::size_t j = c.index & ~kUpBit;
    if (c.index & kUpBit) {
      up_[j] = c.old;
      up_tag_[j] = c.tag;
    } else {
      down_[j] = c.old;
      down_tag_[j] = c.tag;
    }
    trail_.pop_back();
  }
  if (levels_.empty()) trail_.clear();
}

void AnchoredStn::commit_level() {
  assert(!levels_.empty());
  levels_.pop_back();
  if (levels_.empty()) trail_.clear();
}

}  // namespace araplus
