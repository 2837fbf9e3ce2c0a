// SPDX-License-Identifier: MIT
#include "araplus/search.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <iterator>
#include <utility>
#include <variant>

#include "araplus/edges.h"
#include "araplus/network.h"
#include "araplus/potentials.h"
#include "araplus/stn.h"

namespace araplus {

SearchStats& SearchStats::operator+=(const SearchStats& o) {
  nodes += o.nodes;
  backtracks += o.backtracks;
  backjumps += o.backjumps;
  nogoods += o.nogoods;
  pruned += o.pruned;
  forced += o.forced;
  path_pruned += o.path_pruned;
  restarts += o.restarts;
  return *this;
}

namespace {

using AxisEdges = std::array<std::vector<Edge>, kMaxDimensions>;

// Whether the closed network refutes `e` on its own: the path back from e.to
// to e.from closes a negative cycle with it (the test Stn::add makes first).
bool refutes(const Stn& stn, const Edge& e) {
  const Bound back = stn.distance(e.to, e.from);
  return back.is_finite() && e.bound.is_finite() && add_raw(e.bound.raw(), back.raw()) < kRawZero;
}

// The atoms an axis relation allows, as a label: its set, unless bounds let a
// slot reach 0 or below (`b[0,1]` allows meeting), then any.
std::uint16_t label_bits(const AxisRelation& r) {
  if (!r.bounded) return r.relation.bits();
  const int slots = r.relation.is_atomic() ? info(r.relation.atom()).slot_count : 3;
  for (int k = 0; k < slots; ++k) {
    const Limit& lo = r.slots[static_cast<std::size_t>(k)].lo;
    if (lo.infinite || lo.value < Fixed() || (lo.value == Fixed() && !lo.open)) {
      return Relation::all().bits();
    }
  }
  return r.relation.bits();
}

// Variables (indices of Problem::disjunctions) as a sorted set without repeats.
using VarSet = std::vector<std::uint32_t>;

void unite(VarSet& into, const VarSet& more) {
  VarSet out;
  out.reserve(into.size() + more.size());
  std::set_union(into.begin(), into.end(), more.begin(), more.end(), std::back_inserter(out));
  into = std::move(out);
}

bool contains(const VarSet& s, std::uint32_t v) {
  return std::binary_search(s.begin(), s.end(), v);
}

// The composition of every pair of half labels (atoms 0-6 and 7-12 of each
// side), so that `r ; s` of two labels is the union of four entries.
struct PairCompositions {
  std::array<std::array<std::uint16_t, 128>, 128> low_low{};
  std::array<std::array<std::uint16_t, 64>, 128> low_high{};
  std::array<std::array<std::uint16_t, 128>, 64> high_low{};
  std::array<std::array<std::uint16_t, 64>, 64> high_high{};

  PairCompositions() {
    auto fill = [](auto& t, unsigned r_shift, unsigned s_shift) {
      for (std::size_t r = 0; r < t.size(); ++r) {
        for (std::size_t s = 0; s < t[r].size(); ++s) {
          t[r][s] = compose(Relation::from_bits(static_cast<std::uint16_t>(r << r_shift)),
                            Relation::from_bits(static_cast<std::uint16_t>(s << s_shift)))
                        .bits();
        }
      }
    };
    fill(low_low, 0, 0);
    fill(low_high, 0, 7);
    fill(high_low, 7, 0);
    fill(high_high, 7, 7);
  }
};

// Built once, immutable after (a thread-safe static).
const PairCompositions& pair_compositions() {
  static const PairCompositions table;
  return table;
}

// The Luby sequence 1 1 2 1 1 2 4 ..., from i = 1.
std::uint64_t luby(std::uint64_t i) {
  for (;;) {
    std::uint64_t k = 1;
    while ((std::uint64_t{1} << k) - 1 < i) ++k;
    if ((std::uint64_t{1} << k) - 1 == i) return std::uint64_t{1} << (k - 1);
    i -= (std::uint64_t{1} << (k - 1)) - 1;
  }
}

// The search over one problem: the convex constraints closed once in one Stn
// per axis, then one decision level per chosen disjunct. With learning, each
// refuted disjunct keeps why (the constraints whose chosen disjuncts close the
// negative cycle, read off the shortest path that refutes it), so a dead end
// jumps back to the latest decision it involves and is kept as a nogood.
class Engine {
 public:
  Engine(const Problem& p, const SearchOptions& options)
      : dims_(p.dimensions),
        options_(options),
        learning_(options.forward_checking && options.learning),
        labels_on_(options.forward_checking && options.path_consistency && !p.disjunctions.empty()),
        objects_(p.names.size()),
        first_tag_(static_cast<std::uint32_t>(p.constraints.size())) {
    check_network_shape(dims_, Fixed());
    const std::size_t points = point_count(p.names.size());
    AxisEdges base;
    for (std::size_t o = 0; o < p.names.size(); ++o) {
      for (int a = 0; a < dims_; ++a) base[a].push_back(positive_length(p.id(o), Fixed()));
    }
    for (std::size_t i = 0; i < p.constraints.size(); ++i) {
      check_constraint(p.constraints[i], dims_, p.names.size(), p.family);
      translate(p.constraints[i], dims_, Fixed(), static_cast<std::uint32_t>(i), base);
    }
    vars_.resize(p.disjunctions.size());
    for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
      const Disjunction& d = p.disjunctions[j];
      Var& v = vars_[j];
      for (std::size_t k = 0; k < d.disjuncts.size(); ++k) {
        const Constraint c = d.choose(k);
        check_constraint(c, dims_, p.names.size(), p.family);
        AxisEdges edges;
        translate(c, dims_, Fixed(), first_tag_ + static_cast<std::uint32_t>(j), edges);
        v.edges.push_back(std::move(edges));
      }
      v.live.assign(d.disjuncts.size(), true);
      v.why.resize(d.disjuncts.size());
      v.prefix.assign(d.disjuncts.size(), 0);
      v.left = d.disjuncts.size();
      v.oa = d.a.index();
      v.ob = d.b.index();
      v.paired = v.oa != v.ob;
      for (const Disjunct& dj : d.disjuncts) {
        std::array<std::uint16_t, kMaxDimensions> rel{};
        int open_axes = 0;
        bool bounded = false;
        for (int a = 0; a < dims_; ++a) {
          rel[a] = label_bits(dj[a]);
          open_axes += dj[a].relation.is_universal() ? 0 : 1;
          bounded = bounded || dj[a].bounded;
        }
        v.rel.push_back(rel);
        v.plain.push_back(!bounded && open_axes == 1);
      }
    }
    // Labels start from what the disjunctions say on one axis; when none says
    // anything there (`apart` is `*` on each axis), they would only blur the
    // explanations, so the search is the one without them.
    labels_on_ = labels_on_ && std::any_of(vars_.begin(), vars_.end(), [&](const Var& v) {
                   if (!v.paired) return false;
                   for (int a = 0; a < dims_; ++a) {
                     std::uint16_t any = 0;
                     for (const auto& rel : v.rel) any = static_cast<std::uint16_t>(any | rel[a]);
                     if (any != kAll) return true;
                   }
                   return false;
                 });
    if (labels_on_) init_labels(p);
    for (int a = 0; a < dims_; ++a) {
      stn_[a].reserve(points);
      while (stn_[a].size() < points) stn_[a].add_point();
      consistent_ = consistent_ && static_cast<bool>(stn_[a].add_batch(base[a]));
      if (learning_) {
        out_[a].resize(points);
        for (const Edge& e : base[a]) out_[a][e.from.index()].push_back(e);
      }
    }
    stamp_.assign(points, 0);
    seen_.assign(vars_.size(), 0);
  }

