// SPDX-License-Identifier: MIT
#include "araplus/johnson.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <thread>

#include "araplus/potentials.h"

namespace araplus {
namespace {

// Path weights (edges.h) in their packed form; counts stay below 2^31 here (a
// path has fewer than 2^31 edges; reduced weights differ from path weights by
// two potentials).
using Key = Wide;

constexpr Key kFar = Key{1} << 120;  // beyond every reduced distance

std::int64_t raw_of(Key k) { return PathWeight::from_packed(k).raw(); }

using Graph = detail::Digraph;

// The reduced weights w(u, v) + h(u) - h(v) >= 0 of every arc, and the same in
// 64 bits when they fit. A reduced weight is a pair (sum, count) with |count| <=
// n + 1 (a weight's count plus a difference of two potentials'), and a reduced
// path's count is a path's count plus such a difference, so within [-n, 2n + 1]:
// `sum * 2^shift - count` keeps the order with 2^(shift-1) > 2n + 1. Every
// Dijkstra distance is the reduced weight of a simple path, at most the sum of
// all reduced weights; when that is below 2^62, 64-bit keys are exact.
struct Reduced {
  std::vector<Key> wide;
  std::vector<std::int64_t> narrow;
  int shift = 0;
  Reduced(const Graph& g, const std::vector<Key>& h) : wide(g.head.size()) {
    for (std::size_t u = 0; u < g.n; ++u) {
      for (std::uint32_t k = g.first[u]; k < g.first[u + 1]; ++k) {
        wide[k] = g.weight[k] + h[u] - h[g.head[k]];
      }
    }
    shift = static_cast<int>(std::bit_width(2 * g.n + 2)) + 1;
    Key total = 0;
    narrow.resize(wide.size());
    for (std::size_t k = 0; k < wide.size(); ++k) {
      const Key sum = (wide[k] + (Key{1} << 31)) >> 32;
      const Key count = (sum << 32) - wide[k];
      const Key x = (sum << shift) - count;
      total += x;
      if (total >= (Key{1} << 62)) {
        narrow.clear();
        return;
      }
      narrow[k] = static_cast<std::int64_t>(x);
    }
  }
  bool fits() const { return narrow.size() == wide.size(); }
  // A 64-bit key back to the pair encoding of Key.
  Key widen(std::int64_t x) const {
    const std::int64_t sum = (x + (std::int64_t{1} << (shift - 1))) >> shift;
    const std::int64_t count = (sum << shift) - x;
    return (static_cast<Key>(sum) << 32) - count;
  }
  Key widen(Key x) const { return x; }
};

// One Dijkstra from `s` on the reduced weights, keys of type K (std::int64_t
// when `Reduced::narrow`, else Key): a 4-ary heap of (key, point), a point pushed
// again only when its tentative distance improves and stale entries skipped when
// popped; points reached at the current minimum through zero-weight arcs are
// settled from a stack without the heap. Every point pushed is settled, so the
// points reached are the ones to reset for the next run.
template <class K>
class Dijkstra {
 public:
  Dijkstra(const Graph& g, const std::vector<Key>& h, const Reduced& r)
      : g_(g), h_(h), r_(r), dist_(g.n, far()), done_(g.n, 0) {
    if constexpr (sizeof(K) == 8) {
      reduced_ = r.narrow.data();
    } else {
      reduced_ = r.wide.data();
    }
  }

  void run(std::uint32_t s) {
    for (std::uint32_t v : reached_) {
      done_[v] = 0;
      dist_[v] = far();
    }
    reached_.clear();
    heap_.clear();
    dist_[s] = 0;
    heap_.push_back(Item{0, s});
    while (!heap_.empty()) {
      const Item top = pop();
      if (done_[top.point]) continue;
      const K key = top.key;
      same_.push_back(top.point);
      done_[top.point] = 1;
      while (!same_.empty()) {
        const std::uint32_t u = same_.back();
        same_.pop_back();
        reached_.push_back(u);
        for (std::uint32_t k = g_.first[u]; k < g_.first[u + 1]; ++k) {
          const std::uint32_t v = g_.head[k];
          const K c = key + reduced_[k];
          if (!(c < dist_[v])) continue;
          dist_[v] = c;
          if (c == key) {  // at the minimum: settled now
            done_[v] = 1;
            same_.push_back(v);
          } else {
            push(c, v);
          }
        }
      }
    }
  }

  // The bound of the path from the last source `s` to `t` (reached).
  std::int64_t bound(std::uint32_t s, std::uint32_t t) const {
    return raw_of(r_.widen(dist_[t]) - h_[s] + h_[t]);
  }
  const std::vector<std::uint32_t>& reached() const { return reached_; }

