// SPDX-License-Identifier: MIT
#include "araplus/potentials.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <functional>
#include <memory_resource>
#include <queue>
#include <span>
#include <utility>

namespace araplus::detail {

template <class ForEach>
void Digraph::place(ForEach for_each, bool reversed) {
  first.assign(n + 1, 0);
  for_each([&](std::uint32_t i, const Edge& e) {
    if (e.bound.is_infinite()) return;
    if (e.from == e.to) {
      if (e.bound.raw() < kRawZero && negative_loop == kNone) negative_loop = i;
      return;
    }
    ++first[(reversed ? e.to : e.from).index() + 1];
  });
  size_arcs();
  for_each([&](std::uint32_t i, const Edge& e) {
    if (e.bound.is_infinite() || e.from == e.to) return;
    const std::uint32_t k = first[(reversed ? e.to : e.from).index()]++;
    head[k] = (reversed ? e.from : e.to).index();
    weight[k] = PathWeight::of(e.bound).packed();
    edge[k] = i;
  });
  restore_first();
}

Digraph::Digraph(std::span<const std::span<const Edge>> parts, std::size_t points, bool reversed)
    : n(points) {
  place(
      [&](auto&& visit) {
        std::uint32_t index = 0;
        for (const auto part : parts) {
          for (const Edge& e : part) visit(index++, e);
        }
      },
      reversed);
}

Digraph::Digraph(std::span<const Edge> edges, std::span<const std::uint32_t> pick,
                 std::size_t points)
    : n(points) {
  place(
      [&](auto&& visit) {
        for (std::size_t k = 0; k < pick.size(); ++k) {
          visit(static_cast<std::uint32_t>(k), edges[pick[k]]);
        }
      },
      false);
}

void Digraph::size_arcs() {
  // The counts, in `first[u + 1]`, summed: `first[u]` is where u's arcs start,
  // and placing them counts it up to where they end (no second array).
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  head.resize(first[n]);
  weight.resize(first[n]);
  edge.resize(first[n]);
}

void Digraph::restore_first() {
  // Placing moved each point's offset to its end, the next point's start.
  std::copy_backward(first.begin(), first.end() - 1, first.end());
  first[0] = 0;
}

Digraph::Digraph(std::span<const Arc> arcs, std::size_t points) : n(points) {
  first.assign(n + 1, 0);
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    const Arc& a = arcs[i];
    if (a.from == a.to) {
      if (a.weight < 0 && negative_loop == kNone) negative_loop = static_cast<std::uint32_t>(i);
      continue;
    }
    ++first[a.from + 1];
  }
  size_arcs();
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    const Arc& a = arcs[i];
    if (a.from == a.to) continue;
    const std::uint32_t k = first[a.from]++;
    head[k] = a.to;
    weight[k] = a.weight;
    edge[k] = static_cast<std::uint32_t>(i);
  }
  restore_first();
}

namespace {

constexpr std::uint32_t kNone = Digraph::kNone;

// The strongly connected components of `g` (Tarjan's, without recursion): the
// points grouped by component in `members`, component c at
// [begin[c], begin[c + 1]), in reverse topological order (every arc leaving
// component c enters one of a lower number).
struct Components {
  std::pmr::vector<std::uint32_t> of;  // the component of each point
  std::pmr::vector<std::uint32_t> members;
  std::pmr::vector<std::uint32_t> begin;