  // The labels of every pair on every axis: the convex constraints' relations
  // and each disjunction's union of disjuncts, queued for path consistency.
  void init_labels(const Problem& p) {
    compositions_ = &pair_compositions();
    pair_weight_.assign(objects_ * objects_, 1);
    const std::size_t n = objects_;
    for (int x = 0; x < kAtomCount; ++x) {
      for (int y = 0; y < kAtomCount; ++y) {
        if (compose(static_cast<Atom>(x), static_cast<Atom>(y)).is_universal()) {
          universal_after_[x] = static_cast<std::uint16_t>(universal_after_[x] | (1u << y));
          universal_before_[y] = static_cast<std::uint16_t>(universal_before_[y] | (1u << x));
        }
      }
    }
    for (int a = 0; a < dims_; ++a) {
      label_[a].assign(n * n, Relation::all().bits());
      queued_[a].assign(n * n, 0);
      for (std::size_t i = 0; i < n; ++i) label_[a][i * n + i] = Relation(Atom::eq).bits();
    }
    for (const Constraint& c : p.constraints) {
      const auto* box = std::get_if<BoxRelation>(&c.what);
      if (!box || box->a == box->b) continue;
      for (int a = 0; a < dims_; ++a) {
        consistent_ =
            tighten(a, box->a.index(), box->b.index(), label_bits(box->axes[a])) && consistent_;
      }
    }
    for (std::size_t j = 0; j < vars_.size(); ++j) {
      consistent_ = tighten_var(j) && consistent_;
    }
    if (!consistent_) clear_queue();
  }

  SearchResult run() {
    SearchResult r;
    VarSet conflict;
    if (consistent_ && (!options_.forward_checking || forward_check(conflict))) {
      // With labels the order learns from the dead ends (their weights), so a
      // search that restarts takes another path; the Luby cutoffs grow without
      // bound, so it stays complete.
      const std::uint64_t base = labels_on_ ? options_.restart_nodes : 0;
      for (std::uint64_t round = 1;; ++round) {
        restart_at_ = base == 0 ? 0 : stats_.nodes + base * luby(round);
        restart_ = false;
        if (descend(conflict)) {
          r.consistent = true;
          for (const Var& v : vars_) r.scenario.push_back(v.chosen);
          break;
        }
        if (!restart_ || stopped_) break;
        ++stats_.restarts;
      }
    }
    r.decided = !stopped_;
    r.stats = stats_;
    return r;
  }

 private:
  struct Var {
    std::vector<AxisEdges> edges;       // per disjunct, per axis
    std::vector<bool> live;             // not refuted yet
    std::vector<VarSet> why;            // per refuted disjunct: the constraints that refute it
    std::vector<std::uint32_t> prefix;  // per refuted disjunct: and the first this many decisions
    std::size_t left = 0;               // live disjuncts
    std::uint32_t oa = 0, ob = 0;       // the objects' indices
    bool paired = false;                // two objects (a label of its own)
    std::vector<std::array<std::uint16_t, kMaxDimensions>> rel;  // per disjunct, per axis
    // Per disjunct: unbounded, one axis not universal, so that its failure takes
    // exactly its atoms of that axis out of the pair's label.
    std::vector<bool> plain;
    bool assigned = false;
    bool forced = false;  // assigned because one disjunct was left
    std::size_t chosen = 0;
    bool witnessed = false;  // the witness satisfies one of its disjuncts
  };
  // A change to undo on backtracking: a disjunct dropped, or a variable assigned.
  struct Undo {
    std::size_t var;
    std::size_t disjunct;  // kAssigned: the variable was assigned
  };
  static constexpr std::size_t kAssigned = static_cast<std::size_t>(-1);
  struct Mark {
    std::size_t undo;
    std::size_t added;
    std::size_t labels;
    std::size_t decisions;
  };
  // A label changed: its old value, restored (with its inverse) on backtracking.
  struct LabelUndo {
    int axis;
    std::uint32_t at;  // i * objects + j
    std::uint16_t old;
  };
  // A learned nogood: these choices cannot all hold.
  using Nogood = std::vector<std::pair<std::uint32_t, std::uint32_t>>;  // (var, disjunct)
  static constexpr std::size_t kMaxNogoods = 2048;
  static constexpr std::size_t kMaxNogoodSize = 12;
  static constexpr std::uint16_t kAll = Relation::all().bits();

