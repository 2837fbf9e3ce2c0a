// SPDX-License-Identifier: MIT
#include "araplus/recover.h"

#include <algorithm>
#include <array>
#include <variant>

#include "araplus/anchored.h"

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

  Prelude(const Problem& p, const RecoverOptions& o) : net(p.network(o.grid)) {
    // First, as given; this also rejects a malformed constraint before anything else.
    Network full = net;
    const AddResult whole = full.add_all(p.constraints);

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
      net = std::move(full);
      done = true;
      return;
    }
    result.conflict = positions(whole);
    result.conflict_axis = whole.conflict_axis();

    std::vector<std::size_t> kept;  // problem index of each base constraint
    std::vector<Constraint> cs;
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

void choose(Culprits& c) {
  c.chosen = 0;
  for (std::size_t i = 1; i < c.candidates.size(); ++i) {
    if (c.candidates[i].rigidity < c.candidates[c.chosen].rigidity) c.chosen = i;
  }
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
  Search(const Problem& p, const RecoverOptions& o, Prelude& pre)
      : options_(o), pre_(pre), m_(pre.result.movable.size()), net_(pre.net) {
    edges_.resize(m_);
    for (std::size_t j = 0; j < m_; ++j) {
      for (std::size_t i : pre.ats[j]) {
        const auto metric = pre.net.metric(p.constraints[i]);
        for (int a = 0; a < pre.net.dimensions(); ++a) {
          for (const Edge& e : metric[a]) edges_[j].push_back(AxisEdge{a, e});
        }
      }
    }
    state_.assign(m_, kUndecided);
    used_.assign(m_, 0);
  }

  // Every culprit set of the least size, in name order.
  void run() {
    for (std::size_t k = 1; k <= m_ && pre_.result.candidates.empty(); ++k) {
      if (feasible(0, k)) visit(0, k);
    }
  }

 private:
  enum : char { kUndecided, kKept, kDropped };
  struct AxisEdge {
    int axis;
    Edge edge;
  };

  // Precondition: `feasible(i, budget)`. Leaves `net_` as it found it.
  void visit(std::size_t i, std::size_t budget) {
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
      if (state_[j] == kDropped) c.remove.push_back(pre_.result.movable[j]);
    }
    c.rigidity = net.rigidity(options_.rigidity);
    pre_.result.candidates.push_back(std::move(c));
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
  Prelude& pre_;
  std::size_t m_;
  std::vector<std::vector<AxisEdge>> edges_;           // per candidate: its `At` edges
  std::vector<std::vector<std::uint32_t>> conflicts_;  // candidate indices, sorted
  std::vector<char> state_;                            // per candidate; i.. are undecided at node i
  std::vector<char> used_;
  Node net_;  // the base plus the candidates kept at the current node
};

// Fills the middle of a range into `out`: see Move::from.
Fixed middle(const Range& r) {
  if (r.lo.infinite && r.hi.infinite) return Fixed();
  if (r.lo.infinite) return r.hi.value;
  if (r.hi.infinite) return r.lo.value;
  // Halved in millionths, rounded toward the lower end.
  return r.lo.value + Fixed::from_millionths((r.hi.value - r.lo.value).millionths() / 2);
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
  if (pre.done) return std::move(pre.result);
  Search(problem, options, pre).run();
  choose(pre.result);
  return std::move(pre.result);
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

Recovery recommend_recovery(const Problem& problem, const RecoverOptions& options) {
  Prelude pre(problem, options);
  if (!pre.done) {
    Search(problem, options, pre).run();
    choose(pre.result);
  }
  Recovery out{std::move(pre.result), std::move(pre.net), {}, {}};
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
  out.solution = solve(out.repaired, Method::centered);
  for (ObjectId o : culprits) {
    Move move{o, {}, out.solution.boxes[o.index()], region(out.repaired, o)};
    for (const Constraint& c : problem.constraints) {
      const AtConstraint* at = at_of(c);
      if (!at || at->object != o) continue;
      for (int a = 0; a < problem.dimensions; ++a) {
        move.from.start[a] = middle(at->start[a]);
        move.from.end[a] = middle(at->end[a]);
      }
      break;
    }
    out.moves.push_back(move);
  }
  return out;
}

}  // namespace araplus