  // Every buffer sized once: on the small graphs of a scene the allocations
  // of growing ones cost more than the search.
  Components(const Digraph& g, std::pmr::memory_resource* memory)
      : of(g.n, kNone, memory), members(memory), begin(memory) {
    const std::size_t n = g.n;
    members.reserve(n);
    begin.reserve(n + 1);
    std::pmr::vector<std::uint32_t> scratch(3 * n, kNone, memory);
    const std::span<std::uint32_t> index(scratch.data(), n), low(scratch.data() + n, n),
        stack(scratch.data() + 2 * n, n);
    std::size_t top = 0;
    struct Frame {
      std::uint32_t v, k;
    };
    std::pmr::vector<Frame> call(memory);
    call.reserve(n);
    std::uint32_t counter = 0;
    // A point entered and not yet given its component is on the stack.
    auto on_stack = [&](std::uint32_t w) { return of[w] == kNone; };
    auto enter = [&](std::uint32_t v) {
      index[v] = low[v] = counter++;
      stack[top++] = v;
      call.push_back(Frame{v, g.first[v]});
    };
    for (std::uint32_t s = 0; s < n; ++s) {
      if (index[s] != kNone) continue;
      enter(s);
      while (!call.empty()) {
        const std::uint32_t v = call.back().v;
        if (call.back().k < g.first[v + 1]) {
          const std::uint32_t w = g.head[call.back().k++];
          if (index[w] == kNone) {
            enter(w);
          } else if (on_stack(w)) {
            low[v] = std::min(low[v], index[w]);
          }
          continue;
        }
        call.pop_back();
        if (!call.empty()) low[call.back().v] = std::min(low[call.back().v], low[v]);
        if (low[v] != index[v]) continue;
        const auto c = static_cast<std::uint32_t>(begin.size());
        begin.push_back(static_cast<std::uint32_t>(members.size()));
        std::uint32_t x;
        do {
          x = stack[--top];
          of[x] = c;
          members.push_back(x);
        } while (x != v);
      }
    }
    begin.push_back(static_cast<std::uint32_t>(members.size()));
  }
  std::size_t count() const { return begin.size() - 1; }
};

// The label-correcting pass itself, one component at a time.
class Solver {
 public:
  Solver(const Digraph& g, std::vector<Wide>& h, std::pmr::memory_resource* memory)
      : cycle_arcs(memory),
        g_(g),
        h_(h),
        comps_(g, memory),
        points_(9 * g.n, 0, memory),
        changed_(memory),
        roots_(memory),
        order_(memory),
        moved_list_(memory),
        call_(memory),
        walk_(g.n, 0, memory) {
    std::size_t next = 0;
    auto take = [&](std::uint32_t fill) {
      const std::span<std::uint32_t> a(points_.data() + g.n * next++, g.n);
      std::fill(a.begin(), a.end(), fill);
      return a;
    };
    parent_ = take(kNone);
    from_ = take(kNone);
    length_ = take(0);
    via_ = take(kNone);
    dfs_ = take(0);
    scanned_ = take(0);
    moved_ = take(0);
    queued_ = take(0);
    on_path_ = take(0);
  }

  // False on a negative cycle, its arcs then in `cycle_arcs`.
  bool run() {
    h_.assign(g_.n, 0);
    for (std::size_t c = comps_.count(); c-- > 0;) {
      const std::span<const std::uint32_t> nodes(comps_.members.data() + comps_.begin[c],
                                                 comps_.begin[c + 1] - comps_.begin[c]);
      if (nodes.size() > 1 && !settle(static_cast<std::uint32_t>(c), nodes)) return false;
      // Final labels: relax the arcs into later components once.
      for (const std::uint32_t u : nodes) {
        for (std::uint32_t k = g_.first[u]; k < g_.first[u + 1]; ++k) {
          const std::uint32_t v = g_.head[k];
          if (comps_.of[v] == c) continue;
          const Wide cand = h_[u] + g_.weight[k];
          if (cand < h_[v]) {
            h_[v] = cand;
            parent_[v] = k;
            from_[v] = u;
          }
        }
      }
    }
    return true;
  }

  std::pmr::vector<std::uint32_t> cycle_arcs;

 private:
  // Whether arc k, out of u, lowers its head's label.
  bool improves(std::uint32_t u, std::uint32_t k) const {
    return h_[u] + g_.weight[k] < h_[g_.head[k]];
  }