 private:
  static constexpr K far() {
    if constexpr (sizeof(K) == 8) {
      return std::numeric_limits<std::int64_t>::max();
    } else {
      return kFar;
    }
  }
  struct Item {
    K key;
    std::uint32_t point;
  };
  void push(K key, std::uint32_t point) {
    std::size_t i = heap_.size();
    heap_.push_back(Item{key, point});
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(key < heap_[parent].key)) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = Item{key, point};
  }
  Item pop() {
    const Item top = heap_[0];
    const Item last = heap_.back();
    heap_.pop_back();
    const std::size_t size = heap_.size();
    if (size > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t c0 = 4 * i + 1;
        if (c0 >= size) break;
        std::size_t c = c0;
        const std::size_t end = std::min(size, c0 + 4);
        for (std::size_t d = c0 + 1; d < end; ++d) {
          if (heap_[d].key < heap_[c].key) c = d;
        }
        if (!(heap_[c].key < last.key)) break;
        heap_[i] = heap_[c];
        i = c;
      }
      heap_[i] = last;
    }
    return top;
  }

  const Graph& g_;
  const std::vector<Key>& h_;
  const Reduced& r_;
  const K* reduced_;
  std::vector<K> dist_;
  std::vector<char> done_;
  std::vector<std::uint32_t> reached_, same_;
  std::vector<Item> heap_;
};

// Runs `f(dijkstra)` with the narrowest keys that are exact for `r`.
template <class F>
void with_dijkstra(const Graph& g, const std::vector<Key>& h, const Reduced& r, F&& f) {
  if (r.fits()) {
    Dijkstra<std::int64_t> d(g, h, r);
    f(d);
  } else {
    Dijkstra<Key> d(g, h, r);
    f(d);
  }
}

}  // namespace

bool close_sparse(std::span<const Edge> edges, std::span<const Edge> more, std::size_t n,
                  std::int64_t* out, std::size_t stride, ClosureOptions opt) {
  const std::span<const Edge> parts[2] = {edges, more};
  const Graph g(parts, n, false);
  std::vector<Key> h;
  if (!detail::potentials(g, h)) return false;
  const unsigned threads = kernel_threads(opt, n, n);
  std::atomic<std::size_t> next{0};
  constexpr std::size_t kChunk = 8;
  const Reduced reduced(g, h);
  auto work = [&] {
    with_dijkstra(g, h, reduced, [&](auto& d) {
      for (;;) {
        const std::size_t begin = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (begin >= n) return;
        for (std::size_t s = begin; s < std::min(n, begin + kChunk); ++s) {
          std::int64_t* row = out + s * stride;
          std::fill(row, row + n, kRawInf);
          d.run(static_cast<std::uint32_t>(s));
          for (const std::uint32_t t : d.reached()) {
            row[t] = d.bound(static_cast<std::uint32_t>(s), t);
          }
        }
      }
    });
  };
  std::vector<std::jthread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  pool.clear();  // joins
  return true;
}

bool prefer_sparse_closure(std::size_t n, std::size_t e) {
  return n >= 96 && 25 * (e + n) * static_cast<std::size_t>(std::bit_width(n)) < n * n;
}

OriginBounds origin_bounds(std::span<const Edge> edges, std::size_t n) {
  const std::span<const Edge> parts[1] = {edges};
  std::vector<Key> h;
  if (!detail::potentials(Graph(parts, n, false), h)) {
    OriginBounds b;
    b.consistent = false;
    return b;
  }
  return origin_bounds(edges, n, h);
}

OriginBounds origin_bounds(std::span<const Edge> edges, std::size_t n, std::span<const Wide> h) {
  OriginBounds b;
  const std::span<const Edge> parts[1] = {edges};
  const std::vector<Key> forward_h(h.begin(), h.end());
  {
    const Graph forward(parts, n, false);
    b.up.assign(n, Bound::infinity());
    with_dijkstra(forward, forward_h, Reduced(forward, forward_h), [&](auto& d) {
      d.run(0);
      for (const std::uint32_t t : d.reached()) b.up[t] = Bound::from_raw(d.bound(0, t));
    });
  }
  const Graph backward(parts, n, true);
  // Potentials of the reversed graph: -h (w(u, v) + h(u) - h(v) >= 0 read backwards).
  std::vector<Key> minus(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) minus[i] = -h[i];
  b.down.assign(n, Bound::infinity());
  with_dijkstra(backward, minus, Reduced(backward, minus), [&](auto& d) {
    d.run(0);
    for (const std::uint32_t t : d.reached()) b.down[t] = Bound::from_raw(d.bound(0, t));
  });
  return b;
}

bool edges_consistent(std::span<const Edge> edges, std::size_t n) {
  const std::span<const Edge> parts[1] = {edges};
  const Graph g(parts, n, false);
  std::vector<Key> h;
  return detail::potentials(g, h);
}

}  // namespace araplus
