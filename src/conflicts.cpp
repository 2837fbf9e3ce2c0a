// SPDX-License-Identifier: MIT
#include "araplus/conflicts.h"

#include <algorithm>
#include <array>
#include <optional>
#include <variant>

#include "araplus/edges.h"
#include "araplus/scene.h"

namespace araplus {
namespace {

using Edges = std::array<std::vector<Edge>, kMaxDimensions>;

// The edges of the constraints with `keep[tag]`, and every interval's positive
// length, per axis.
Edges edges_of(const Problem& p, const Edges& all, const std::vector<char>& keep) {
  Edges out;
  for (int a = 0; a < p.dimensions; ++a) {
    for (const Edge& e : all[a]) {
      if (e.tag == kInternal || keep[e.tag]) out[a].push_back(e);
    }
  }
  return out;
}

// --- The least relaxation: a minimum-cost circulation ----------------------------
//
// The least `sum r_e` (r_e >= 0) such that `x_to - x_from <= w_e + r_e` for every
// user edge and `<= w_e` for the internal ones has a solution is a linear program;
// its dual is: maximise `-sum w_e f_e` over circulations f with `0 <= f_e <= 1`
// on user edges, unbounded on internal ones. So the amount is minus the least
// cost of such a circulation (0 when there is no negative cycle). Cycle
// cancelling finds it: while the residual graph has a negative cycle, push its
// bottleneck round it; with no negative residual cycle the circulation is
// optimal. Weights are PathWeight (sum, strict edges), an ordered group, so the
// strict edges of the optimal cycles are counted too. A residual cycle never has
// unbounded capacity: the internal edges (x+ -> x- only) form no cycle.

struct Arc {
  std::size_t from, to;
  std::int64_t cap;  // residual capacity
  Wide cost;         // PathWeight, packed
};
constexpr std::int64_t kUnbounded = std::int64_t{1} << 40;

// The least cost of a circulation over `edges` (PathWeight, packed).
Wide least_circulation(std::span<const Edge> edges, std::size_t points) {
  std::vector<Arc> arcs;
  for (const Edge& e : edges) {
    if (e.bound.is_infinite()) continue;
    const Wide c = PathWeight::of(e.bound).packed();
    const std::int64_t cap = e.tag == kInternal ? kUnbounded : 1;
    arcs.push_back(Arc{e.from.index(), e.to.index(), cap, c});
    arcs.push_back(Arc{e.to.index(), e.from.index(), 0, -c});
  }
  Wide total = 0;
  std::vector<Wide> dist(points);
  std::vector<std::ptrdiff_t> pred(points);
  for (int round = 0; round < 100000; ++round) {
    std::fill(dist.begin(), dist.end(), Wide(0));
    std::fill(pred.begin(), pred.end(), -1);
    std::ptrdiff_t last = -1;
    for (std::size_t pass = 0; pass < points; ++pass) {
      last = -1;
      for (std::size_t i = 0; i < arcs.size(); ++i) {
        const Arc& a = arcs[i];
        if (a.cap > 0 && dist[a.from] + a.cost < dist[a.to]) {
          dist[a.to] = dist[a.from] + a.cost;
          pred[a.to] = static_cast<std::ptrdiff_t>(i);
          last = static_cast<std::ptrdiff_t>(a.to);
        }
      }
      if (last < 0) return total;
    }
    // A node relaxed in the last pass leads back into a negative cycle.
    std::size_t v = static_cast<std::size_t>(last);
    for (std::size_t i = 0; i < points; ++i) v = arcs[pred[v]].from;
    std::vector<std::size_t> cycle;
    std::size_t u = v;
    do {
      cycle.push_back(static_cast<std::size_t>(pred[u]));
      u = arcs[pred[u]].from;
    } while (u != v);
    std::int64_t push = kUnbounded;
    for (std::size_t i : cycle) push = std::min(push, arcs[i].cap);
    for (std::size_t i : cycle) {
      arcs[i].cap -= push;
      arcs[i ^ 1].cap += push;
      total += arcs[i].cost * push;
    }
  }
  throw Error("internal error: the least relaxation did not converge");
}

// The least weight of a path from `s` to `t` over `edges` without edge `skip`,
// or nothing when there is none or a negative cycle remains.
std::optional<PathWeight> shortest(std::span<const Edge> edges, std::size_t skip,
                                   std::size_t points, PointId s, PointId t) {
  std::vector<std::optional<PathWeight>> dist(points);
  dist[s.index()] = PathWeight();
  for (std::size_t pass = 0; pass <= points; ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const Edge& e = edges[i];
      if (i == skip || e.bound.is_infinite() || !dist[e.from.index()]) continue;
      const PathWeight via = *dist[e.from.index()] + PathWeight::of(e.bound);
      if (!dist[e.to.index()] || via < *dist[e.to.index()]) {
        dist[e.to.index()] = via;
        changed = true;
      }
    }
    if (!changed) return dist[t.index()];
  }
  return std::nullopt;  // a negative cycle without `skip`
}

// --- Words ---------------------------------------------------------------------------

std::string point_name(const Problem& p, int axis, PointId x) {
  const std::uint32_t i = x.index() - 1;
  return p.names[i / 2] + "." + p.axis_names[axis] + (i % 2 == 0 ? "-" : "+");
}

int kind_rank(const Constraint& c) {
  if (std::holds_alternative<AtConstraint>(c.what)) return 0;
  if (std::holds_alternative<SizeConstraint>(c.what)) return 1;
  return 2;
}

std::string who(const Problem& p, std::size_t i) {
  const Constraint& c = p.constraints[i];
  if (std::holds_alternative<SizeConstraint>(c.what)) return "its Size";
  if (c.source) return "line " + std::to_string(c.source->line);
  return "constraint " + std::to_string(i + 1);
}

// The value an At fixes a point to, when its range there is one value.
std::optional<Fixed> observed_value(const Problem& p, std::size_t i, int axis, PointId x) {
  const auto* at = std::get_if<AtConstraint>(&p.constraints[i].what);
  if (!at) return std::nullopt;
  const Range& r = (x.index() - 1) % 2 == 0 ? at->start[axis] : at->end[axis];
  if (r.lo.infinite || r.hi.infinite || r.lo.value != r.hi.value) return std::nullopt;
  return r.lo.value;
}

std::string words(const Problem& p, int axis, const ConflictBound& b, bool strict) {
  const std::string by = (strict ? "more than " : "") + b.shortfall.to_string() + " ";
  const Fixed w = b.bound.value(), d = b.implied.value();
  const bool ws = b.bound.strict(), ds = b.implied.strict();
  const bool observation = std::holds_alternative<AtConstraint>(p.constraints[b.constraint].what);
  const std::string source = observation ? "its observation" : who(p, b.constraint);
  if (b.from.index() == 0) {  // x_q <= w; the rest: x_q >= -d
    const auto v = observed_value(p, b.constraint, axis, b.to);
    const std::string seen =
        v ? "it is observed at " + v->to_string()
          : source + " allows " + (ws ? "less than " : "at most ") + w.to_string();
    return point_name(p, axis, b.to) + " must be " + (ds ? "more than " : "at least ") +
           (-d).to_string() + "; " + seen + ": " + by + "short";
  }
  if (b.to.index() == 0) {  // x_p >= -w; the rest: x_p <= d
    const auto v = observed_value(p, b.constraint, axis, b.from);
    const std::string seen =
        v ? "it is observed at " + v->to_string()
          : source + " needs " + (ws ? "more than " : "at least ") + (-w).to_string();
    return point_name(p, axis, b.from) + " must be " + (ds ? "less than " : "at most ") +
           d.to_string() + "; " + seen + ": " + by + "over";
  }
  const std::uint32_t ti = b.to.index() - 1, fi = b.from.index() - 1;
  const bool length = ti / 2 == fi / 2;  // the two ends of one object
  const std::string lengths = p.names[ti / 2] + "'s length on " + p.axis_names[axis];
  // An upper bound on `x_to - x_from` (a length from its start to its end, or a
  // non-negative bound), else a lower bound on `x_from - x_to`.
  if (length ? ti % 2 == 1 : w >= Fixed()) {
    const std::string what =
        length ? lengths : point_name(p, axis, b.to) + " - " + point_name(p, axis, b.from);
    return what + " must be " + (ds ? "more than " : "at least ") + (-d).to_string() + "; " +
           source + " allows " + (ws ? "less than " : "at most ") + w.to_string() + ": " + by +
           "short";
  }
  const std::string what =
      length ? lengths : point_name(p, axis, b.from) + " - " + point_name(p, axis, b.to);
  return what + " must be " + (ds ? "less than " : "at most ") + d.to_string() + "; " + source +
         " needs " + (ws ? "more than " : "at least ") + (-w).to_string() + ": " + by + "over";
}

// The amount of the conflict `tags` (constraint indices) and the bound to blame.
ConflictAmount measure(const Problem& p, const Edges& all, std::vector<std::uint32_t> tags,
                       int axis) {
  ConflictAmount out;
  for (std::uint32_t t : tags) out.constraints.push_back(t);
  std::sort(out.constraints.begin(), out.constraints.end());
  out.axis = axis;
  std::vector<char> keep(p.constraints.size(), 0);
  for (std::uint32_t t : tags) keep[t] = 1;
  const Edges mine = edges_of(p, all, keep);
  const std::size_t points = point_count(p.names.size());
  Wide sum = 0;
  for (int a = 0; a < p.dimensions; ++a) {
    const PathWeight cost = PathWeight::from_packed(least_circulation(mine[a], points));
    sum += -cost.sum();
    if (cost.strict() > 0) out.strict = true;
  }
  out.amount = Fixed::from_millionths(static_cast<std::int64_t>(sum));

  std::optional<ConflictBound> best;
  std::optional<Wide> best_total;
  auto better = [&](const ConflictBound& b, Wide total) {
    if (!best) return true;
    if (b.shortfall != best->shortfall) return b.shortfall < best->shortfall;
    const int rb = kind_rank(p.constraints[b.constraint]),
              rw = kind_rank(p.constraints[best->constraint]);
    if (rb != rw) return rb < rw;
    if (b.constraint != best->constraint) return b.constraint < best->constraint;
    return total > *best_total;
  };
  const std::vector<Edge>& es = mine[axis];
  for (std::size_t i = 0; i < es.size(); ++i) {
    const Edge& e = es[i];
    if (e.tag == kInternal || e.bound.is_infinite()) continue;
    const auto d = shortest(es, i, points, e.to, e.from);
    if (!d) continue;
    const PathWeight cycle = PathWeight::of(e.bound) + *d;
    if (!(cycle < PathWeight())) continue;  // not on a negative cycle
    ConflictBound b{e.tag,
                    e.from,
                    e.to,
                    e.bound,
                    Bound::from_raw(d->raw()),
                    Fixed::from_millionths(static_cast<std::int64_t>(-cycle.sum()))};
    if (better(b, cycle.packed())) {
      best = b;
      best_total = cycle.packed();
    }
  }
  if (best) {
    out.blamed = *best;
    const PathWeight cycle = PathWeight::of(best->bound) + PathWeight::of(best->implied);
    out.words = words(p, axis, *best, cycle.strict() > 0);
  }
  return out;
}

}  // namespace