  // Goldberg-Radzik passes inside component `c`: each pass scans, in
  // topological order of the improving arcs, the points reachable by improving
  // arcs from those whose label changed since they were last scanned.
  bool settle(std::uint32_t c, std::span<const std::uint32_t> nodes) {
    const std::size_t m = nodes.size();
    for (const std::uint32_t v : nodes) length_[v] = 0;
    auto& changed = changed_;
    auto& roots = roots_;
    auto& order = order_;
    auto& moved = moved_list_;
    auto& call = call_;
    changed.assign(nodes.begin(), nodes.end());
    for (auto* v : {&roots, &order, &moved}) v->reserve(m);
    call.reserve(m);
    std::size_t passes = 0;
    for (std::uint32_t pass = ++stamp_; !changed.empty(); pass = ++stamp_) {
      if (++passes > m + 1) return bellman_ford(c, nodes);  // not expected; bounds the worst case
      roots.clear();
      for (const std::uint32_t u : changed) {
        for (std::uint32_t k = g_.first[u]; k < g_.first[u + 1]; ++k) {
          if (comps_.of[g_.head[k]] == c && improves(u, k)) {
            roots.push_back(u);
            break;
          }
        }
      }
      // Depth-first over improving arcs: postorder, and a cycle of improving
      // arcs is a negative cycle.
      order.clear();
      for (const std::uint32_t s : roots) {
        if (dfs_[s] == pass) continue;
        dfs_[s] = pass;
        on_path_[s] = 1;
        call.push_back(Frame{s, g_.first[s]});
        while (!call.empty()) {
          const std::uint32_t u = call.back().v;
          if (call.back().k < g_.first[u + 1]) {
            const std::uint32_t k = call.back().k++;
            const std::uint32_t v = g_.head[k];
            if (comps_.of[v] != c || !improves(u, k)) continue;
            if (on_path_[v]) {
              cycle_arcs.assign({k});
              for (std::size_t i = call.size(); call[i - 1].v != v; --i) {
                cycle_arcs.push_back(via_[call[i - 1].v]);
              }
              return false;
            }
            if (dfs_[v] == pass) continue;
            dfs_[v] = pass;
            on_path_[v] = 1;
            via_[v] = k;  // the arc that entered v on the search's path
            call.push_back(Frame{v, g_.first[v]});
            continue;
          }
          on_path_[u] = 0;
          order.push_back(u);
          call.pop_back();
        }
      }
      changed.clear();
      moved.clear();
      for (std::size_t i = order.size(); i-- > 0;) {
        const std::uint32_t u = order[i];
        scanned_[u] = pass;
        for (std::uint32_t k = g_.first[u]; k < g_.first[u + 1]; ++k) {
          const std::uint32_t v = g_.head[k];
          if (comps_.of[v] != c) continue;
          const Wide cand = h_[u] + g_.weight[k];
          if (!(cand < h_[v])) continue;
          h_[v] = cand;
          parent_[v] = k;
          from_[v] = u;
          if (moved_[v] != pass) {
            moved_[v] = pass;
            moved.push_back(v);
          }
          length_[v] = length_[u] + 1;
          if (length_[v] >= m) return cycle_from(c, v, nodes);
          // Scanned later in this pass unless already scanned or not reached.
          if ((scanned_[v] == pass || dfs_[v] != pass) && queued_[v] != pass) {
            queued_[v] = pass;
            changed.push_back(v);
          }
        }
      }
      if (parents_close(c, moved)) return false;
    }
    return true;
  }

  // Whether the parents inside component `c` close a cycle (always a negative
  // one). A strongly negative cycle closes its parents on its first lap, where
  // the walk-length test would wait for as many passes as the component has
  // points divided by the cycle's length. Walked only from the points `moved`
  // given a new parent in this pass: a cycle without one was there after the
  // pass before, which found none. Each point is walked at most once a pass.
  bool parents_close(std::uint32_t c, std::span<const std::uint32_t> moved) {
    const std::uint64_t base = walk_counter_;
    for (const std::uint32_t s : moved) {
      if (walk_[s] > base) continue;
      const std::uint64_t id = ++walk_counter_;
      for (std::uint32_t x = s;;) {
        if (walk_[x] == id) return !parents_cycle(x);
        if (walk_[x] > base) break;  // walked before: no cycle from there
        walk_[x] = id;
        if (parent_[x] == kNone || comps_.of[from_[x]] != c) break;
        x = from_[x];
      }
    }
    return false;
  }

  // A label set through `m` arcs of the component closes a negative cycle; the
  // parents lead into one (every cycle of the parent graph is negative), or,
  // should they reach a root first, Bellman-Ford finds one.
  bool cycle_from(std::uint32_t c, std::uint32_t v, std::span<const std::uint32_t> nodes) {
    const std::uint32_t mark = ++stamp_;
    std::uint32_t x = v;
    for (std::size_t step = 0; step <= nodes.size(); ++step) {
      if (scanned_[x] == mark) return parents_cycle(x);  // revisited: on a cycle of parents
      scanned_[x] = mark;
      if (parent_[x] == kNone || comps_.of[from_[x]] != c) break;
      x = from_[x];
    }
    return bellman_ford(c, nodes);
  }

