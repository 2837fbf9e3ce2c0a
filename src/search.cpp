// SPDX-License-Identifier: MIT
#include "araplus/search.h"

#include <algorithm>
#include <array>
#include <utility>

#include "araplus/edges.h"
#include "araplus/stn.h"

namespace araplus {

SearchStats& SearchStats::operator+=(const SearchStats& o) {
  nodes += o.nodes;
  backtracks += o.backtracks;
  pruned += o.pruned;
  forced += o.forced;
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

// The search over one problem: the convex constraints closed once in one Stn
// per axis, then one decision level per chosen disjunct.
class Engine {
 public:
  Engine(const Problem& p, const SearchOptions& options) : dims_(p.dimensions), options_(options) {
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
    const auto first = static_cast<std::uint32_t>(p.constraints.size());
    vars_.resize(p.disjunctions.size());
    for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
      const Disjunction& d = p.disjunctions[j];
      Var& v = vars_[j];
      for (std::size_t k = 0; k < d.disjuncts.size(); ++k) {
        const Constraint c = d.choose(k);
        check_constraint(c, dims_, p.names.size(), p.family);
        AxisEdges edges;
        translate(c, dims_, Fixed(), first + static_cast<std::uint32_t>(j), edges);
        v.edges.push_back(std::move(edges));
      }
      v.live.assign(d.disjuncts.size(), true);
      v.left = d.disjuncts.size();
    }
    for (int a = 0; a < dims_; ++a) {
      stn_[a].reserve(points);
      while (stn_[a].size() < points) stn_[a].add_point();
      consistent_ = consistent_ && static_cast<bool>(stn_[a].add_batch(base[a]));
    }
  }

  SearchResult run() {
    SearchResult r;
    if (consistent_ && (!options_.forward_checking || forward_check()) && descend()) {
      r.consistent = true;
      for (const Var& v : vars_) r.scenario.push_back(v.chosen);
    }
    r.stats = stats_;
    return r;
  }

 private:
  struct Var {
    std::vector<AxisEdges> edges;  // per disjunct, per axis
    std::vector<bool> live;        // not refuted yet
    std::size_t left = 0;          // live disjuncts
    bool assigned = false;
    std::size_t chosen = 0;
  };
  // A change to undo on backtracking: a disjunct dropped, or a variable assigned.
  struct Undo {
    std::size_t var;
    std::size_t disjunct;  // kAssigned: the variable was assigned
  };
  static constexpr std::size_t kAssigned = static_cast<std::size_t>(-1);

  bool refuted(const AxisEdges& edges) const {
    for (int a = 0; a < dims_; ++a) {
      for (const Edge& e : edges[a]) {
        if (refutes(stn_[a], e)) return true;
      }
    }
    return false;
  }

  // Adds disjunct k of var j, edge by edge, each first tested against the
  // matrix (so that no addition fails, and none runs Bellman-Ford for its
  // cycle). False when the network refutes it; the caller's level undoes the
  // edges added so far.
  bool assign(std::size_t j, std::size_t k) {
    Var& v = vars_[j];
    v.assigned = true;
    v.chosen = k;
    undo_.push_back({j, kAssigned});
    for (int a = 0; a < dims_; ++a) {
      for (const Edge& e : v.edges[k][a]) {
        if (refutes(stn_[a], e)) return false;
        [[maybe_unused]] const Status s = stn_[a].add(std::span<const Edge>(&e, 1));
      }
    }
    return true;
  }

  // Drops every disjunct the network refutes; commits a constraint left with
  // one; until nothing changes. False when a constraint has none left.
  bool forward_check() {
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t j = 0; j < vars_.size(); ++j) {
        Var& v = vars_[j];
        if (v.assigned) continue;
        for (std::size_t k = 0; k < v.live.size(); ++k) {
          if (!v.live[k] || !refuted(v.edges[k])) continue;
          v.live[k] = false;
          --v.left;
          ++stats_.pruned;
          undo_.push_back({j, k});
        }
        if (v.left == 0) return false;
        if (v.left == 1) {
          const std::size_t k = static_cast<std::size_t>(
              std::find(v.live.begin(), v.live.end(), true) - v.live.begin());
          ++stats_.forced;
          if (!assign(j, k)) return false;
          changed = true;
        }
      }
    }
    return true;
  }

  // The unassigned constraint with the fewest live disjuncts (the first of
  // them), or none.
  std::size_t choose() const {
    std::size_t best = vars_.size();
    for (std::size_t j = 0; j < vars_.size(); ++j) {
      if (vars_[j].assigned) continue;
      if (best == vars_.size() || vars_[j].left < vars_[best].left) best = j;
      if (vars_[best].left <= 1) break;
    }
    return best;
  }

  void push() {
    for (int a = 0; a < dims_; ++a) stn_[a].push_level();
  }
  void pop(std::size_t undo_mark) {
    for (int a = 0; a < dims_; ++a) stn_[a].pop_level();
    while (undo_.size() > undo_mark) {
      const Undo u = undo_.back();
      undo_.pop_back();
      Var& v = vars_[u.var];
      if (u.disjunct == kAssigned) {
        v.assigned = false;
      } else {
        v.live[u.disjunct] = true;
        ++v.left;
      }
    }
  }

  bool descend() {
    const std::size_t j = choose();
    if (j == vars_.size()) return true;
    for (std::size_t k = 0; k < vars_[j].live.size(); ++k) {
      if (!vars_[j].live[k]) continue;
      ++stats_.nodes;
      const std::size_t mark = undo_.size();
      push();
      if (assign(j, k) && (!options_.forward_checking || forward_check()) && descend()) {
        return true;
      }
      pop(mark);
      ++stats_.backtracks;
    }
    return false;
  }

  int dims_;
  SearchOptions options_;
  std::array<Stn, kMaxDimensions> stn_;
  std::vector<Var> vars_;
  std::vector<Undo> undo_;
  bool consistent_ = true;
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