  // The label of (i, j) on axis a intersected with `bits` (its inverse kept at
  // (j, i)), queued for path consistency when it changed. False when empty.
  bool tighten(int a, std::uint32_t i, std::uint32_t j, std::uint16_t bits) {
    std::vector<std::uint16_t>& l = label_[a];
    const std::uint32_t at = i * static_cast<std::uint32_t>(objects_) + j;
    const auto now = static_cast<std::uint16_t>(l[at] & bits);
    if (now == l[at]) return true;
    labels_trail_.push_back({a, at, l[at]});
    l[at] = now;
    l[j * objects_ + i] = Relation::from_bits(now).inverse().bits();
    if (now == 0) return false;
    // (i, j) and (j, i) revise the same triangles: one of them is queued.
    const std::uint32_t key = i < j ? at : j * static_cast<std::uint32_t>(objects_) + i;
    if (!queued_[a][key]) {
      queued_[a][key] = 1;
      queue_.push_back({a, key});
    }
    return true;
  }

  // The label of var j's pair tightened to the union of its live disjuncts.
  bool tighten_var(std::size_t j) {
    const Var& v = vars_[j];
    if (!v.paired) return true;
    for (int a = 0; a < dims_; ++a) {
      std::uint16_t any = 0;
      for (std::size_t k = 0; k < v.live.size(); ++k) {
        if (v.live[k]) any = static_cast<std::uint16_t>(any | v.rel[k][a]);
      }
      if (!tighten(a, v.oa, v.ob, any)) return false;
    }
    return true;
  }

  // Whether disjunct k of v lies outside its pair's label on some axis.
  bool label_refuted(const Var& v, std::size_t k) const {
    if (!v.paired) return false;
    for (int a = 0; a < dims_; ++a) {
      if ((v.rel[k][a] & label_[a][v.oa * objects_ + v.ob]) == 0) return true;
    }
    return false;
  }

  // Path consistency over the queued labels: for each changed (i, j) and every
  // k, (i, k) within (i, j) ; (j, k) and (k, j) within (k, i) ; (i, j). False
  // when a label becomes empty.
  bool propagate_labels() {
    const auto n = static_cast<std::uint32_t>(objects_);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const auto [a, at] = queue_[head];
      queued_[a][at] = 0;
      const std::vector<std::uint16_t>& l = label_[a];
      const std::uint32_t i = at / n, j = at % n;
      const Relation rij = Relation::from_bits(l[at]);
      // The atoms that, after (i, j) or before it, compose with one of its
      // atoms to the universal relation: a label that has one leaves the
      // composition universal (most do), so it is not computed.
      std::uint16_t after = 0, before = 0;
      for (std::uint16_t x = rij.bits(); x != 0; x = static_cast<std::uint16_t>(x & (x - 1))) {
        after = static_cast<std::uint16_t>(after | universal_after_[std::countr_zero(x)]);
        before = static_cast<std::uint16_t>(before | universal_before_[std::countr_zero(x)]);
      }
      for (std::uint32_t k = 0; k < n; ++k) {
        if (k == i || k == j) continue;
        // (A label already within the composition is left as it is, without a call.)
        const std::uint16_t rjk = l[j * n + k];
        if ((rjk & after) == 0) {
          const std::uint16_t c = composed(rij.bits(), rjk);
          if ((l[i * n + k] & ~c) != 0 && !tighten(a, i, k, c)) {
            bump(i, j), bump(j, k), bump(i, k);
            clear_queue();
            return false;
          }
        }
        const std::uint16_t rki = l[k * n + i];
        if ((rki & before) == 0) {
          const std::uint16_t c = composed(rki, rij.bits());
          if ((l[k * n + j] & ~c) != 0 && !tighten(a, k, j, c)) {
            bump(i, j), bump(k, i), bump(k, j);
            clear_queue();
            return false;
          }
        }
      }
    }
    queue_.clear();
    return true;
  }

  // `r ; s` in four lookups: composition distributes over union, so the
  // table of each half of r (7 and 6 atoms) with each half of s is exact.
  std::uint16_t composed(std::uint16_t r, std::uint16_t s) const {
    const PairCompositions& t = *compositions_;
    const unsigned rl = r & 127u, rh = r >> 7, sl = s & 127u, sh = s >> 7;
    return static_cast<std::uint16_t>(t.low_low[rl][sl] | t.low_high[rl][sh] | t.high_low[rh][sl] |
                                      t.high_high[rh][sh]);
  }

  void bump(std::uint32_t i, std::uint32_t j) {
    ++pair_weight_[std::min(i, j) * objects_ + std::max(i, j)];
  }
  std::uint32_t weight(const Var& v) const {
    return pair_weight_[std::min(v.oa, v.ob) * objects_ + std::max(v.oa, v.ob)];
  }

  void clear_queue() {
    for (const auto& [a, at] : queue_) queued_[a][at] = 0;
    queue_.clear();
  }

  // Every decision so far: the explanation of what the labels refute.
  VarSet decisions(std::size_t count) const {
    VarSet out(decisions_.begin(), decisions_.begin() + static_cast<std::ptrdiff_t>(count));
    std::sort(out.begin(), out.end());
    return out;
  }

  // Why disjunct k of v is refuted: its constraints and its prefix of decisions.
  VarSet reason(const Var& v, std::size_t k) const {
    if (v.prefix[k] == 0) return v.why[k];
    VarSet out = decisions(v.prefix[k]);
    unite(out, v.why[k]);
    return out;
  }