  // Plain Bellman-Ford inside component `c`, from the current labels: a
  // point relaxed in round m + 1 leads back into a negative cycle.
  bool bellman_ford(std::uint32_t c, std::span<const std::uint32_t> nodes) {
    const std::size_t m = nodes.size();
    std::uint32_t last = kNone;
    for (std::size_t round = 0; round <= m; ++round) {
      last = kNone;
      for (const std::uint32_t u : nodes) {
        for (std::uint32_t k = g_.first[u]; k < g_.first[u + 1]; ++k) {
          const std::uint32_t v = g_.head[k];
          if (comps_.of[v] != c) continue;
          const Wide cand = h_[u] + g_.weight[k];
          if (cand < h_[v]) {
            h_[v] = cand;
            parent_[v] = k;
            from_[v] = u;
            last = v;
          }
        }
      }
      if (last == kNone) return true;
    }
    std::uint32_t x = last;
    for (std::size_t i = 0; i < m; ++i) x = from_[x];
    return parents_cycle(x);
  }

  // The cycle of parents through `x` into `cycle_arcs`, backwards; false.
  bool parents_cycle(std::uint32_t x) {
    cycle_arcs.clear();
    std::uint32_t y = x;
    do {
      cycle_arcs.push_back(parent_[y]);
      y = from_[y];
    } while (y != x);
    return false;
  }

  struct Frame {
    std::uint32_t v, k;
  };