std::vector<ConflictAmount> find_conflicts(const Problem& problem, const ConflictOptions& options) {
  const SparseScene scene(problem, options.grid);  // checks every constraint
  const AddResult& first = scene.result();
  if (first) return {};
  const int dims = problem.dimensions;
  const std::size_t points = point_count(problem.names.size());
  Edges all;
  for (int a = 0; a < dims; ++a) {
    for (std::size_t k = 0; k < problem.names.size(); ++k) {
      all[a].push_back(positive_length(problem.id(k), options.grid));
    }
  }
  for (std::size_t i = 0; i < problem.constraints.size(); ++i) {
    translate(problem.constraints[i], dims, options.grid, static_cast<std::uint32_t>(i),
              std::span(all.data(), static_cast<std::size_t>(dims)));
  }
  std::vector<ConflictAmount> out;
  std::vector<char> keep(problem.constraints.size(), 1);
  std::vector<std::uint32_t> tags;
  for (ConstraintId id : first.conflict()) tags.push_back(id.value());
  int axis = first.conflict_axis();
  while (true) {
    for (std::uint32_t t : tags) keep[t] = 0;
    out.push_back(measure(problem, all, std::move(tags), axis));
    if (options.limit != 0 && out.size() >= options.limit) break;
    // The next one among the constraints left.
    const Edges rest = edges_of(problem, all, keep);
    tags.clear();
    for (int a = 0; a < dims && tags.empty(); ++a) {
      tags = negative_cycle(rest[a], points);
      if (tags.empty()) continue;
      axis = a;
      tags = irreducible(std::move(tags), std::span(rest.data(), static_cast<std::size_t>(dims)),
                         points, axis);
    }
    if (tags.empty()) break;
  }
  return out;
}

}  // namespace araplus