  // The constraints on a shortest path from `from` to `to` on axis `a`, added
  // to `out`, found edge by edge (an edge (x, y) is on one when its weight and
  // d(y, to) make d(x, to)). False when the walk does not get through (around
  // a cycle of weight zero).
  bool path(int a, PointId from, PointId to, VarSet& out) {
    const Stn& stn = stn_[a];
    std::uint32_t x = from.index();
    ++stamp_now_;
    while (x != to.index()) {
      stamp_[x] = stamp_now_;
      const std::int64_t dx = stn.distance(PointId::at(x), to).raw();
      bool stepped = false;
      for (const Edge& f : out_[a][x]) {
        const std::uint32_t y = f.to.index();
        if (stamp_[y] == stamp_now_ || !f.bound.is_finite()) continue;
        const std::int64_t dy = stn.distance(f.to, to).raw();
        if (dy == kRawInf || add_raw(f.bound.raw(), dy) != dx) continue;
        if (f.tag != kInternal && f.tag >= first_tag_) out.push_back(f.tag - first_tag_);
        x = y;
        stepped = true;
        break;
      }
      if (!stepped) return false;
    }
    return true;
  }

  // The constraints on the negative cycle that `e` closes with the matrix (the
  // path back from e.to to e.from); all assigned ones when it is not found.
  VarSet explain(int a, const Edge& e) {
    VarSet out;
    if (!path(a, e.to, e.from, out)) return assigned();
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  VarSet assigned() const {
    VarSet out;
    for (std::uint32_t j = 0; j < vars_.size(); ++j) {
      if (vars_[j].assigned) out.push_back(j);
    }
    return out;
  }

  // `s` with every forced constraint replaced by the constraints that forced
  // it, until only decisions are left.
  VarSet resolved(const VarSet& s) {
    VarSet out;
    std::vector<std::uint32_t> work(s.begin(), s.end());
    ++seen_now_;
    while (!work.empty()) {
      const std::uint32_t v = work.back();
      work.pop_back();
      if (seen_[v] == seen_now_) continue;
      seen_[v] = seen_now_;
      const Var& var = vars_[v];
      if (var.assigned && var.forced) {
        for (std::size_t k = 0; k < var.live.size(); ++k) {
          if (var.live[k]) continue;
          work.insert(work.end(), var.why[k].begin(), var.why[k].end());
          work.insert(work.end(), decisions_.begin(),
                      decisions_.begin() + static_cast<std::ptrdiff_t>(var.prefix[k]));
        }
      } else {
        out.push_back(v);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // Whether the closed network refutes a disjunct: one of its edges alone, or
  // its edges of one axis together (a negative cycle through the few points
  // they touch, each hop an edge or a distance of the matrix: since the matrix
  // is closed, a cycle through other points has a shortcut). With `why`, the
  // constraints on the cycle's paths.
  bool refuted(const AxisEdges& edges, VarSet* why) {
    for (int a = 0; a < dims_; ++a) {
      for (const Edge& e : edges[a]) {
        if (refutes(stn_[a], e)) {
          if (why) *why = explain(a, e);
          return true;
        }
      }
    }
    for (int a = 0; a < dims_; ++a) {
      if (edges[a].size() >= 2 && jointly_refuted(a, edges[a], why)) return true;
    }
    return false;
  }

  bool jointly_refuted(int a, const std::vector<Edge>& edges, VarSet* why) {
    constexpr int kMax = 6;
    std::array<PointId, kMax> pts{PointId::at(0), PointId::at(0), PointId::at(0),
                                  PointId::at(0), PointId::at(0), PointId::at(0)};
    int k = 0;
    auto index = [&](PointId p) {
      for (int i = 0; i < k; ++i) {
        if (pts[i] == p) return i;
      }
      if (k == kMax) return -1;
      pts[k] = p;
      return k++;
    };
    for (const Edge& e : edges) {
      if (index(e.from) < 0 || index(e.to) < 0) return false;  // not a box relation's edges
    }
    const Stn& stn = stn_[a];
    std::array<std::array<std::int64_t, kMax>, kMax> w{};
    std::array<std::array<bool, kMax>, kMax> by_edge{};
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j < k; ++j) w[i][j] = stn.distance(pts[i], pts[j]).raw();
    }
    for (const Edge& e : edges) {
      const int i = index(e.from), j = index(e.to);
      if (e.bound.raw() < w[i][j]) w[i][j] = e.bound.raw(), by_edge[i][j] = true;
    }
    // Every simple cycle, from its least point: a depth-first walk.
    std::array<int, kMax> cycle{};
    std::array<bool, kMax> on{};
    int found = 0;  // the length of the negative cycle in `cycle`
    auto walk = [&](auto& self, int depth, std::int64_t sum) -> void {
      const int here = cycle[depth - 1];
      if (depth >= 2 && w[here][cycle[0]] != kRawInf &&
          add_raw(sum, w[here][cycle[0]]) < kRawZero) {
        found = depth;
        return;
      }
      if (depth >= kMax) return;  // every point is on the path (and the compiler sees the bound)
      for (int next = cycle[0] + 1; next < k && !found; ++next) {
        if (on[next] || w[here][next] == kRawInf) continue;
        on[next] = true;
        cycle[depth] = next;
        self(self, depth + 1, depth == 1 ? w[here][next] : add_raw(sum, w[here][next]));
        on[next] = false;
      }
    };
    for (int first = 0; first < k && !found; ++first) {
      cycle[0] = first;
      on.fill(false);
      on[first] = true;
      walk(walk, 1, 0);
    }
    if (!found) return false;
    if (why) {
      VarSet out;
      for (int h = 0; h < found; ++h) {
        const int i = cycle[h], j = cycle[(h + 1) % found];
        if (by_edge[i][j]) continue;
        if (!path(a, pts[i], pts[j], out)) {
          *why = assigned();
          return true;
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      *why = std::move(out);
    }
    return true;
  }

  // Adds disjunct k of var j, edge by edge, each first tested against the
  // matrix (so that no addition fails, and none runs Bellman-Ford for its
  // cycle). False when the network refutes it, with why in `conflict`; the
  // caller's level undoes the edges added so far.
  bool assign(std::size_t j, std::size_t k, bool forced, VarSet& conflict) {
    Var& v = vars_[j];
    v.assigned = true;
    v.forced = forced;
    v.chosen = k;
    undo_.push_back({j, kAssigned});
    if (labels_on_ && v.paired) {
      for (int a = 0; a < dims_; ++a) {
        if (!tighten(a, v.oa, v.ob, v.rel[k][a])) {
          if (learning_) conflict = label_conflict();
          return false;
        }
      }
    }
    for (int a = 0; a < dims_; ++a) {
      for (const Edge& e : v.edges[k][a]) {
        if (refutes(stn_[a], e)) {
          if (learning_) {
            conflict = explain(a, e);
            unite(conflict, VarSet{static_cast<std::uint32_t>(j)});
            conflict = resolved(conflict);
          }
          return false;
        }
        [[maybe_unused]] const Status s = stn_[a].add(std::span<const Edge>(&e, 1));
        if (learning_) {
          out_[a][e.from.index()].push_back(e);
          added_.push_back({a, e.from.index()});
        }
      }
    }
    return true;
  }

  void drop(std::size_t j, std::size_t k, VarSet why, std::size_t prefix = 0) {
    Var& v = vars_[j];
    v.live[k] = false;
    --v.left;
    ++stats_.pruned;
    v.why[k] = std::move(why);
    v.prefix[k] = static_cast<std::uint32_t>(prefix);
    undo_.push_back({j, k});
  }

  // A label emptied: every decision so far (resolved, so with the forced
  // constraints' reasons, which are decisions too).
  VarSet label_conflict() { return resolved(decisions(decisions_.size())); }

  // The nogoods: a nogood with all its choices made but one drops that one.
  // False (with why) when a nogood holds whole.
  bool check_nogoods(bool& changed, VarSet& conflict) {
    for (const Nogood& g : nogoods_) {
      std::size_t open = g.size();
      bool holds = true;
      for (std::size_t i = 0; i < g.size() && holds; ++i) {
        const Var& v = vars_[g[i].first];
        if (!v.assigned) {
          if (open != g.size() || !v.live[g[i].second]) holds = false;
          open = i;
        } else if (v.chosen != g[i].second) {
          holds = false;
        }
      }
      if (!holds) continue;
      VarSet why;
      for (std::size_t i = 0; i < g.size(); ++i) {
        if (i != open) why.push_back(g[i].first);
      }
      std::sort(why.begin(), why.end());
      if (open == g.size()) {
        conflict = resolved(why);
        return false;
      }
      drop(g[open].first, g[open].second, std::move(why));
      changed = true;
    }
    return true;
  }

  // Drops every disjunct the network (or a nogood) refutes; commits a
  // constraint left with one; until nothing changes. False when a constraint
  // has none left, with why in `conflict`.
  bool forward_check(VarSet& conflict) {
    for (bool changed = true; changed;) {
      changed = false;
      if (learning_ && !check_nogoods(changed, conflict)) return false;
      if (labels_on_ && !propagate_labels()) {
        if (learning_) conflict = label_conflict();
        return false;
      }
      for (std::size_t j = 0; j < vars_.size(); ++j) {
        Var& v = vars_[j];
        if (v.assigned) continue;
        bool dropped = false;
        for (std::size_t k = 0; k < v.live.size(); ++k) {
          if (!v.live[k]) continue;
          if (labels_on_ && label_refuted(v, k)) {
            drop(j, k, {}, decisions_.size());
            ++stats_.path_pruned;
            dropped = true;
            continue;
          }
          VarSet why;
          if (refuted(v.edges[k], learning_ ? &why : nullptr)) {
            drop(j, k, std::move(why));
            dropped = true;
          }
        }
        if (v.left == 0) {
          if (labels_on_ && v.paired) bump(v.oa, v.ob);
          if (learning_) {
            VarSet all;
            for (std::size_t k = 0; k < v.live.size(); ++k) unite(all, reason(v, k));
            conflict = resolved(all);
          }
          return false;
        }
        if (labels_on_ && dropped) {
          if (!tighten_var(j)) {
            if (learning_) conflict = label_conflict();
            return false;
          }
          changed = changed || !queue_.empty();
        }
        if (v.left == 1) {
          const std::size_t k = static_cast<std::size_t>(
              std::find(v.live.begin(), v.live.end(), true) - v.live.begin());
          ++stats_.forced;
          if (!assign(j, k, true, conflict)) return false;
          changed = true;
        }
      }
    }
    return true;
  }

  // A witness of the network as it stands: one placement per axis, each point
  // as low as the others let it be (the negated potentials of the reversed
  // edges: exact, strict edges held strictly, see PathWeight). When it
  // satisfies a disjunct of every constraint left, those disjuncts are a
  // scenario (the witness satisfies all of it), and the search is over; else
  // each constraint is marked `witnessed` or not.
  bool witness_holds() {
    for (int a = 0; a < dims_; ++a) {
      const std::span<const Edge> parts[1] = {stn_[a].edges()};
      const detail::Digraph g(parts, stn_[a].size(), true);
      [[maybe_unused]] const bool ok = detail::potentials(g, witness_[a]);
      assert(ok);  // the network is consistent
      for (Wide& h : witness_[a]) h = -h;
    }
    bool all = true;
    for (Var& v : vars_) {
      if (v.assigned) continue;
      v.witnessed = false;
      // Any disjunct will do, live or not: what the witness satisfies holds.
      for (std::size_t k = 0; k < v.edges.size() && !v.witnessed; ++k) {
        if (violation(v, k) == 0) {
          v.witnessed = true;
          v.chosen = k;
        }
      }
      all = all && v.witnessed;
    }
    return all;
  }

  // How far the witness is from disjunct k of v: the sum of the amounts by
  // which it misses its edges; 0 when it satisfies the disjunct.
  Wide violation(const Var& v, std::size_t k) const {
    Wide total = 0;
    for (int a = 0; a < dims_; ++a) {
      const std::vector<Wide>& h = witness_[a];
      for (const Edge& e : v.edges[k][a]) {
        if (e.bound.is_infinite()) continue;
        const Wide slack = h[e.from.index()] + PathWeight::of(e.bound).packed() - h[e.to.index()];
        if (slack < 0) total -= slack;
      }
    }
    return total;
  }

  // With labels, the unassigned constraint whose label is smallest for its
  // weight (the dead ends met through its pair) times its degree (the
  // unassigned constraints on its two objects): dom/wdeg, as constraint and
  // qualitative solvers choose. Without labels, the first with the fewest live
  // disjuncts, among those the witness does not satisfy if any.
  std::size_t choose() const {
    if (labels_on_) return choose_weighted();
    std::size_t best = vars_.size();
    std::uint64_t best_key = 0;
    for (std::size_t j = 0; j < vars_.size(); ++j) {
      const Var& v = vars_[j];
      if (v.assigned) continue;
      // One the witness satisfies waits behind all others: the network's
      // pruning says little there, the witness's conflicts more.
      const std::uint64_t waits = v.witnessed ? std::uint64_t{1} << 62 : 0;
      const std::uint64_t key = (static_cast<std::uint64_t>(v.left) << 40) + waits;
      if (best == vars_.size() || key < best_key) best = j, best_key = key;
      if (v.left <= 1) break;
    }
    return best;
  }

  std::size_t choose_weighted() const {
    std::vector<std::uint32_t> degree(objects_, 0);
    for (const Var& v : vars_) {
      if (!v.assigned && v.paired) ++degree[v.oa], ++degree[v.ob];
    }
    std::size_t best = vars_.size();
    double best_key = 0;
    for (std::size_t j = 0; j < vars_.size(); ++j) {
      const Var& v = vars_[j];
      if (v.assigned) continue;
      if (v.left <= 1) return j;
      double key = static_cast<double>(v.left);  // one object: no label, no pair
      if (v.paired) {
        int atoms = 0;
        for (int a = 0; a < dims_; ++a) {
          atoms += Relation::from_bits(label_[a][v.oa * objects_ + v.ob]).size();
        }
        key = atoms / (static_cast<double>(weight(v)) * (degree[v.oa] + degree[v.ob]));
      }
      if (best == vars_.size() || key < best_key) best = j, best_key = key;
    }
    return best;
  }

  Mark push() {
    for (int a = 0; a < dims_; ++a) stn_[a].push_level();
    return {undo_.size(), added_.size(), labels_trail_.size(), decisions_.size()};
  }
  void pop(const Mark& m) {
    for (int a = 0; a < dims_; ++a) stn_[a].pop_level();
    clear_queue();
    while (labels_trail_.size() > m.labels) {
      const LabelUndo& u = labels_trail_.back();
      const std::uint32_t i = u.at / static_cast<std::uint32_t>(objects_);
      const std::uint32_t j = u.at % static_cast<std::uint32_t>(objects_);
      label_[u.axis][u.at] = u.old;
      label_[u.axis][j * objects_ + i] = Relation::from_bits(u.old).inverse().bits();
      labels_trail_.pop_back();
    }
    decisions_.resize(m.decisions);
    while (added_.size() > m.added) {
      out_[added_.back().first][added_.back().second].pop_back();
      added_.pop_back();
    }
    while (undo_.size() > m.undo) {
      const Undo u = undo_.back();
      undo_.pop_back();
      Var& v = vars_[u.var];
      if (u.disjunct == kAssigned) {
        v.assigned = false;
        v.forced = false;
      } else {
        v.live[u.disjunct] = true;
        ++v.left;
      }
    }
  }

  void learn(const VarSet& conflict) {
    if (conflict.empty() || conflict.size() > kMaxNogoodSize || nogoods_.size() >= kMaxNogoods) {
      return;
    }
    Nogood g;
    for (std::uint32_t v : conflict) g.push_back({v, static_cast<std::uint32_t>(vars_[v].chosen)});
    nogoods_.push_back(std::move(g));
    ++stats_.nogoods;
  }

  // Takes the atoms `failed` out of var j's label (they failed as disjuncts of
  // j under the decisions before it). False when the label is left empty.
  bool excluded(std::size_t j, const std::array<std::uint16_t, kMaxDimensions>& failed,
                VarSet& conflict) {
    const Var& v = vars_[j];
    if (!labels_on_ || !v.paired) return true;
    for (int a = 0; a < dims_; ++a) {
      if (failed[a] != 0 && !tighten(a, v.oa, v.ob, static_cast<std::uint16_t>(~failed[a]))) {
        if (learning_) conflict = label_conflict();
        return false;
      }
    }
    return true;
  }

  // Finds a consistent choice for every constraint left; false with the
  // decisions that make it impossible (conflict-directed backjumping: a dead
  // end that does not involve this level's decision goes straight back past it).
  bool descend(VarSet& conflict) {
    if (options_.forward_checking && witness_holds()) return true;
    const std::size_t j = choose();
    if (j == vars_.size()) return true;
    const auto jv = static_cast<std::uint32_t>(j);
    VarSet acc;
    if (learning_) {
      for (std::size_t k = 0; k < vars_[j].live.size(); ++k) {
        if (!vars_[j].live[k]) unite(acc, resolved(reason(vars_[j], k)));
      }
    }
    // The atoms of the disjuncts tried here and failed, by axis: out of the
    // pair's label for the next ones, so that no atom is searched twice.
    std::array<std::uint16_t, kMaxDimensions> failed{};
    // With labels, the widest disjunct (most atoms left in the label) first:
    // it constrains the other pairs least, and the ones after it lose its
    // atoms when it fails. Without, the one the witness is nearest to: the
    // least the placement must move.
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < vars_[j].live.size(); ++k) {
      if (vars_[j].live[k]) order.push_back(k);
    }
    if (options_.forward_checking && !labels_on_) {
      std::vector<Wide> away(vars_[j].live.size(), 0);
      for (const std::size_t k : order) away[k] = violation(vars_[j], k);
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return away[x] < away[y]; });
    }
    if (labels_on_ && vars_[j].paired) {
      const Var& v = vars_[j];
      auto width = [&](std::size_t k) {
        int w = 0;
        for (int a = 0; a < dims_; ++a) {
          w += Relation::from_bits(v.rel[k][a] & label_[a][v.oa * objects_ + v.ob]).size();
        }
        return w;
      };
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return width(x) > width(y); });
    }
    for (const std::size_t k : order) {
      if (options_.node_limit != 0 && stats_.nodes >= options_.node_limit) stopped_ = true;
      if (restart_at_ != 0 && stats_.nodes >= restart_at_) restart_ = true;
      if (stopped_ || restart_) return false;
      ++stats_.nodes;
      const Mark mark = push();
      decisions_.push_back(jv);
      VarSet c;
      if (excluded(j, failed, c) && assign(j, k, false, c) &&
          (!options_.forward_checking || forward_check(c)) && descend(c)) {
        return true;
      }
      pop(mark);
      if (labels_on_ && vars_[j].plain[k]) {
        for (int a = 0; a < dims_; ++a) {
          if (vars_[j].rel[k][a] != kAll)
            failed[a] = static_cast<std::uint16_t>(failed[a] | vars_[j].rel[k][a]);
        }
      }
      ++stats_.backtracks;
      if (stopped_ || restart_) return false;
      if (!learning_) continue;
      if (!contains(c, jv)) {
        ++stats_.backjumps;
        conflict = std::move(c);
        return false;
      }
      c.erase(std::lower_bound(c.begin(), c.end(), jv));
      unite(acc, c);
    }
    if (learning_) learn(acc);
    conflict = std::move(acc);
    return false;
  }

  int dims_;
  SearchOptions options_;
  bool learning_;
  bool labels_on_;
  std::size_t objects_;
  std::uint32_t first_tag_;
  // The labels by axis, [i * objects + j] the atoms left between objects i and
  // j; changed ones queued for path consistency; changes kept to undo them.
  std::array<std::vector<std::uint16_t>, kMaxDimensions> label_;
  std::array<std::vector<std::uint8_t>, kMaxDimensions> queued_;
  std::vector<std::pair<int, std::uint32_t>> queue_;
  std::vector<LabelUndo> labels_trail_;
  // By atom x: the atoms y with x ; y universal, and those with y ; x universal.
  std::array<std::uint16_t, kAtomCount> universal_after_{};
  std::array<std::uint16_t, kAtomCount> universal_before_{};
  const PairCompositions* compositions_ = nullptr;  // set with the labels
  std::vector<std::uint32_t> decisions_;            // the variables decided, in order
  std::array<Stn, kMaxDimensions> stn_;
  std::array<std::vector<Wide>, kMaxDimensions> witness_;           // by point, per axis
  std::array<std::vector<std::vector<Edge>>, kMaxDimensions> out_;  // edges by their from point
  std::vector<std::pair<int, std::uint32_t>> added_;  // (axis, from) of each decision edge
  std::vector<Var> vars_;
  std::vector<Undo> undo_;
  std::vector<Nogood> nogoods_;
  std::vector<std::uint64_t> stamp_;  // points visited by the current explanation
  std::uint64_t stamp_now_ = 0;
  std::vector<std::uint64_t> seen_;  // variables met by the current resolution
  std::uint64_t seen_now_ = 0;
  bool consistent_ = true;
  bool stopped_ = false;          // the node limit was reached
  bool restart_ = false;          // this round's cutoff was reached: unwind
  std::uint64_t restart_at_ = 0;  // the node count that ends this round (0: none)
  // By pair (i < j), i * objects + j: 1 and one more for each dead end of path
  // consistency on a triangle through it, or of its disjunction's disjuncts.
  std::vector<std::uint32_t> pair_weight_;
  SearchStats stats_;
};

}  // namespace