  const Digraph& g_;
  std::vector<Wide>& h_;
  Components comps_;
  // The per-point arrays below, in one block.
  std::pmr::vector<std::uint32_t> points_;
  // Each point's parent arc and that arc's tail (kNone: none yet).
  std::span<std::uint32_t> parent_, from_, length_, via_;
  // Per-point pass stamps: reached by the pass's search, scanned, given a new
  // parent, queued; and whether on the search's path.
  std::span<std::uint32_t> dfs_, scanned_, moved_, queued_, on_path_;
  // settle's lists, kept from one component to the next.
  std::pmr::vector<std::uint32_t> changed_, roots_, order_, moved_list_;
  std::pmr::vector<Frame> call_;
  std::uint32_t stamp_ = 0;
  // parents_close: the walk that last reached each point (0: none), counted in
  // 64 bits, which no number of passes exhausts.
  std::pmr::vector<std::uint64_t> walk_;
  std::uint64_t walk_counter_ = 0;
};

// Sweeps of Bellman-Ford from zero labels `h`, alternately up and down the
// point numbers, each scanning the points lowered since their last scan, a
// label lowered in a sweep used in the same sweep (a path along the sweep's
// order settles in one). False, `h` then half done, on a sign of a negative
// cycle or of a slow graph, which the solver then decides:
//  - on a graph of at most 64 points (`kFew`: its points to scan are one
//    word), a ninth sweep; the solver is cheap there, and a scene's refusal
//    reaches it sooner;
//  - on a larger one, a cycle among the points' last lowering arcs (such a
//    cycle is negative), sought after a sweep once the graph's points and arcs
//    have been scanned since the last search (so the searches cost less than
//    the scans); or scans past kSweepBudget times the graph's points and arcs.
// A scene's axes take a few sweeps, the random family's 201 to 20,001 points
// 9 to 37 of 3.5 to 6 times the graph's points and arcs in scans: a fraction
// of the solver's components and passes, about 25 times a scan an arc. A
// label is a walk of at most the arcs scanned, below 2^31 (the budget, at most
// 2^30, is read once a sweep): inside the packing's count and, with the
// guard's bounds, its sum.
constexpr std::size_t kFewPoints = 64, kFewSweeps = 8, kSweepBudget = 16;

template <bool kFew>
bool plain_sweeps(const Digraph& g, std::span<Wide> h) {
  const std::size_t n = g.n;
  // Per point: whether it is to be scanned (a bit each), and when counted,
  // the source of the arc that last lowered it and a mark for the search of
  // their cycles; on the stack up to 1,024 points.
  constexpr std::size_t kStack = kFew ? kFewPoints : 1024;
  const std::size_t words = (n + 63) / 64;
  std::array<std::uint64_t, kStack / 64> stack_words;
  std::array<std::uint32_t, kFew ? 1 : 2 * kStack> stack_points;
  std::vector<std::uint64_t> heap_words;
  std::vector<std::uint32_t> heap_points;
  if (n > kStack) {
    heap_words.resize(words);
    heap_points.resize(2 * n);
  }
  std::uint64_t* const dirty = n > kStack ? heap_words.data() : stack_words.data();
  std::uint32_t* const parent = n > kStack ? heap_points.data() : stack_points.data();
  std::uint32_t* const mark = parent + (kFew ? 0 : n);
  std::fill(dirty, dirty + words, ~std::uint64_t{0});
  if (n % 64 != 0) dirty[words - 1] = (std::uint64_t{1} << (n % 64)) - 1;
  if constexpr (!kFew) std::fill(parent, parent + n, Digraph::kNone);
  const std::size_t budget = std::min(kSweepBudget * (n + g.head.size()), std::size_t{1} << 30);
  std::size_t scanned = 0, searched = 0;
  auto scan = [&](std::uint32_t u) {
    const std::uint32_t begin = g.first[u], end = g.first[u + 1];
    dirty[u >> 6] &= ~(std::uint64_t{1} << (u & 63));
    if constexpr (!kFew) scanned += end - begin + 1;
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t v = g.head[k];
      const Wide cand = h[u] + g.weight[k];
      if (cand >= h[v]) continue;
      h[v] = cand;
      dirty[v >> 6] |= std::uint64_t{1} << (v & 63);
      if constexpr (!kFew) parent[v] = u;
    }
  };
  // Whether the last lowering arcs close a cycle: each point's chain followed
  // until a point already seen, O(n).
  auto lowering_cycle = [&] {
    std::fill(mark, mark + n, 0);
    for (std::uint32_t v = 0; v < n; ++v) {
      std::uint32_t x = v;
      while (x != Digraph::kNone && mark[x] == 0) {
        mark[x] = v + 1;
        x = parent[x];
      }
      if (x != Digraph::kNone && mark[x] == v + 1) return true;
    }
    return false;
  };
  auto any = [&] {
    for (std::size_t w = 0; w < words; ++w) {
      if (dirty[w] != 0) return true;
    }
    return false;
  };
  for (std::size_t sweep = 0; any(); ++sweep) {
    if constexpr (kFew) {
      if (sweep == kFewSweeps) return false;
    } else {
      if (scanned > budget) return false;
      if (scanned - searched >= n + g.head.size()) {
        if (lowering_cycle()) return false;
        searched = scanned;
      }
    }
    if (sweep % 2 == 0) {  // up: the lowest dirty point above the last scanned
      for (std::size_t w = 0; w < words; ++w) {
        for (std::uint64_t above = ~std::uint64_t{0}; (dirty[w] & above) != 0;) {
          const auto b = static_cast<std::uint32_t>(std::countr_zero(dirty[w] & above));
          above = b == 63 ? 0 : ~std::uint64_t{0} << (b + 1);
          scan(static_cast<std::uint32_t>(64 * w) + b);
        }
      }
    } else {  // down: the highest dirty point below the last scanned
      for (std::size_t w = words; w-- > 0;) {
        for (std::uint64_t below = ~std::uint64_t{0}; (dirty[w] & below) != 0;) {
          const auto b = static_cast<std::uint32_t>(63 - std::countl_zero(dirty[w] & below));
          below = (std::uint64_t{1} << b) - 1;
          scan(static_cast<std::uint32_t>(64 * w) + b);
        }
      }
    }
  }
  return true;
}

}  // namespace

bool potentials(const Digraph& g, std::vector<Wide>& h, std::vector<std::uint32_t>* cycle) {
  // Without a negative cycle the labels are unique (shortest distances from
  // the virtual source), so the plain sweeps give the solver's own. Otherwise
  // the solver starts again from zero, and finds the cycle it always finds.
  // (The sweeps see no loop: a negative one is the solver's to report.)
  if (g.negative_loop == Digraph::kNone) {
    h.assign(g.n, 0);
    if (g.n <= kFewPoints ? plain_sweeps<true>(g, h) : plain_sweeps<false>(g, h)) return true;
  }
  return solver_potentials(g, h, cycle);
}

