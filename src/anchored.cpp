// SPDX-License-Identifier: MIT
#include "araplus/anchored.h"

#include <algorithm>
#include <cassert>
#include <functional>
#include <limits>

#include "araplus/potentials.h"

namespace araplus {

AnchoredStn::AnchoredStn(const Stn& base) : base_(&base), ends_(base.size()) {
  const std::size_t n = ends_.size(), stride = base.raw_stride();
  const std::int64_t* from_origin = base.raw_row(base.origin());
  End* const ends = ends_.data();
  for (std::size_t i = 0; i < n; ++i) {
    ends[i] = End{{Bound::from_raw(from_origin[i * stride]), Bound::from_raw(from_origin[i])},
                  {kInternal, kInternal}};
  }
}

namespace {

// An added bound at most this in magnitude (raw) sums with any base distance
// (at most 2^60: the Stn's magnitude guard) to below 2^62: no overflow, and
// never the word of infinity.
constexpr std::uint64_t kPlainAddend = std::uint64_t{1} << 61;

}  // namespace

template <bool Up>
void AnchoredStn::lower_through(const Edge& e) {
  const std::size_t n = ends_.size();
  const bool trace = !levels_.empty();
  // Room for a change per point past the trail's end.
  if (trace && trail_.size() - trail_size_ < n) {
    trail_.resize(std::max(2 * trail_.size(), trail_size_ + 2 * n));
  }
  Change* out = trail_.data() + trail_size_;
  // d(q, j) along row q (Up), else d(i, p) down column p.
  const std::size_t stride = base_->raw_stride();
  const std::int64_t* d =
      Up ? base_->raw_row(e.to) : base_->raw_row(base_->origin()) + e.from.index();
  const std::size_t step = Up ? 1 : stride;
  constexpr int side = Up ? kUp : kDown;
  const std::uint32_t bit = Up ? kUpBit : 0u, tag = e.tag;
  // Lowers each bound to its path through `e`: `sum(x)` is the raw bound of
  // `e` plus the base's distance of raw word `x` (finite).
  const auto sweep = [&](auto sum) {
    End* const ends = ends_.data();
    for (std::size_t j = 0; j < n; ++j) {
      const std::int64_t x = d[j * step];
      if (x == kRawInf) continue;  // no path, no bound
      const std::int64_t b = sum(x);
      Bound& bound = ends[j].bound[side];
      if (b >= bound.raw()) continue;
      std::uint32_t& by = ends[j].tag[side];
      if (trace) *out++ = Change{static_cast<std::uint32_t>(j) | bit, by, bound};
      bound = Bound::from_raw(b);
      by = tag;
    }
  };
  // Bound's sum, its checks dropped when they cannot fail (`e` is finite, and
  // kPlainAddend keeps the sum in range); its strict bit folded into `w`:
  // `w + x - ((w | x) & 1)` is `(w - 1) + x` for a weak `w`, `w + (x & ~1)`
  // for a strict one.
  const std::int64_t w = e.bound.raw();
  if (magnitude(e.bound) > kPlainAddend) {
    sweep([&e](std::int64_t x) { return (e.bound + Bound::from_raw(x)).raw(); });
  } else if (!e.bound.strict()) {
    sweep([w](std::int64_t x) { return (w - 1) + x; });
  } else {
    sweep([w](std::int64_t x) { return w + (x & ~std::int64_t{1}); });
  }
  if (trace) trail_size_ = static_cast<std::size_t>(out - trail_.data());
}

bool AnchoredStn::add(const Edge& e, std::uint32_t* blocker) {
  // The tests below add two bounds against the origin, each of an added edge
  // and a base distance, so they keep Bound's checked sum.
  const PointId origin = base_->origin();
  assert(e.from == origin || e.to == origin);
  if (e.bound.is_infinite()) return true;
  if (e.from == origin) {  // x_q - x_0 <= w: a path 0 -> q -> j
    const End& q = ends_[e.to.index()];
    if (e.bound + q.bound[kDown] < Bound::zero()) {
      if (blocker) *blocker = q.tag[kDown];
      return false;
    }
    if (e.bound >= q.bound[kUp]) return true;
    lower_through<true>(e);
  } else {  // x_0 - x_p <= w: a path i -> p -> 0
    const End& p = ends_[e.from.index()];
    if (p.bound[kUp] + e.bound < Bound::zero()) {
      if (blocker) *blocker = p.tag[kUp];
      return false;
    }
    if (e.bound >= p.bound[kDown]) return true;
    lower_through<false>(e);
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
  End* const ends = ends_.data();
  const Change* const trail = trail_.data();
  for (std::size_t k = trail_size_; k > mark;) {
    const Change& c = trail[--k];
    End& end = ends[c.index & ~kUpBit];
    const int side = (c.index & kUpBit) != 0 ? kUp : kDown;
    end.bound[side] = c.old;
    end.tag[side] = c.tag;
  }
  trail_size_ = mark;
}

void AnchoredStn::commit_level() {
  assert(!levels_.empty());
  levels_.pop_back();
  if (levels_.empty()) trail_size_ = 0;
}

// --- AnchoredEdges ------------------------------------------------------------------

namespace {

// No bound: above every path weight the guard allows.
constexpr Wide kNone = static_cast<Wide>(1) << 120;

// The tightest bound of a path of packed weight `w`, or infinity. A sum past
// a Bound's range (frames and fixes near 1e9 on many objects) throws, as
// Bound's own addition does, rather than wrapping.
Bound bound_of(Wide w) {
  if (w == kNone) return Bound::infinity();
  const PathWeight p = PathWeight::from_packed(w);
  constexpr Wide kMost = std::numeric_limits<std::int64_t>::max() / 2 - 1;
  if (p.sum() > kMost || p.sum() < -kMost) {
    throw RangeError("a sum of bounds exceeds the exact range");
  }
  return Bound::from_raw(p.raw());
}

}  // namespace

AnchoredEdges::AnchoredEdges(std::span<const Edge> edges, std::size_t n, std::span<const Wide> h)
    : h_(h.begin(), h.end()),
      forward_(std::span(&edges, 1), n),
      backward_(std::span(&edges, 1), n, true),
      up_(n, kNone),
      down_(n, kNone) {
  assert(h.size() == n && n > 0);
  key_.assign(n, 0);
  state_.assign(n, 0);
  // The bounds of every point: one Dijkstra from the origin each way, on the
  // weights reduced by `h` (keys d(0,u) - h[u] forward, d(u,0) + h[u] backward).
  seed(0, -h_[0]);
  unbounded_ = 2 * n;
  settle(forward_, by_h(), [&](std::uint32_t u, Wide key) {
    up_[u] = key + h_[u];
    --unbounded_;
    return Step::expand;
  });
  seed(0, h_[0]);
  settle(backward_, by_h_back(), [&](std::uint32_t u, Wide key) {
    down_[u] = key - h_[u];
    --unbounded_;
    return Step::expand;
  });
}

std::optional<AnchoredEdges> AnchoredEdges::of(std::span<const Edge> edges, std::size_t n) {
  const std::span<const Edge> parts[] = {edges};
  std::vector<Wide> h;
  if (!detail::potentials(detail::Digraph(parts, n), h)) return std::nullopt;
  return AnchoredEdges(edges, n, h);
}

void AnchoredEdges::seed(std::uint32_t p, Wide key) const {
  if (state_[p] == 0) touched_.push_back(p);
  if (state_[p] != 0 && key_[p] <= key) return;
  state_[p] = 1;
  key_[p] = key;
  heap_.emplace_back(key, p);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

template <class Cost, class Visit>
void AnchoredEdges::settle(const Rows& rows, Cost cost, Visit visit) const {
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [key, u] = heap_.back();
    heap_.pop_back();
    if (state_[u] == 2 || key != key_[u]) continue;  // settled, or a stale entry
    state_[u] = 2;
    const Step step = visit(u, key);
    if (step == Step::stop) break;
    if (step == Step::skip) continue;
    for (std::uint32_t k = rows.first[u]; k < rows.first[u + 1]; ++k) {
      const std::uint32_t v = rows.head[k];
      if (state_[v] != 2) seed(v, key + cost(u, v, rows.weight[k]));
    }
  }
  heap_.clear();
  for (const std::uint32_t p : touched_) state_[p] = 0;
  touched_.clear();
}

void AnchoredEdges::lower(bool up, std::uint32_t j, Wide w) {
  Wide& old = (up ? up_ : down_)[j];
  if (tracing_) trail_.emplace_back(j | (up ? kUpBit : 0u), old);
  if (old == kNone) --unbounded_;
  old = w;
}

void AnchoredEdges::lower_from(bool up, std::span<const Edge> edges) {
  // One search from every new edge's other end at once; keys are d - h[u]
  // forward (d + h[u] backward), `d` the weight of the path from the origin (to
  // it) over the new edge it starts (ends) with.
  const std::vector<Wide>& bound = up ? up_ : down_;
  bool any = false;
  for (const Edge& e : edges) {
    if (e.bound.is_infinite() || (e.from.index() == 0) != up || e.from == e.to) continue;
    const std::uint32_t q = up ? e.to.index() : e.from.index();
    const Wide w = PathWeight::of(e.bound).packed();
    if (w >= bound[q]) continue;  // nothing beyond q can be lowered either
    seed(q, up ? w - h_[q] : w + h_[q]);
    any = true;
  }
  if (!any) return;
  if (up) {
    settle(forward_, by_h(), [&](std::uint32_t u, Wide key) {
      const Wide b = key + h_[u];
      if (b >= up_[u]) return Step::skip;
      lower(true, u, b);
      return Step::expand;
    });
  } else {
    settle(backward_, by_h_back(), [&](std::uint32_t u, Wide key) {
      const Wide b = key - h_[u];
      if (b >= down_[u]) return Step::skip;
      lower(false, u, b);
      return Step::expand;
    });
  }
}

void AnchoredEdges::relabel(bool up, std::uint32_t u, Wide w) const {
  Wide& label = (up ? up_ : down_)[u];
  if (label == kNone) --unbounded_;
  label = w;
  Queue& q = up ? queue_up_ : queue_down_;
  q.emplace_back(key_of(up, u), u);
  std::push_heap(q.begin(), q.end(), std::greater<>());
}

void AnchoredEdges::pass_on(bool up) const {
  Queue& q = up ? queue_up_ : queue_down_;
  std::pop_heap(q.begin(), q.end(), std::greater<>());
  const auto [key, x] = q.back();
  q.pop_back();
  if (key != key_of(up, x)) return;  // lowered again since
  const Rows& rows = up ? forward_ : backward_;
  const std::vector<Wide>& label = up ? up_ : down_;
  for (std::uint32_t k = rows.first[x]; k < rows.first[x + 1]; ++k) {
    const std::uint32_t y = rows.head[k];
    const Wide w = label[x] + rows.weight[k];
    if (w < label[y]) relabel(up, y, w);
  }
}

void AnchoredEdges::resolve(bool up, std::uint32_t u) const {
  // Pinned (the two bounds meet): no consistent addition lowers either.
  if (up_[u] != kNone && down_[u] != kNone && up_[u] + down_[u] == 0) return;
  // A queued label below u's key may still lower it; none at or above can,
  // through arcs of non-negative reduced weight.
  const Queue& q = up ? queue_up_ : queue_down_;
  while (!q.empty() && q.front().first < key_of(up, u)) pass_on(up);
}

void AnchoredEdges::flush(bool up) const {
  const Queue& q = up ? queue_up_ : queue_down_;
  while (!q.empty()) pass_on(up);
}

bool AnchoredEdges::add(const Edge& e) { return add(std::span(&e, 1)); }

bool AnchoredEdges::add(std::span<const Edge> edges) {
  // A negative cycle through the new edges passes the origin once: an edge out
  // of it (to q) and one into it (from p), closed by the old bounds (down[q],
  // up[p]) or by a path q -> p. Checked pair by pair for a few edges (a fix:
  // four); a larger batch (a frame: one edge per point) eagerly.
  std::size_t out = 0, into = 0;
  for (const Edge& e : edges) {
    assert(e.from.index() == 0 || e.to.index() == 0);
    if (e.bound.is_infinite() || e.from == e.to) continue;
    ++(e.from.index() == 0 ? out : into);
  }
  if (out * into > 16) return add_eager(edges);
  for (const Edge& e : edges) {
    if (e.bound.is_infinite()) continue;
    const Wide w = PathWeight::of(e.bound).packed();
    if (e.from == e.to) {
      if (w < 0) return false;
    } else if (e.from.index() == 0) {
      const std::uint32_t q = e.to.index();
      resolve(false, q);
      if (down_[q] != kNone && w + down_[q] < 0) return false;
    } else {
      const std::uint32_t p = e.from.index();
      resolve(true, p);
      if (up_[p] != kNone && up_[p] + w < 0) return false;
    }
  }
  for (const Edge& e : edges) {
    if (e.bound.is_infinite() || e.from == e.to || e.from.index() != 0) continue;
    const std::uint32_t q = e.to.index();
    const Wide w = PathWeight::of(e.bound).packed();
    for (const Edge& f : edges) {
      if (f.bound.is_infinite() || f.from == f.to || f.to.index() != 0) continue;
      const std::uint32_t p = f.from.index();
      const Wide d = p == q ? 0 : packed_distance(q, p);
      if (d != kNone && w + d + PathWeight::of(f.bound).packed() < 0) return false;
    }
  }
  for (const Edge& e : edges) {
    if (e.bound.is_infinite() || e.from == e.to) continue;
    const bool up = e.from.index() == 0;
    const std::uint32_t u = up ? e.to.index() : e.from.index();
    const Wide w = PathWeight::of(e.bound).packed();
    if (w < (up ? up_ : down_)[u]) relabel(up, u, w);
  }
  return true;
}

bool AnchoredEdges::add_eager(std::span<const Edge> edges) {
  // The eager search needs closed bounds; it leaves them closed.
  flush(true);
  flush(false);
  // A negative cycle through the new edges passes the origin once: one edge out
  // of it, one into it. So the edges out of the origin are checked against
  // `down` (which they do not change) and added together, then those into it
  // against the new `up`.
  bool into = false;
  for (const Edge& e : edges) {
    assert(e.from.index() == 0 || e.to.index() == 0);
    if (e.bound.is_infinite()) continue;
    const Wide w = PathWeight::of(e.bound).packed();
    if (e.from == e.to) {
      if (w < 0) return false;
    } else if (e.from.index() == 0) {
      const Wide back = down_[e.to.index()];
      if (back != kNone && w + back < 0) return false;
    } else {
      into = true;
    }
  }
  tracing_ = into;  // an edge into the origin may still be refused
  lower_from(true, edges);
  for (const Edge& e : edges) {
    if (!into || e.bound.is_infinite() || e.to.index() != 0 || e.from == e.to) continue;
    const Wide there = up_[e.from.index()];
    if (there != kNone && there + PathWeight::of(e.bound).packed() < 0) {
      for (auto it = trail_.rbegin(); it != trail_.rend(); ++it) {
        Wide& now = ((it->first & kUpBit) != 0 ? up_ : down_)[it->first & ~kUpBit];
        if (it->second == kNone && now != kNone) ++unbounded_;
        now = it->second;
      }
      trail_.clear();
      tracing_ = false;
      return false;
    }
  }
  trail_.clear();
  tracing_ = false;
  lower_from(false, edges);
  return true;
}

Range AnchoredEdges::range(PointId p) const {
  resolve(p.index());
  return Range::from_bounds(bound_of(down_[p.index()]), bound_of(up_[p.index()]));
}

Bound AnchoredEdges::distance(PointId from, PointId to) const {
  return bound_of(packed_distance(from.index(), to.index()));
}

Wide AnchoredEdges::packed_distance(std::uint32_t s, std::uint32_t t) const {
  if (s == t) return 0;
  resolve(s);
  resolve(t);
  // The path through the origin, kNone (2^120, above every path) when none.
  Wide best = down_[s] != kNone && up_[t] != kNone ? down_[s] + up_[t] : kNone;
  // The visit of a search toward t whose keys plus `shift` bound d(s,t) from
  // below while t is not settled: it stops once it cannot beat `best`, or at t.
  const auto toward_t = [&](Wide shift) {
    return [&, shift](std::uint32_t u, Wide key) {
      if (key + shift >= best) return Step::stop;
      if (u == t) {
        best = key + shift;
        return Step::stop;
      }
      return Step::expand;
    };
  };
  if (unbounded_ == 0) {
    // Every point bounded both ways (a frame does that): A* toward t, with
    // d(v,t) >= down[v] - down[t] and d(v,t) >= up[t] - up[v] (both bounds are
    // closed once exact, so each point is resolved as the search reaches it),
    // the larger of the two as the potential. Keys are d(s,v) + pi(v) - pi(s),
    // pi(t) = 0, so d(s,t) >= key + pi(s). Found 7x faster than the potentials
    // h alone on 30,000 objects (bench/RESULTS.md).
    const auto pi = [&](std::uint32_t v) {
      resolve(v);
      return std::max(down_[v] - down_[t], up_[t] - up_[v]);
    };
    seed(s, 0);
    settle(
        forward_, [&](std::uint32_t u, std::uint32_t v, Wide x) { return x + pi(v) - pi(u); },
        toward_t(pi(s)));
  } else {
    // Keys d(s,u) - h[u] (shifted by h[s]): d(s,t) >= key + h[t].
    seed(s, -h_[s]);
    settle(forward_, by_h(), toward_t(h_[t]));
  }
  return best;
}

Fixed AnchoredEdges::largest_separation() const {
  const std::size_t n = size();
  for (std::uint32_t p = 1; p < n; ++p) seed(p, -h_[p]);
  Wide least = 0;
  settle(forward_, by_h(), [&](std::uint32_t u, Wide key) {
    if (u != 0) least = std::min(least, PathWeight::from_packed(key + h_[u]).sum());
    return Step::expand;
  });
  return Fixed::from_millionths(static_cast<std::int64_t>(-least));
}

}  // namespace araplus