SearchResult search(const Problem& p, const SearchOptions& options) {
  return Engine(p, options).run();
}

Problem scenario_problem(const Problem& p, std::span<const std::size_t> scenario) {
  Problem out = p;
  out.disjunctions.clear();
  for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
    out.constraints.push_back(p.disjunctions[j].choose(scenario[j]));
  }
  return out;
}

namespace {

// The next combination of `k` of `n` (indices ascending), false after the last.
bool next_combination(std::vector<std::size_t>& c, std::size_t n) {
  const std::size_t k = c.size();
  for (std::size_t i = k; i-- > 0;) {
    if (c[i] < n - k + i) {
      ++c[i];
      for (std::size_t j = i + 1; j < k; ++j) c[j] = c[j - 1] + 1;
      return true;
    }
  }
  return false;
}

}  // namespace

Problem recovery_scenario(const Problem& p, std::size_t max_searches) {
  const SearchResult whole = search(p);
  if (whole.consistent) return scenario_problem(p, whole.scenario);
  std::vector<std::size_t> movable;  // object indices
  for (std::size_t o = 0; o < p.names.size(); ++o) {
    const bool has_at =
        std::any_of(p.constraints.begin(), p.constraints.end(), [&](const Constraint& c) {
          const auto* at = std::get_if<AtConstraint>(&c.what);
          return at && at->object.index() == o;
        });
    if (has_at && !(o < p.fixed.size() && p.fixed[o])) movable.push_back(o);
  }
  std::size_t searches = 1;
  for (std::size_t k = 1; k <= movable.size(); ++k) {
    std::vector<std::size_t> pick(k);
    for (std::size_t i = 0; i < k; ++i) pick[i] = i;
    do {
      if (searches++ >= max_searches) break;
      Problem without = p;
      std::erase_if(without.constraints, [&](const Constraint& c) {
        const auto* at = std::get_if<AtConstraint>(&c.what);
        return at && std::any_of(pick.begin(), pick.end(),
                                 [&](std::size_t i) { return at->object.index() == movable[i]; });
      });
      const SearchResult r = search(without);
      if (r.consistent) return scenario_problem(p, r.scenario);
    } while (next_combination(pick, movable.size()));
  }
  return scenario_problem(p, std::vector<std::size_t>(p.disjunctions.size(), 0));
}