bool solver_potentials(const Digraph& g, std::vector<Wide>& h, std::vector<std::uint32_t>* cycle) {
  if (g.negative_loop != Digraph::kNone) {
    if (cycle) cycle->assign({g.negative_loop});
    return false;
  }
  // The solver's scratch, from one buffer: a scene's axes (tens of points)
  // fit in it whole, where a dozen arrays from the heap cost more than the
  // pass. Larger graphs take the rest from the heap, freed on return.
  std::array<std::byte, 8192> buffer;
  std::pmr::monotonic_buffer_resource memory(buffer.data(), buffer.size());
  Solver s(g, h, &memory);
  if (s.run()) return true;
  if (cycle) {
    cycle->clear();
    // Found backwards from its closing arc; given in the order of the walk.
    for (auto k = s.cycle_arcs.rbegin(); k != s.cycle_arcs.rend(); ++k)
      cycle->push_back(g.edge[*k]);
  }
  return false;
}

}  // namespace araplus::detail

namespace araplus::detail {

namespace {

// push_back with its growth out of line: an append (once an edge, on every
// path that builds a network) then saves no registers for a growth that a
// reserved list never takes.
template <class T>
[[gnu::noinline]] void push_grown(std::vector<T>& v, const T& x) {
  v.push_back(x);
}
template <class T>
void push(std::vector<T>& v, const T& x) {
  if (v.size() == v.capacity()) [[unlikely]] {
    push_grown(v, x);
  } else {
    v.push_back(x);
  }
}

}  // namespace

IncrementalPotentials::IncrementalPotentials(std::size_t points)
    : ends_(points, Ends{kNone, kNone}), h_(points, 0) {}

IncrementalPotentials::IncrementalPotentials(const IncrementalPotentials& o)
    : edges_(o.edges_), links_(o.links_), ends_(o.ends_), h_(o.h_) {}

IncrementalPotentials& IncrementalPotentials::operator=(const IncrementalPotentials& o) {
  if (this != &o) *this = IncrementalPotentials(o);
  return *this;
}

void IncrementalPotentials::size_scratch() {
  const std::size_t n = h_.size();
  if (marks_.size() == n) return;
  marks_.resize(n, Mark{0, kNone, kNone, 0});
  heap_.reserve(n);  // it rarely holds more entries than there are points
}

void IncrementalPotentials::clear_marks() {
  for (std::uint32_t x = touched_; x != kNone;) {
    const std::uint32_t before = marks_[x].touched;
    marks_[x] = Mark{0, kNone, kNone, 0};
    x = before;
  }
  touched_ = kNone;
}

IncrementalPotentials::IncrementalPotentials(std::span<const Edge> edges, std::size_t points)
    : IncrementalPotentials(points) {
  reserve(edges.size());
  for (const Edge& e : edges) append(e);
}

void IncrementalPotentials::reserve(std::size_t edges) {
  if (edges <= edges_.capacity()) return;
  // Geometric, as appending would grow: batches one after another stay linear.
  edges = std::max(edges, 2 * edges_.capacity());
  edges_.reserve(edges);
  links_.reserve(edges);
}

void IncrementalPotentials::reserve_points(std::size_t points) {
  ends_.reserve(points);
  h_.reserve(points);
}

void IncrementalPotentials::add_point() {
  ends_.push_back(Ends{kNone, kNone});
  h_.push_back(0);
}

inline void IncrementalPotentials::link(std::uint32_t i) {
  // Behind the point's last out-edge: the lists keep the order of addition,
  // and a copy of the whole is a few flat arrays. Inactive.
  Ends& ends = ends_[edges_[i].from.index()];
  push(links_, Link{kNone, ends.last, 0});
  (ends.last == kNone ? ends.first : links_[ends.last].next) = i;
  ends.last = i;
}

std::uint32_t IncrementalPotentials::append(const Edge& e) {
  const auto i = static_cast<std::uint32_t>(edges_.size());
  push(edges_, e);
  link(i);
  return i;
}

void IncrementalPotentials::erase_inactive() {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    if (links_[i].active) edges_[kept++] = edges_[i];
  }
  edges_.erase(edges_.begin() + static_cast<std::ptrdiff_t>(kept), edges_.end());
  std::fill(ends_.begin(), ends_.end(), Ends{kNone, kNone});
  links_.clear();
  for (std::uint32_t i = 0; i < kept; ++i) link(i);
  for (Link& l : links_) l.active = 1;
}

