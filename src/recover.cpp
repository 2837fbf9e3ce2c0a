// SPDX-License-Identifier: MIT
#include "araplus/recover.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "araplus/anchored.h"
#include "araplus/explain.h"

namespace araplus {
namespace {

const AtConstraint* at_of(const Constraint& c) { return std::get_if<AtConstraint>(&c.what); }

// Indices into `ids` of the rejected constraints of `r` (ids are in input order).
std::vector<std::size_t> positions(const AddResult& r) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < r.ids().size(); ++i) {
    if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i])) {
      out.push_back(i);
    }
  }
  return out;
}

// The part every search shares: the movable objects, the test of the problem as
// given, and the base network without any candidate `At`.
struct Prelude {
  Culprits result;
  bool done = false;
  // When `consistent`: the whole problem; when `recovered`: the base (every
  // constraint but the candidates' `At`s), closed; when `impossible`: the objects only.
  Network net;
  // Per movable object: the indices of its `At` constraints, ascending.
  std::vector<std::vector<std::size_t>> ats;

  // `checked`: the caller's refusal of the problem as given, or null.
  Prelude(const Problem& p, const RecoverOptions& o, const AddResult* checked = nullptr)
      : net(p.network(o.grid)) {
    // First, as given; this also rejects a malformed constraint before anything
    // else. A refusal the caller already has is taken as it is.
    std::optional<Network> full;
    std::optional<AddResult> tested;  // when the caller has none
    if (!checked) tested = full.emplace(net).add_all(p.constraints);
    const AddResult& whole = checked ? *checked : *tested;

    std::vector<char> has_at(p.names.size(), 0);
    for (const Constraint& c : p.constraints) {
      if (const AtConstraint* at = at_of(c)) has_at[at->object.index()] = 1;
    }
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      if (has_at[i] && !p.fixed[i]) result.movable.push_back(p.id(i));
    }
    std::sort(result.movable.begin(), result.movable.end(),
              [&](ObjectId a, ObjectId b) { return p.names[a.index()] < p.names[b.index()]; });
    std::vector<int> slot(p.names.size(), -1);
    for (std::size_t j = 0; j < result.movable.size(); ++j) {
      slot[result.movable[j].index()] = static_cast<int>(j);
    }
    ats.resize(result.movable.size());
    for (std::size_t i = 0; i < p.constraints.size(); ++i) {
      if (const AtConstraint* at = at_of(p.constraints[i])) {
        if (slot[at->object.index()] >= 0) ats[slot[at->object.index()]].push_back(i);
      }
    }

    if (whole) {
      net = std::move(*full);
      done = true;
      return;
    }
    result.conflict = positions(whole);
    result.conflict_axis = whole.conflict_axis();

    std::vector<std::size_t> kept;  // problem index of each base constraint
    std::vector<Constraint> cs;
    kept.reserve(p.constraints.size());
    cs.reserve(p.constraints.size());  // no regrowth: a Constraint is large
    for (std::size_t i = 0; i < p.constraints.size(); ++i) {
      const AtConstraint* at = at_of(p.constraints[i]);
      if (at && slot[at->object.index()] >= 0) continue;
      kept.push_back(i);
      cs.push_back(p.constraints[i]);
    }
    const AddResult r = net.add_all(std::move(cs));
    if (!r) {
      result.outcome = Culprits::Outcome::impossible;
      result.conflict.clear();
      for (std::size_t k : positions(r)) result.conflict.push_back(kept[k]);
      result.conflict_axis = r.conflict_axis();
      done = true;
      return;
    }
    result.outcome = Culprits::Outcome::recovered;
  }
};

// The least rigidity, ties to the first.
std::size_t least_rigid(const std::vector<Candidate>& cs) {
  std::size_t chosen = 0;
  for (std::size_t i = 1; i < cs.size(); ++i) {
    if (cs[i].rigidity < cs[chosen].rigidity) chosen = i;
  }
  return chosen;
}

void choose(Culprits& c) {
  c.chosen = least_rigid(c.candidates);
  if (!c.candidates.empty()) c.chosen_set = c.candidates[c.chosen].remove;
}

// The limits of one search (RecoverOptions): a deadline, read every 256 nodes,
// and the most culprit sets one group may have.
class Budget {
 public:
  explicit Budget(const RecoverOptions& o)
      : max_(o.max_candidates),
        timeout_(o.timeout),
        deadline_(std::chrono::steady_clock::now() + o.timeout) {}

  void tick() {
    if (timeout_.count() <= 0 || (++ticks_ & 255) != 0) return;
    if (std::chrono::steady_clock::now() < deadline_) return;
    throw SearchLimitError("the culprit search passed its time limit of " +
                           Fixed::ratio(timeout_.count(), 1000).to_string() + " s");
  }
  // After a group's `sets`-th culprit set of `size` objects.
  void count(std::size_t sets, std::size_t size) const {
    if (max_ == 0 || sets <= max_) return;
    throw SearchLimitError("one group of candidates has more than " + std::to_string(max_) +
                           " culprit sets of the least size (" + std::to_string(size) +
                           (size == 1 ? " object" : " objects") + " each)");
  }