namespace {

// `r` widened to hold `more`, each end keeping its strictness.
Range widen(const Range& r, const Range& more) {
  Range out = r;
  if (!out.lo.infinite && (more.lo.infinite || more.lo.value < out.lo.value ||
                           (more.lo.value == out.lo.value && !more.lo.open))) {
    out.lo = more.lo;
  }
  if (!out.hi.infinite && (more.hi.infinite || more.hi.value > out.hi.value ||
                           (more.hi.value == out.hi.value && !more.hi.open))) {
    out.hi = more.hi;
  }
  return out;
}

// Every point's range in scenario `scenario` of `p`, widening `into`.
void widen_by(const Problem& p, std::span<const std::size_t> scenario, std::vector<BoxRanges>& into,
              bool first) {
  const Problem s = scenario_problem(p, scenario);
  Network net = s.network();
  [[maybe_unused]] const bool ok = static_cast<bool>(net.add_all(s.constraints));
  assert(ok);
  for (std::size_t o = 0; o < p.names.size(); ++o) {
    for (int a = 0; a < p.dimensions; ++a) {
      for (int side = 0; side < 2; ++side) {
        const Range r = net.range(p.id(o), a, side == 0 ? Side::start : Side::end);
        into[o][a][side] = first ? r : widen(into[o][a][side], r);
      }
    }
  }
}

}  // namespace