void IncrementalPotentials::pop_back() {
  const std::uint32_t p = links_.back().prev;
  Ends& ends = ends_[edges_.back().from.index()];
  (p == kNone ? ends.first : links_[p].next) = kNone;
  ends.last = p;
  links_.pop_back();
  edges_.pop_back();
}

bool IncrementalPotentials::leaf(std::uint32_t v) const {
  for (std::uint32_t j = ends_[v].first; j != kNone; j = links_[j].next) {
    if (links_[j].active && !edges_[j].bound.is_infinite()) return false;
  }
  return true;
}

bool IncrementalPotentials::add(std::size_t i) {
  const Edge& e = edges_[i];
  if (e.bound.is_infinite()) {
    links_[i].active = 1;
    return true;
  }
  const std::uint32_t u = e.from.index(), v = e.to.index();
  const Wide start = h_[u] + weight(i) - h_[v];  // how much v must come down
  if (start >= 0) {
    links_[i].active = 1;
    return true;
  }
  if (u == v) {
    cycle_.assign({static_cast<std::uint32_t>(i)});
    return false;
  }
  // A head without active out-edges (a new object's end point) comes down
  // alone and closes no cycle: what the propagation below would do, without
  // its scratch space.
  if (leaf(v)) {
    h_[v] += start;
    links_[i].active = 1;
    return true;
  }
  // Points by how far their potential comes down, most first: each settled
  // point comes down by exactly that (reduced weights are non-negative, so the
  // amounts popped only grow); reaching u closes the cycle u -> v -> ... -> u.
  // A settled point's mark keeps the amount, which undoes it.
  size_scratch();
  std::vector<Item>& heap = heap_;
  heap.clear();
  marks_[v].best = start;
  marks_[v].parent = static_cast<std::uint32_t>(i);
  touch(v);
  auto push = [&](Wide g, std::uint32_t x) {
    heap.push_back({g, x});
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  };
  push(start, v);
  bool ok = true;
  while (!heap.empty() && ok) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [g, x] = heap.back();
    heap.pop_back();
    Mark& mx = marks_[x];
    if (mx.done || g != mx.best) continue;
    mx.done = 1;
    h_[x] += g;
    for (std::uint32_t j = ends_[x].first; j != kNone; j = links_[j].next) {
      if (!links_[j].active || edges_[j].bound.is_infinite()) continue;
      const std::uint32_t y = edges_[j].to.index();
      Mark& my = marks_[y];
      if (my.done) continue;
      const Wide c = h_[x] + weight(j) - h_[y];
      if (c >= 0 || c >= my.best) continue;
      if (my.best == 0 && my.parent == kNone) touch(y);
      my.best = c;
      my.parent = j;
      if (y == u) {  // u itself would come down: the new edge closes a negative cycle
        cycle_.clear();
        cycle_.reserve(h_.size());  // a path of points: room for any, once
        for (std::uint32_t z = u; z != v; z = edges_[marks_[z].parent].from.index()) {
          cycle_.push_back(marks_[z].parent);
        }
        cycle_.push_back(static_cast<std::uint32_t>(i));
        std::reverse(cycle_.begin(), cycle_.end());  // in the order of the walk
        ok = false;
        break;
      }
      push(c, y);
    }
  }
  if (!ok) {
    for (std::uint32_t x = touched_; x != kNone; x = marks_[x].touched) {
      if (marks_[x].done) h_[x] -= marks_[x].best;
    }
  } else {
    links_[i].active = 1;
  }
  clear_marks();
  return ok;
}