 private:
  std::size_t max_;
  std::chrono::milliseconds timeout_;
  std::chrono::steady_clock::time_point deadline_;
  std::uint32_t ticks_ = 0;
};

// One `At` edge of a candidate, on its axis.
struct AxisEdge {
  int axis;
  Edge edge;
};

// Per movable object: the edges of its `At` constraints.
std::vector<std::vector<AxisEdge>> candidate_edges(const Problem& p, const Prelude& pre) {
  std::vector<std::vector<AxisEdge>> out(pre.result.movable.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    for (std::size_t i : pre.ats[j]) {
      const auto metric = pre.net.metric(p.constraints[i]);
      for (int a = 0; a < pre.net.dimensions(); ++a) {
        for (const Edge& e : metric[a]) out[j].push_back(AxisEdge{a, e});
      }
    }
  }
  return out;
}

// The network of one search node: the closed base plus the `At` edges of the
// candidates kept so far, one AnchoredStn per axis (those edges all touch the
// origin, so each costs O(N) and the node's distances are exactly the
// closure's). An edge is tagged with its candidate, so that a rejected edge
// names the (at most two) candidates on its negative cycle.
class Node {
 public:
  static constexpr std::int32_t kBase = -1;

  explicit Node(const Network& base) : dims_(base.dimensions()) {
    for (int a = 0; a < dims_; ++a) axes_.emplace_back(base.axis(a));
  }

  // Adds edge `e` of candidate `by` on `axis` (e starts or ends at the origin).
  // On a negative cycle returns false and sets `other` to the candidate (or
  // kBase) whose bound closed it.
  bool add(int axis, const Edge& e, std::int32_t by, std::int32_t& other) {
    std::uint32_t blocker = kInternal;
    const Edge tagged{e.from, e.to, e.bound, static_cast<std::uint32_t>(by)};
    if (axes_[axis].add(tagged, &blocker)) return true;
    other = blocker == kInternal ? kBase : static_cast<std::int32_t>(blocker);
    return false;
  }

  // Whether `e` (on `axis`, at the origin) would close a negative cycle.
  bool closes(int axis, const Edge& e) const {
    const AnchoredStn& s = axes_[axis];
    const PointId o = s.base().origin();
    if (e.bound.is_infinite()) return false;
    const Bound back = e.from == o ? s.distance(e.to, o) : s.distance(o, e.from);
    return e.bound + back < Bound::zero();
  }

  // Adds every edge of `edges`, tagged `by`; false at the first that closes a cycle.
  bool add_all(std::span<const AxisEdge> edges, std::int32_t by) {
    std::int32_t other = kBase;
    for (const AxisEdge& ae : edges) {
      if (!add(ae.axis, ae.edge, by, other)) return false;
    }
    return true;
  }

  void push_level() {
    for (AnchoredStn& axis : axes_) axis.push_level();
  }
  void pop_level() {
    for (AnchoredStn& axis : axes_) axis.pop_level();
  }

  // The rigidity of the node's network, the same double as `rigidity` of that
  // network closed as a Network.
  double rigidity(Rigidity kind) const {
    double sum = 0.0;
    for (const AnchoredStn& axis : axes_) {
      const Stn& stn = axis.base();
      sum += axis_rigidity_of(stn.size(), kind, [&](std::size_t i, std::size_t j) {
        return axis.distance(stn.point(i), stn.point(j));
      });
    }
    return sum / dims_;
  }

 private:
  int dims_;
  std::vector<AnchoredStn> axes_;
};

// The depth-first search of `find_culprits`, for one size k at a time.
//
// A node decides candidate i; its network (the base plus every candidate kept so
// far) is the one Node `net_`, backtracked through levels: a drop adds nothing,
// a keep adds the candidate's edges inside a level popped once its subtree is
// done. Once no drop is left, the rest is added in one go.
class Search {
 public:
  // Over the candidates `movable` (sorted by name, with their edges) on top of
  // the consistent network `base`; the sets go to `out`.
  Search(const RecoverOptions& o, const Network& base, std::span<const ObjectId> movable,
         std::vector<std::vector<AxisEdge>> edges, std::vector<Candidate>& out, Budget& budget)
      : options_(o),
        movable_(movable),
        m_(movable.size()),
        edges_(std::move(edges)),
        out_(out),
        budget_(budget),
        net_(base) {
    state_.assign(m_, kUndecided);
    used_.assign(m_, 0);
  }

  // Every culprit set of the least size, in name order.
  void run() {
    for (std::size_t k = 1; k <= m_ && out_.empty(); ++k) {
      if (feasible(0, k)) visit(0, k);
    }
  }

 private:
  enum : char { kUndecided, kKept, kDropped };