std::vector<BoxRanges> hull(const Problem& p, SearchStats* stats) {
  std::vector<BoxRanges> out(p.names.size());
  const SearchResult first = search(p);
  if (stats) *stats += first.stats;
  if (!first.consistent) return out;
  widen_by(p, first.scenario, out, true);
  for (std::size_t o = 0; o < p.names.size(); ++o) {
    for (int a = 0; a < p.dimensions; ++a) {
      for (int side = 0; side < 2; ++side) {
        for (int up = 0; up < 2; ++up) {
          for (;;) {
            const Range best = out[o][a][side];
            const Limit end = up ? best.hi : best.lo;
            if (end.infinite) break;
            // Beyond the best: past a closed end, or at an open one.
            const Limit beyond{end.value, !end.open, false};
            AtConstraint at{p.id(o), {}, {}};
            (side == 0 ? at.start : at.end)[a] =
                up ? Range{beyond, Limit::unbounded()} : Range{Limit::unbounded(), beyond};
            Problem more = p;
            more.constraints.push_back({at, std::nullopt});
            const SearchResult r = search(more);
            if (stats) *stats += r.stats;
            if (!r.consistent) break;
            widen_by(p, r.scenario, out, false);
          }
        }
      }
    }
  }
  return out;
}

std::int64_t line_of(const Problem& p, ConstraintRef c) {
  const auto& source =
      c.disjunctive ? p.disjunctions[c.index].source : p.constraints[c.index].source;
  return source ? source->line : 0;
}