bool IncrementalPotentials::add_all(std::span<const std::uint32_t> which, Pass pass) {
  // The pass runs on the active edges in order, then `which`. When those are
  // every edge in order (a batch just appended to active edges, the Network's
  // case), the list itself serves; else the edges are picked, uncopied.
  const std::size_t first = edges_.size() - std::min(which.size(), edges_.size());
  bool whole = which.size() <= edges_.size();
  for (std::size_t k = 0; whole && k < which.size(); ++k) whole = which[k] == first + k;
  for (std::size_t i = 0; whole && i < first; ++i) whole = links_[i].active != 0;
  std::vector<std::uint32_t> pick;
  if (!whole) {
    pick.reserve(edges_.size() + which.size());
    for (std::uint32_t i = 0; i < edges_.size(); ++i) {
      if (links_[i].active) pick.push_back(i);
    }
    pick.insert(pick.end(), which.begin(), which.end());
  }
  const std::span<const Edge> parts[1] = {edges_};
  const Digraph g = whole ? Digraph(parts, h_.size()) : Digraph(edges_, pick, h_.size());
  std::vector<Wide> h;
  if (!pass(g, h, &cycle_)) {
    if (!whole) {
      for (std::uint32_t& k : cycle_) k = pick[k];
    }
    return false;
  }
  h_.swap(h);
  for (const std::uint32_t i : which) links_[i].active = 1;
  return true;
}

bool IncrementalPotentials::distance(std::uint32_t s, std::uint32_t t, Wide& out) {
  // marks_ hold reduced distances here; a parent marks the points reached.
  size_scratch();
  std::vector<Item>& heap = heap_;  // as a std::priority_queue keeps it
  heap.clear();
  auto push = [&](Wide d, std::uint32_t x) {
    heap.push_back({d, x});
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  };
  marks_[s].best = 0;
  marks_[s].parent = s;
  touch(s);
  push(0, s);
  bool found = false;
  while (!heap.empty()) {
    const auto [d, x] = heap.front();
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    heap.pop_back();
    Mark& mx = marks_[x];
    if (mx.done || d != mx.best) continue;
    mx.done = 1;
    if (x == t) {
      found = true;
      out = d - h_[s] + h_[t];
      break;
    }
    for (std::uint32_t j = ends_[x].first; j != kNone; j = links_[j].next) {
      if (!links_[j].active || edges_[j].bound.is_infinite()) continue;
      const std::uint32_t y = edges_[j].to.index();
      Mark& my = marks_[y];
      const Wide c = d + weight(j) + h_[x] - h_[y];
      if (my.parent != kNone && c >= my.best) continue;
      if (my.parent == kNone) touch(y);
      my.best = c;
      my.parent = x;
      push(c, y);
    }
  }
  clear_marks();
  return found;
}

}  // namespace araplus::detail

namespace araplus::detail {

AllBut::AllBut(IncrementalPotentials& p, std::size_t edges)
    : p_(p),
      room_(4 * edges, kPending),
      state_(room_.data()),
      waiting_{room_.data() + edges, edges},
      add_{room_.data() + 2 * edges, 0},
      still_{room_.data() + 3 * edges, 0} {
  for (std::uint32_t i = 0; i < edges; ++i) waiting_.at[i] = i;
}

bool AllBut::make(std::span<const std::uint32_t> out, Pass pass) {
  for (const std::uint32_t i : out) {
    p_.remove(i);
    if (!(state_[i] & kPending)) {
      state_[i] |= kPending;
      waiting_.push_back(i);
    }
  }
  List& add = add_;
  List& still = still_;  // out now, wanted later
  add.size = 0;
  still.size = 0;
  for (const std::uint32_t i : waiting_.items()) {
    if (state_[i] & kDropped) {
      state_[i] &= ~kPending;
    } else if (std::find(out.begin(), out.end(), i) != out.end()) {
      still.push_back(i);
    } else if (!p_.active(i)) {
      add.push_back(i);
    } else {
      state_[i] &= ~kPending;
    }
  }
  // Many at once (the first call) in one batch pass, a few by propagation.
  bool ok = true;
  if (add.size > 16) {
    ok = p_.add_all(add.items(), pass);
  } else {
    for (const std::uint32_t i : add.items()) {
      if (!p_.add(i)) {
        ok = false;
        break;
      }
    }
  }
  std::swap(waiting_, still);
  for (const std::uint32_t i : add.items()) {
    if (p_.active(i)) {
      state_[i] &= ~kPending;
    } else {
      waiting_.push_back(i);
    }
  }
  return ok;
}

}  // namespace araplus::detail