  // Precondition: `feasible(i, budget)`. Leaves `net_` as it found it.
  void visit(std::size_t i, std::size_t budget) {
    budget_.tick();
    if (budget == 0) {  // keep all the rest
      net_.push_level();
      if (keep(net_, i, m_)) record(net_);
      net_.pop_level();
      return;
    }
    state_[i] = kDropped;
    if (feasible(i + 1, budget - 1)) visit(i + 1, budget - 1);
    state_[i] = kKept;
    if (feasible(i + 1, budget)) {
      net_.push_level();
      if (keep(net_, i, i + 1)) visit(i + 1, budget);
      net_.pop_level();
    }
    state_[i] = kUndecided;
  }

  void record(const Node& net) {
    Candidate c;
    for (std::size_t j = 0; j < m_; ++j) {
      if (state_[j] == kDropped) c.remove.push_back(movable_[j]);
    }
    c.rigidity = net.rigidity(options_.rigidity);
    const std::size_t size = c.remove.size();
    out_.push_back(std::move(c));
    budget_.count(out_.size(), size);
  }

  // Adds the edges of candidates [from, to); on a conflict learns it (the
  // rejecting candidate and the one whose bound it hit) and returns false, `net`
  // then holding part of them (the caller pops its level).
  bool keep(Node& net, std::size_t from, std::size_t to) {
    for (std::size_t j = from; j < to; ++j) {
      const auto by = static_cast<std::int32_t>(j);
      for (const AxisEdge& ae : edges_[j]) {
        std::int32_t other = Node::kBase;
        if (!net.add(ae.axis, ae.edge, by, other)) {
          std::vector<std::uint32_t> conflict{static_cast<std::uint32_t>(j)};
          if (other != Node::kBase && other != by) {
            conflict.push_back(static_cast<std::uint32_t>(other));
          }
          learn(std::move(conflict));
          return false;
        }
      }
    }
    return true;
  }

  void learn(std::vector<std::uint32_t> conflict) {
    std::sort(conflict.begin(), conflict.end());
    if (std::find(conflicts_.begin(), conflicts_.end(), conflict) != conflicts_.end()) return;
    // Kept by size, small first: the greedy packing in `feasible` finds more.
    auto at = std::upper_bound(conflicts_.begin(), conflicts_.end(), conflict,
                               [](const auto& x, const auto& y) { return x.size() < y.size(); });
    conflicts_.insert(at, std::move(conflict));
  }

  // False when no way of deciding candidates i.. that drops exactly `budget` of
  // them hits every known conflict. Two tests: more than `budget` unhit conflicts
  // disjoint on the undecided candidates (greedy packing, any budget), then, for
  // small budgets, the exact one: no `budget` undecided candidates hit them all.
  bool feasible(std::size_t i, std::size_t budget) {
    if (m_ - i < budget) return false;
    std::fill(used_.begin(), used_.end(), 0);
    std::size_t disjoint = 0;
    for (const auto& conflict : conflicts_) {
      bool hit = false, free = true, open = false;
      for (std::uint32_t c : conflict) {
        if (state_[c] == kDropped) hit = true;
        if (state_[c] == kUndecided) {
          open = true;
          if (used_[c]) free = false;
        }
      }
      if (hit) continue;
      if (!open) return false;
      if (!free) continue;
      for (std::uint32_t c : conflict) {
        if (state_[c] == kUndecided) used_[c] = 1;
      }
      if (++disjoint > budget) return false;
    }
    return budget > kExactBudget || hittable(budget);
  }

  // Whether `budget` undecided candidates hit every conflict not hit yet: branch
  // on the members of the first (smallest) unhit conflict. O(size^budget * conflicts).
  static constexpr std::size_t kExactBudget = 4;
  bool hittable(std::size_t budget) {
    const std::vector<std::uint32_t>* unhit = nullptr;
    for (const auto& conflict : conflicts_) {
      if (std::none_of(conflict.begin(), conflict.end(),
                       [&](std::uint32_t c) { return state_[c] == kDropped; })) {
        unhit = &conflict;
        break;
      }
    }
    if (!unhit) return true;
    if (budget == 0) return false;
    for (std::uint32_t c : *unhit) {
      if (state_[c] != kUndecided) continue;
      state_[c] = kDropped;  // tentatively
      const bool ok = hittable(budget - 1);
      state_[c] = kUndecided;
      if (ok) return true;
    }
    return false;
  }

  const RecoverOptions& options_;
  std::span<const ObjectId> movable_;
  std::size_t m_;
  std::vector<std::vector<AxisEdge>> edges_;  // per candidate: its `At` edges
  std::vector<Candidate>& out_;
  Budget& budget_;
  std::vector<std::vector<std::uint32_t>> conflicts_;  // candidate indices, sorted
  std::vector<char> state_;                            // per candidate; i.. are undecided at node i
  std::vector<char> used_;
  Node net_;  // the base plus the candidates kept at the current node
};