Problem subproblem(const Problem& p, std::span<const ConstraintRef> keep) {
  Problem out;
  out.dimensions = p.dimensions;
  out.axis_names = p.axis_names;
  out.names = p.names;
  out.fixed = p.fixed;
  out.family = p.family;
  for (const ConstraintRef& c : keep) {
    if (c.disjunctive) {
      out.disjunctions.push_back(p.disjunctions[c.index]);
    } else {
      out.constraints.push_back(p.constraints[c.index]);
    }
  }
  return out;
}

std::vector<ConstraintRef> irreducible_conflict(const Problem& p, SearchStats* stats) {
  std::vector<ConstraintRef> set;
  for (std::size_t i = 0; i < p.constraints.size(); ++i) set.push_back({false, i});
  for (std::size_t j = 0; j < p.disjunctions.size(); ++j) set.push_back({true, j});
  std::stable_sort(set.begin(), set.end(), [&](const ConstraintRef& x, const ConstraintRef& y) {
    return line_of(p, x) < line_of(p, y);
  });
  auto inconsistent = [&](const std::vector<ConstraintRef>& trial) {
    const SearchResult r = search(subproblem(p, trial));
    if (stats) *stats += r.stats;
    return !r.consistent;
  };
  // Deletion by blocks: a block whose removal keeps the set inconsistent goes
  // at once; the last pass, one at a time, makes the set irreducible (each
  // constraint kept was needed by a superset of the final set).
  for (std::size_t block = std::max<std::size_t>(set.size() / 2, 1);; block /= 2) {
    for (std::size_t i = 0; i < set.size();) {
      std::vector<ConstraintRef> trial(set.begin(), set.begin() + static_cast<std::ptrdiff_t>(i));
      const std::size_t end = std::min(set.size(), i + block);
      trial.insert(trial.end(), set.begin() + static_cast<std::ptrdiff_t>(end), set.end());
      if (inconsistent(trial)) {
        set = std::move(trial);
      } else {
        i = end;
      }
    }
    if (block == 1) break;
  }
  return set;
}

}  // namespace araplus
