// SPDX-License-Identifier: MIT
#include "araplus/johnson.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cassert>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <system_error>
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

// The arcs of a graph as rows of heads with their reduced weights w(u, v) +
// h(u) - h(v) >= 0, all Dijkstra needs: 64-bit keys when they fit, else the
// packed pairs. A reduced weight is a pair (sum, count) with |count| <= n + 1
// (a weight's count plus a difference of two potentials'), and a reduced path's
// count is a path's count plus such a difference, so within [-n, 2n + 1]:
// `sum * 2^shift - count` keeps the order with 2^(shift-1) > 2n + 1. Such keys
// are exact while they stay below kNarrowLimit; a 64-bit Dijkstra that would
// pass it stops, and the keys are widened (`make_wide`) for a 128-bit one.
constexpr std::int64_t kNarrowLimit = std::int64_t{1} << 62;

struct Reduced {
  std::size_t n = 0;
  std::vector<std::uint32_t> first;  // n + 1 offsets into head and the weights
  std::vector<std::uint32_t> head;
  std::vector<Key> wide;  // only when the 64-bit keys do not fit
  std::vector<std::int64_t> narrow;
  int shift = 0;
  bool wide_keys = false;

  // From a graph's rows.
  Reduced(const Graph& g, const std::vector<Key>& h)
      : n(g.n), first(g.first), head(g.head), shift(shift_for(g.n)) {
    auto each = [&](auto put) {
      for (std::size_t u = 0; u < n; ++u) {
        for (std::uint32_t k = first[u]; k < first[u + 1]; ++k) {
          put(k, g.weight[k] + h[u] - h[g.head[k]]);
        }
      }
    };
    weigh([&](auto put) { each([&](std::uint32_t k, Key w) { put(k, key(w)); }); }, each);
  }
  // Straight from the finite edges between distinct points (below `points`),
  // turned around when `reversed`, without a graph's weights and edge indices
  // (a third of its memory).
  Reduced(std::span<const Edge> edges, std::size_t points, bool reversed, const std::vector<Key>& h)
      : n(points), first(points + 1, 0), shift(shift_for(points)) {
    auto tail = [&](const Edge& e) { return (reversed ? e.to : e.from).index(); };
    auto used = [](const Edge& e) { return !e.bound.is_infinite() && e.from != e.to; };
    for (const Edge& e : edges) {
      if (used(e)) ++first[tail(e) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
    head.resize(first[n]);
    std::vector<std::uint32_t> next(n);
    // Calls `f(k, e, u, v)` for each arc: its place `k` in the rows, its edge,
    // its tail and its head.
    auto place = [&](auto&& f) {
      std::copy(first.begin(), first.end() - 1, next.begin());
      for (const Edge& e : edges) {
        if (!used(e)) continue;
        const std::uint32_t u = tail(e);
        f(next[u]++, e, u, (reversed ? e.from : e.to).index());
      }
    };
    // The keys first: sum * 2^shift - count is linear in the pair, so an arc's
    // is its bound's plus its ends' potentials' (their pairs' counts are far
    // inside 32 bits), without splitting each reduced weight.
    std::vector<Key> at(n);
    for (std::size_t u = 0; u < n; ++u) at[u] = key(h[u]);
    const std::int64_t scale = std::int64_t{1} << shift;  // a widening product, not a wide shift
    weigh(
        [&](auto put) {
          place([&](std::uint32_t k, const Edge& e, std::uint32_t u, std::uint32_t v) {
            head[k] = v;
            const std::int64_t raw = e.bound.raw();
            put(k, static_cast<Key>(raw >> 1) * scale - ((raw & 1) == 0 ? 1 : 0) + at[u] - at[v]);
          });
        },
        [&](auto put) {
          place([&](std::uint32_t k, const Edge& e, std::uint32_t u, std::uint32_t v) {
            put(k, PathWeight::of(e.bound).packed() + h[u] - h[v]);
          });
        });
  }

  bool fits() const { return !wide_keys; }
  // The packed pairs of the 64-bit keys.
  void make_wide() {
    if (wide_keys) return;
    wide.resize(narrow.size());
    for (std::size_t k = 0; k < narrow.size(); ++k) wide[k] = widen(narrow[k]);
    narrow = {};
    wide_keys = true;
  }
  // A 64-bit key back to the pair encoding of Key.
  Key widen(std::int64_t x) const {
    const std::int64_t sum = (x + (std::int64_t{1} << (shift - 1))) >> shift;
    const std::int64_t count = (sum << shift) - x;
    return (static_cast<Key>(sum) << 32) - count;
  }
  Key widen(Key x) const { return x; }

 private:
  // The 64-bit key's value of a packed pair, in 128 bits.
  Key key(Key w) const {
    const Key sum = (w + (Key{1} << 31)) >> 32;
    const Key count = (sum << 32) - w;
    return (sum << shift) - count;
  }
  static int shift_for(std::size_t n) { return static_cast<int>(std::bit_width(2 * n + 2)) + 1; }
  // The arcs' weights: `keys(put)` calls `put(k, x)` with the 64-bit key `x`
  // of every arc `k`, kept when each is below kNarrowLimit; else
  // `weights(put)` calls `put(k, w)` with the reduced weights, the pairs.
  template <class Keys, class Weights>
  void weigh(Keys keys, Weights weights) {
    narrow.resize(head.size());
    keys([&](std::uint32_t k, Key x) {
      wide_keys = wide_keys || x >= kNarrowLimit;
      narrow[k] = static_cast<std::int64_t>(x);
    });
    if (!wide_keys) return;
    narrow = {};
    wide.resize(head.size());
    weights([&](std::uint32_t k, Key w) { wide[k] = w; });
  }
};

// One Dijkstra from `s` on the reduced weights, keys of type K (std::int64_t
// when `Reduced::narrow`, else Key; a 64-bit run stops, returning false, at a
// key that would reach kNarrowLimit): a 4-ary heap of (key, point), a point pushed
// again only when its tentative distance improves and stale entries skipped when
// popped; points reached at the current minimum through zero-weight arcs are
// settled from a stack without the heap. Every point pushed is settled, so the
// points reached are the ones to reset for the next run.
template <class K>
class Dijkstra {
 public:
  Dijkstra(const std::vector<Key>& h, const Reduced& r)
      : h_(h), r_(r), dist_(r.n, far()), done_(r.n, 0) {
    if constexpr (sizeof(K) == 8) {
      reduced_ = r.narrow.data();
    } else {
      reduced_ = r.wide.data();
    }
  }

  bool run(std::uint32_t s) {
    for (std::uint32_t v : reached_) {
      done_[v] = 0;
      dist_[v] = far();
    }
    reached_.clear();
    heap_.clear();
    same_.clear();  // left by a run that stopped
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
        for (std::uint32_t k = r_.first[u]; k < r_.first[u + 1]; ++k) {
          const std::uint32_t v = r_.head[k];
          const K c = key + reduced_[k];  // both below kNarrowLimit: no overflow
          if constexpr (sizeof(K) == 8) {
            if (c >= kNarrowLimit) return false;
          }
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
    return true;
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

  const std::vector<Key>& h_;
  const Reduced& r_;
  const K* reduced_;
  std::vector<K> dist_;
  std::vector<char> done_;
  std::vector<std::uint32_t> reached_, same_;
  std::vector<Item> heap_;
};

// Runs `f(dijkstra)` with 64-bit keys when `r` has them, and again with
// 128-bit keys when `f` returns false (a run of the first stopped).
template <class F>
void with_dijkstra(const std::vector<Key>& h, Reduced& r, F&& f) {
  if (r.fits()) {
    Dijkstra<std::int64_t> d(h, r);
    if (f(d)) return;
    r.make_wide();
  }
  Dijkstra<Key> d(h, r);
  [[maybe_unused]] const bool done = f(d);
  assert(done);
}

}  // namespace

bool close_sparse(std::span<const Edge> edges, std::span<const Edge> more, std::size_t n,
                  std::int64_t* out, std::size_t stride, ClosureOptions opt) {
  const std::span<const Edge> parts[2] = {edges, more};
  const Graph g(parts, n, false);
  std::vector<Key> h;
  if (!detail::potentials(g, h)) return false;
  const unsigned threads = kernel_threads(opt, n, n);
  Reduced reduced(g, h);
  // Every source with keys of type K, shared among the threads; false when a
  // 64-bit run stopped (then every row is written again with 128-bit keys).
  auto every_source = [&]<class K>(K) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stopped{false};
    constexpr std::size_t kChunk = 8;
    auto work = [&] {
      Dijkstra<K> d(h, reduced);
      while (!stopped.load(std::memory_order_relaxed)) {
        const std::size_t begin = next.fetch_add(kChunk, std::memory_order_relaxed);
        if (begin >= n) return;
        for (std::size_t s = begin; s < std::min(n, begin + kChunk); ++s) {
          std::int64_t* row = out + s * stride;
          std::fill(row, row + n, kRawInf);
          if (!d.run(static_cast<std::uint32_t>(s))) {
            stopped = true;
            return;
          }
          for (const std::uint32_t t : d.reached()) {
            row[t] = d.bound(static_cast<std::uint32_t>(s), t);
          }
        }
      }
    };
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    pool.clear();  // joins
    return !stopped.load();
  };
  if (reduced.fits() && every_source(std::int64_t{})) return true;
  reduced.make_wide();
  every_source(Key{});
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
  b.up.assign(n, Bound::infinity());
  b.down.assign(n, Bound::infinity());
  // Forward from the origin gives `up`; on the reversed graph, with potentials
  // -h (w(u, v) + h(u) - h(v) >= 0 read backwards), `down`. The two are
  // independent, so a large graph runs them on two threads.
  auto from_origin = [&](bool reversed, std::vector<Bound>& out) {
    std::vector<Key> p(h.begin(), h.end());
    if (reversed) {
      for (Key& x : p) x = -x;
    }
    Reduced r(edges, n, reversed, p);
    with_dijkstra(p, r, [&](auto& d) {
      if (!d.run(0)) return false;
      for (const std::uint32_t t : d.reached()) out[t] = Bound::from_raw(d.bound(0, t));
      return true;
    });
  };
  std::exception_ptr failed;  // the thread's, rethrown here (std::bad_alloc)
  std::optional<std::jthread> backward;
  if (kernel_threads(ClosureOptions{}, n, 2) > 1) {
    try {
      backward.emplace([&] {
        try {
          from_origin(true, b.down);
        } catch (...) {
          failed = std::current_exception();
        }
      });
    } catch (const std::system_error&) {  // no thread to be had: both here
    }
  }
  from_origin(false, b.up);
  if (backward) {
    backward->join();
    if (failed) std::rethrow_exception(failed);
  } else {
    from_origin(true, b.down);
  }
  return b;
}

bool edges_consistent(std::span<const Edge> edges, std::size_t n) {
  const std::span<const Edge> parts[1] = {edges};
  const Graph g(parts, n, false);
  std::vector<Key> h;
  return detail::potentials(g, h);
}

}  // namespace araplus