// The independent groups of the candidates (see find_culprits), each a list of
// candidate indices in name order, the groups by their first: a candidate that
// cannot be kept at all is a group of its own; the others are joined by every
// pair that cannot be kept together (one edge of one closes a negative cycle
// with the base and the other; with the base closed, an O(1) test per edge).
std::vector<std::vector<std::size_t>> independent_groups(
    const Network& base, const std::vector<std::vector<AxisEdge>>& edges, Budget& budget) {
  const std::size_t m = edges.size();
  Node node(base);
  std::vector<char> alone(m, 0), paired(m, 0);
  // Each candidate's edges are added once: with them in, the later candidates
  // are tested against it; a clash counts once both are known not to be alone.
  std::vector<std::pair<std::size_t, std::size_t>> clashes;  // (j, l), j < l, in order
  for (std::size_t j = 0; j < m; ++j) {
    budget.tick();
    node.push_level();
    alone[j] = !node.add_all(edges[j], static_cast<std::int32_t>(j));
    for (std::size_t l = j + 1; !alone[j] && l < m; ++l) {
      budget.tick();
      const bool clash = std::any_of(edges[l].begin(), edges[l].end(), [&](const AxisEdge& ae) {
        return node.closes(ae.axis, ae.edge);
      });
      if (clash) clashes.emplace_back(j, l);
    }
    node.pop_level();
  }
  std::vector<std::size_t> root(m);
  for (std::size_t j = 0; j < m; ++j) root[j] = j;
  auto find = [&](std::size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (const auto& [j, l] : clashes) {
    if (alone[l]) continue;
    paired[j] = paired[l] = 1;
    root[find(l)] = find(j);
  }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> slot(m, m);
  for (std::size_t j = 0; j < m; ++j) {
    if (alone[j]) {
      groups.push_back({j});
    } else if (paired[j]) {
      std::size_t& g = slot[find(j)];
      if (g == m) {
        g = groups.size();
        groups.emplace_back();
      }
      groups[g].push_back(j);
    }
  }
  return groups;
}

// The product of the groups' counts, saturating at SIZE_MAX.
std::size_t product_of(const std::vector<CulpritGroup>& groups) {
  std::size_t n = 1;
  for (const CulpritGroup& g : groups) {
    const std::size_t k = g.candidates.size();
    n = k != 0 && n > SIZE_MAX / k ? SIZE_MAX : n * k;
  }
  return n;
}

// The search of `find_culprits` on a prelude whose outcome is `recovered`.
void search(const Problem& p, const RecoverOptions& o, Prelude& pre) {
  Budget budget(o);
  Culprits& r = pre.result;
  const std::vector<std::vector<AxisEdge>> edges = candidate_edges(p, pre);
  const auto groups = independent_groups(pre.net, edges, budget);
  // Every group on top of the base and the candidates in no group (kept in
  // every least set), the other groups' candidates left out.
  std::vector<char> grouped(edges.size(), 0);
  for (const auto& g : groups) {
    for (std::size_t j : g) grouped[j] = 1;
  }
  std::vector<Constraint> kept;
  for (std::size_t j = 0; j < edges.size(); ++j) {
    if (grouped[j]) continue;
    for (std::size_t i : pre.ats[j]) kept.push_back(p.constraints[i]);
  }
  std::optional<Network> more;  // the base with them, when there are any
  if (!kept.empty() && !more.emplace(pre.net).add_all(std::move(kept))) {
    throw Error("internal error: the candidates in no conflict are inconsistent");
  }
  const Network& loose = more ? *more : pre.net;
  for (const auto& g : groups) {
    CulpritGroup out;
    std::vector<std::vector<AxisEdge>> mine;
    for (std::size_t j : g) {
      out.objects.push_back(r.movable[j]);
      mine.push_back(edges[j]);
    }
    Search(o, loose, out.objects, std::move(mine), out.candidates, budget).run();
    out.chosen = least_rigid(out.candidates);
    r.groups.push_back(std::move(out));
  }
  const std::size_t sets = product_of(r.groups);
  if (r.groups.size() == 1) {
    r.candidates = r.groups.front().candidates;  // the same sets and rigidities
  } else if (o.max_candidates == 0 || sets <= o.max_candidates) {
    Search(o, pre.net, r.movable, edges, r.candidates, budget).run();
  } else {
    for (const CulpritGroup& g : r.groups) {
      const auto& set = g.candidates[g.chosen].remove;
      r.chosen_set.insert(r.chosen_set.end(), set.begin(), set.end());
    }
    std::sort(r.chosen_set.begin(), r.chosen_set.end(),
              [&](ObjectId a, ObjectId b) { return p.names[a.index()] < p.names[b.index()]; });
    return;
  }
  choose(r);
}

// Fills the middle of a range into `out`: see Move::from.
Fixed middle(const Range& r) {
  if (r.lo.infinite && r.hi.infinite) return Fixed();
  if (r.lo.infinite) return r.hi.value;
  if (r.hi.infinite) return r.lo.value;
  // Halved in millionths, rounded toward the lower end.
  return r.lo.value + Fixed::from_millionths((r.hi.value - r.lo.value).millionths() / 2);
}

// --- Ranges of an observation ----------------------------------------------------

Limit larger_lo(const Limit& x, const Limit& y) {
  if (x.infinite) return y;
  if (y.infinite) return x;
  if (x.value != y.value) return x.value > y.value ? x : y;
  return x.open ? x : y;
}
Limit smaller_hi(const Limit& x, const Limit& y) {
  if (x.infinite) return y;
  if (y.infinite) return x;
  if (x.value != y.value) return x.value < y.value ? x : y;
  return x.open ? x : y;
}
Range meet(const Range& x, const Range& y) {
  return {larger_lo(x.lo, y.lo), smaller_hi(x.hi, y.hi)};
}
Range hull(const Range& x, const Range& y) {
  auto lo = [](const Limit& a, const Limit& b) {
    if (a.infinite || b.infinite) return Limit::unbounded();
    if (a.value != b.value) return a.value < b.value ? a : b;
    return a.open ? b : a;
  };
  auto hi = [](const Limit& a, const Limit& b) {
    if (a.infinite || b.infinite) return Limit::unbounded();
    if (a.value != b.value) return a.value > b.value ? a : b;
    return a.open ? b : a;
  };
  return {lo(x.lo, y.lo), hi(x.hi, y.hi)};
}

// What `o` was observed at: see Move::observed.
Region observed_region(const Problem& p, ObjectId o) {
  Region met, spread;
  bool first = true;
  for (const Constraint& c : p.constraints) {
    const AtConstraint* at = at_of(c);
    if (!at || at->object != o) continue;
    for (int a = 0; a < p.dimensions; ++a) {
      met.lower[a] = first ? at->start[a] : meet(met.lower[a], at->start[a]);
      met.upper[a] = first ? at->end[a] : meet(met.upper[a], at->end[a]);
      spread.lower[a] = first ? at->start[a] : hull(spread.lower[a], at->start[a]);
      spread.upper[a] = first ? at->end[a] : hull(spread.upper[a], at->end[a]);
    }
    first = false;
  }
  for (int a = 0; a < p.dimensions; ++a) {
    if (met.lower[a].empty()) met.lower[a] = spread.lower[a];
    if (met.upper[a].empty()) met.upper[a] = spread.upper[a];
  }
  return met;
}

// `x - ` the nearest value of the closure of `r` (0 inside it).
Fixed offset(Fixed x, const Range& r) {
  if (!r.lo.infinite && x < r.lo.value) return x - r.lo.value;
  if (!r.hi.infinite && x > r.hi.value) return x - r.hi.value;
  return Fixed();
}

// --- Nearest placement ---------------------------------------------------------------
//
// On one axis, the culprits' points and the origin, with the distances of the
// closed network between them (`Small`). Why that suffices: a closed STN is
// decomposable, so a value for some points extends to a solution of the whole
// network exactly when it satisfies the closed distances among those points and
// the origin. Each step below adds difference edges among these points and
// recloses incrementally, so every later step sees the earlier choices, and the
// final values satisfy the closed network: the culprits can be put there.
//
// Everything is on the 1e-6 grid (integers in millionths, non-strict), where a
// difference system with integer bounds has an integer solution whenever it has
// a real one; so every least value below, read off integer bounds, is attained.

constexpr Wide kNone = static_cast<Wide>(1) << 120;  // no bound

class Small {
 public:
  explicit Small(std::size_t m) : m_(m), d_(m * m) { clear(); }
  // No edge: every distance unbounded but the diagonal's.
  void clear() {
    std::fill(d_.begin(), d_.end(), kNone);
    for (std::size_t i = 0; i < m_; ++i) at(i, i) = 0;
  }
  Wide& at(std::size_t i, std::size_t j) { return d_[i * m_ + j]; }
  Wide get(std::size_t i, std::size_t j) const { return d_[i * m_ + j]; }
  // x_v - x_u <= w, closed again in O(m^2): a shortest path through the new edge
  // is d(i,u) + w + d(v,j). Precondition (each step chooses inside the bounds):
  // consistent, w + d(v,u) >= 0.
  void add(std::size_t u, std::size_t v, Wide w) {
    if (get(v, u) != kNone && w + get(v, u) < 0) {
      throw Error("internal error: a nearest placement step left the bounds");
    }
    if (w >= get(u, v)) return;
    for (std::size_t i = 0; i < m_; ++i) {
      if (get(i, u) == kNone) continue;
      for (std::size_t j = 0; j < m_; ++j) {
        if (get(v, j) == kNone) continue;
        const Wide via = get(i, u) + w + get(v, j);
        if (via < get(i, j)) at(i, j) = via;
      }
    }
  }
  // The range of point p: [lo, hi], kNone for no bound (lo as -lo).
  Wide up(std::size_t p) const { return get(0, p); }
  Wide down(std::size_t p) const { return get(p, 0); }  // x_p >= -down

 private:
  std::size_t m_;
  std::vector<Wide> d_;
};

// An observed range on the grid: [lo, hi], or no bound (closure values).
struct Seen {
  bool has_lo = false, has_hi = false;
  Wide lo = 0, hi = 0;
};
Seen seen(const Range& r) {
  Seen s;
  if (!r.lo.infinite) {
    s.has_lo = true;
    s.lo = r.lo.value.millionths();
  }
  if (!r.hi.infinite) {
    s.has_hi = true;
    s.hi = r.hi.value.millionths();
  }
  return s;
}

Wide clamp_wide(Wide x, const Small& net, std::size_t p) {
  if (net.up(p) != kNone && x > net.up(p)) x = net.up(p);
  if (net.down(p) != kNone && x < -net.down(p)) x = -net.down(p);
  return x;
}

// The nearest values of the culprits (point 2i+1 the start of culprit i, 2i+2
// its end, 0 the origin; `observed` theirs), axis by axis, in room kept from one
// axis to the next.
class Nearest {
 public:
  explicit Nearest(std::span<const Region> observed)
      : observed_(observed), obs_(2 * observed.size() + 1), net_(obs_.size()) {
    out_.reserve(obs_.size() - 1);
  }
  // From the distances `d` among the points on `axis` (row-major) read with
  // non-strict bounds (the caller passes those of the grid copy): one value per
  // point but the origin, valid until the next axis.
  const std::vector<Wide>& on_axis(std::span<const Bound> d, int axis);

 private:
  std::span<const Region> observed_;
  std::vector<Seen> obs_;
  Small net_;
  std::vector<Wide> out_;
};

const std::vector<Wide>& Nearest::on_axis(std::span<const Bound> d, int axis) {
  const std::size_t k = observed_.size(), m = 2 * k + 1;
  std::vector<Seen>& obs = obs_;
  for (std::size_t i = 0; i < k; ++i) {
    obs[2 * i + 1] = seen(observed_[i].lower[axis]);
    obs[2 * i + 2] = seen(observed_[i].upper[axis]);
  }
  Small& net = net_;
  net.clear();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const Bound b = d[i * m + j];
      if (i != j && b.is_finite()) net.at(i, j) = b.value().millionths();
    }
  }

  // 1. Sizes, culprit by culprit: the lengths its observation allows are
  // [E.lo - S.hi, E.hi - S.lo]; the knowledge allows [-d(e,s), d(s,e)]. Where
  // they meet the size is kept, else the length is the knowledge's nearest end.
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t s = 2 * i + 1, e = 2 * i + 2;
    const Seen& S = obs[s];
    const Seen& E = obs[e];
    const bool has_lo = E.has_lo && S.has_hi, has_hi = E.has_hi && S.has_lo;
    const Wide lo = has_lo ? E.lo - S.hi : 0, hi = has_hi ? E.hi - S.lo : 0;
    const Wide kmax = net.get(s, e), kmin = net.get(e, s) == kNone ? kNone : -net.get(e, s);
    if (has_hi && kmin != kNone && hi < kmin) {
      net.add(s, e, kmin);  // longer than observed: the least length the knowledge allows
    } else if (has_lo && kmax != kNone && lo > kmax) {
      net.add(e, s, -kmax);  // shorter: the greatest
    } else {
      if (has_hi) net.add(s, e, hi);
      if (has_lo) net.add(e, s, -lo);
    }
  }

  // 2. The least largest shift delta. Proof of the formula: the shift bound adds
  // the edges 0 -> p of weight b_p + delta (x_p <= b_p + delta) and p -> 0 of
  // weight delta - a_p (x_p >= a_p - delta) to a closed consistent network. A
  // negative cycle is simple, so it passes through the origin once and uses at
  // most two new edges; the rest is a path of the old network, at least its
  // closed distance. So the network stays consistent exactly when
  //   b_p + delta + d(p,0) >= 0, delta - a_p + d(0,p) >= 0, and
  //   b_p + delta + d(p,q) + delta - a_q >= 0 for every p, q;
  // the least integer delta meeting them all is the maximum below (a half rounded up).
  Wide delta = 0;
  for (std::size_t p = 1; p < m; ++p) {
    if (obs[p].has_hi && net.down(p) != kNone) delta = std::max(delta, -net.down(p) - obs[p].hi);
    if (obs[p].has_lo && net.up(p) != kNone) delta = std::max(delta, obs[p].lo - net.up(p));
    for (std::size_t q = 1; q < m; ++q) {
      if (!obs[p].has_hi || !obs[q].has_lo || net.get(p, q) == kNone) continue;
      const Wide twice = obs[q].lo - obs[p].hi - net.get(p, q);
      if (twice > 0) delta = std::max(delta, (twice + 1) / 2);
    }
  }
  for (std::size_t p = 1; p < m; ++p) {
    if (obs[p].has_hi) net.add(0, p, obs[p].hi + delta);
    if (obs[p].has_lo) net.add(p, 0, delta - obs[p].lo);
  }

  // 3. Each point in turn: the value of its range nearest the middle of its
  // observation, which has the least shift the range allows (an unobserved
  // point: the middle of its range).
  std::vector<Wide>& out = out_;
  out.clear();
  for (std::size_t p = 1; p < m; ++p) {
    Wide target = 0;
    const Seen& o = obs[p];
    if (o.has_lo && o.has_hi) {
      target = o.lo + (o.hi - o.lo) / 2;
    } else if (o.has_lo || o.has_hi) {
      target = o.has_lo ? o.lo : o.hi;
    } else if (net.up(p) != kNone && net.down(p) != kNone) {
      target = -net.down(p) + (net.up(p) + net.down(p)) / 2;
    }
    const Wide v = clamp_wide(target, net, p);
    net.add(0, p, v);
    net.add(p, 0, -v);
    out.push_back(v);
  }
  return out;
}

}  // namespace

std::vector<Constraint> without_at(const Problem& problem, std::span<const ObjectId> remove) {
  std::vector<Constraint> out;
  out.reserve(problem.constraints.size());
  for (const Constraint& c : problem.constraints) {
    const AtConstraint* at = at_of(c);
    if (at && std::find(remove.begin(), remove.end(), at->object) != remove.end()) continue;
    out.push_back(c);
  }
  return out;
}

std::string_view to_string(Culprits::Outcome o) {
  switch (o) {
    case Culprits::Outcome::consistent:
      return "consistent";
    case Culprits::Outcome::recovered:
      return "recovered";
    case Culprits::Outcome::impossible:
      return "impossible";
  }
  return "unknown";
}

Culprits find_culprits(const Network& net, std::span<const Constraint> more,
                       const RecoverOptions& options) {
  return find_culprits(problem_of(net, more), options);
}

Recovery recommend_recovery(const Network& net, std::span<const Constraint> more,
                            const RecoverOptions& options) {
  return recommend_recovery(problem_of(net, more), options);
}

Culprits find_culprits(const Problem& problem, const RecoverOptions& options) {
  Prelude pre(problem, options);
  if (!pre.done) search(problem, options, pre);
  return std::move(pre.result);
}

std::string Culprits::candidate_count() const {
  if (outcome != Outcome::recovered) return "0";
  // Decimal digits, least significant first, times each group's count.
  __extension__ using Carry = unsigned __int128;  // a digit times a count, plus carry
  std::vector<int> digits{1};
  auto times = [&](std::size_t k) {
    Carry carry = 0;
    for (int& d : digits) {
      carry += static_cast<Carry>(d) * k;
      d = static_cast<int>(carry % 10);
      carry /= 10;
    }
    for (; carry > 0; carry /= 10) digits.push_back(static_cast<int>(carry % 10));
  };
  if (groups.empty()) {
    times(candidates.size());
  } else {
    for (const CulpritGroup& g : groups) times(g.candidates.size());
  }
  while (digits.size() > 1 && digits.back() == 0) digits.pop_back();
  std::string out;
  for (auto it = digits.rbegin(); it != digits.rend(); ++it) out += static_cast<char>('0' + *it);
  return out;
}

Culprits find_culprits_reference(const Problem& problem, const RecoverOptions& options) {
  Prelude pre(problem, options);
  if (pre.done) return std::move(pre.result);
  Culprits& result = pre.result;
  const std::size_t m = result.movable.size();
  for (std::size_t k = 1; k <= m && result.candidates.empty(); ++k) {
    // Every k-subset, as ascending index vectors, in lexicographic order.
    std::vector<std::size_t> pick(k);
    for (std::size_t i = 0; i < k; ++i) pick[i] = i;
    while (true) {
      std::vector<ObjectId> remove;
      for (std::size_t i : pick) remove.push_back(result.movable[i]);
      Network net = problem.network(options.grid);
      if (net.add_all(without_at(problem, remove))) {
        result.candidates.push_back(Candidate{remove, rigidity(net, options.rigidity)});
      }
      std::size_t i = k;
      while (i > 0 && pick[i - 1] == m - k + i - 1) --i;
      if (i == 0) break;
      ++pick[i - 1];
      for (std::size_t j = i; j < k; ++j) pick[j] = pick[j - 1] + 1;
    }
  }
  choose(result);
  return std::move(result);
}

namespace {
Recovery recover(const Problem& problem, const RecoverOptions& options, const AddResult* checked);
}  // namespace

Recovery recommend_recovery(const Problem& problem, const RecoverOptions& options) {
  return recover(problem, options, nullptr);
}

Recovery recommend_recovery(const Problem& problem, const AddResult& checked,
                            const RecoverOptions& options) {
  if (checked.ids().size() != problem.constraints.size()) {
    throw InvalidConstraint("the check given is of another problem (constraints checked: " +
                            std::to_string(checked.ids().size()) + "; in the problem: " +
                            std::to_string(problem.constraints.size()) + ")");
  }
  return recover(problem, options, checked ? nullptr : &checked);
}

namespace {

Recovery recover(const Problem& problem, const RecoverOptions& options, const AddResult* checked) {
  Prelude pre(problem, options, checked);
  if (!pre.done) search(problem, options, pre);
  Recovery out{std::move(pre.result), std::move(pre.net), {}, {}, options.place, Fixed()};
  if (out.search.outcome == Culprits::Outcome::impossible) return out;
  const std::span<const ObjectId> culprits = out.search.culprits();
  if (out.search.outcome == Culprits::Outcome::recovered) {
    // The base plus the `At`s of the movable objects that stay, in problem order.
    std::vector<std::size_t> keep;
    for (std::size_t j = 0; j < out.search.movable.size(); ++j) {
      if (std::find(culprits.begin(), culprits.end(), out.search.movable[j]) == culprits.end()) {
        keep.insert(keep.end(), pre.ats[j].begin(), pre.ats[j].end());
      }
    }
    std::sort(keep.begin(), keep.end());
    std::vector<Constraint> ats;
    ats.reserve(keep.size());
    for (std::size_t i : keep) ats.push_back(problem.constraints[i]);
    if (!out.repaired.add_all(std::move(ats))) {
      throw Error("internal error: the repaired network is inconsistent");
    }
  }
  out.place = options.place;
  const int dims = problem.dimensions;
  std::vector<Region> observed;
  for (ObjectId o : culprits) observed.push_back(observed_region(problem, o));
  if (options.place == Place::nearest && !culprits.empty()) {
    std::vector<AtConstraint> pins;
    for (ObjectId o : culprits) pins.push_back(AtConstraint{o, {}, {}});
    std::vector<int> beyond;  // axes whose nearest values leave the format's range
    // The origin and the culprits' points, and the grid copy's distances among them.
    std::vector<PointId> points;
    points.reserve(2 * culprits.size() + 1);
    points.push_back(PointId::at(0));
    for (ObjectId o : culprits) {
      points.push_back(endpoint(o, Side::start));
      points.push_back(endpoint(o, Side::end));
    }
    std::vector<Bound> d(points.size() * points.size());
    Nearest nearest(observed);
    for (int a = 0; a < dims; ++a) {
      if (!detail::grid_distances(out.repaired, a, points, d)) continue;  // centred, with a note
      const std::vector<Wide>& v = nearest.on_axis(d, a);
      // The pins are At constraints, held to the format's range of 1e9; a
      // nearest value past it (an observation near the limit) is not written:
      // that axis is centred, and a note says so.
      const Wide limit = kMaxMagnitude.millionths();
      if (std::any_of(v.begin(), v.end(), [&](Wide w) { return w > limit || w < -limit; })) {
        beyond.push_back(a);
        continue;
      }
      for (std::size_t i = 0; i < culprits.size(); ++i) {
        pins[i].start[a] =
            Range::point(Fixed::from_millionths(static_cast<std::int64_t>(v[2 * i])));
        pins[i].end[a] =
            Range::point(Fixed::from_millionths(static_cast<std::int64_t>(v[2 * i + 1])));
      }
    }
    std::optional<Solution> pinned = detail::solve_pinned(out.repaired, pins);
    if (!pinned) throw Error("internal error: the nearest placement is inconsistent");
    out.solution = std::move(*pinned);
    for (int a : beyond) {
      out.solution.notes.push_back(std::string(1, axis_name(a)) +
                                   " axis: the nearest placement lies beyond 1e9 in magnitude, "
                                   "outside the format's range; the culprits are centred there");
    }
  } else {
    out.solution = solve(out.repaired, Method::centered);
  }
  for (std::size_t i = 0; i < culprits.size(); ++i) {
    const ObjectId o = culprits[i];
    Move move{o,  {}, observed[i], out.solution.boxes[o.index()],
              {}, {}, true,        region(out.repaired, o)};
    for (const Constraint& c : problem.constraints) {
      const AtConstraint* at = at_of(c);
      if (!at || at->object != o) continue;
      for (int a = 0; a < dims; ++a) {
        move.from.start[a] = middle(at->start[a]);
        move.from.end[a] = middle(at->end[a]);
      }
      break;
    }
    for (int a = 0; a < dims; ++a) {
      move.shift.start[a] = offset(move.to.start[a], move.observed.lower[a]);
      move.shift.end[a] = offset(move.to.end[a], move.observed.upper[a]);
      move.displacement =
          std::max({move.displacement, abs(move.shift.start[a]), abs(move.shift.end[a])});
      // The lengths the observation allows: [E.lo - S.hi, E.hi - S.lo] (closures).
      const Range& S = move.observed.lower[a];
      const Range& E = move.observed.upper[a];
      const Fixed length = move.to.end[a] - move.to.start[a];
      if (!E.lo.infinite && !S.hi.infinite && length < E.lo.value - S.hi.value)
        move.size_kept = false;
      if (!E.hi.infinite && !S.lo.infinite && length > E.hi.value - S.lo.value)
        move.size_kept = false;
    }
    out.displacement = std::max(out.displacement, move.displacement);
    out.moves.push_back(move);
  }
  return out;
}

}  // namespace

std::string_view to_string(Place p) { return p == Place::nearest ? "nearest" : "centred"; }

Place parse_place(std::string_view text) {
  if (text == "nearest") return Place::nearest;
  if (text == "centred" || text == "centered") return Place::centred;
  throw Error("unknown placement '" + std::string(text) + "': expected nearest or centred");
}

}  // namespace araplus
