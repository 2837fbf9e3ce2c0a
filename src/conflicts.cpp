// SPDX-License-Identifier: MIT
#include "araplus/conflicts.h"

#include <algorithm>
#include <array>
#include <functional>
#include <optional>
#include <queue>
#include <variant>

#include "araplus/edges.h"
#include "araplus/network.h"
#include "araplus/potentials.h"

namespace araplus {
namespace {

using Edges = std::array<std::vector<Edge>, kMaxDimensions>;
constexpr std::uint32_t kNone = 0xffffffffu;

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

// The finite edges of one axis of a conflict, renumbered onto the points its
// constraints touch; an interval's positive length comes along where both its
// ends are touched (elsewhere it closes no cycle). Every search below costs what
// the conflict has, not what the scene has.
struct Compact {
  std::vector<Edge> edges;
  std::size_t points = 0;
  std::vector<PointId> original;  // each point's id in the scene
};

Compact compact(std::span<const Edge> edges, std::size_t points) {
  Compact out;
  std::vector<std::uint32_t> slot(points, kNone);
  auto at = [&](PointId p) {
    std::uint32_t& s = slot[p.index()];
    if (s == kNone) {
      s = static_cast<std::uint32_t>(out.points++);
      out.original.push_back(p);
    }
    return PointId::at(s);
  };
  for (const Edge& e : edges) {
    if (e.tag == kInternal || e.bound.is_infinite()) continue;
    out.edges.push_back(Edge{at(e.from), at(e.to), e.bound, e.tag});
  }
  for (const Edge& e : edges) {
    if (e.tag != kInternal || e.bound.is_infinite()) continue;
    if (slot[e.from.index()] == kNone || slot[e.to.index()] == kNone) continue;
    out.edges.push_back(Edge{at(e.from), at(e.to), e.bound, e.tag});
  }
  return out;
}

struct Arc {
  std::uint32_t from, to;
  std::int64_t cap;  // residual capacity
  Wide cost;         // PathWeight, packed
};
constexpr std::int64_t kUnbounded = std::int64_t{1} << 40;

// The least circulation over `c`: its cost (PathWeight, packed) and, when its
// flow splits into exactly one negative cycle (and cycles of weight zero), that
// cycle's edges (indices into `c.edges`).
struct Circulation {
  Wide cost = 0;
  int negative_cycles = 0;  // in one decomposition of the flow; 2 means two or more
  std::vector<std::uint32_t> cycle;
};

// The flow of `arcs` (forward arc 2i of edge i) split into cycles, greedily.
void decompose(std::vector<Arc> arcs, std::size_t points, std::int64_t unbounded,
               Circulation& out) {
  std::vector<std::int64_t> flow(arcs.size() / 2);
  for (std::size_t i = 0; i < flow.size(); ++i) {
    const std::int64_t cap = arcs[2 * i + 1].cap;  // the reverse arc's residual: the flow
    flow[i] = cap;
  }
  std::vector<std::vector<std::uint32_t>> out_of(points);
  for (std::uint32_t i = 0; i < flow.size(); ++i) {
    if (flow[i] > 0) out_of[arcs[2 * i].from].push_back(i);
  }
  std::vector<std::uint32_t> at(points, 0xffffffffu), path;
  for (std::uint32_t s = 0; s < points && out.negative_cycles < 2; ++s) {
    for (;;) {
      // Walk positive flow from s until a point repeats; take that cycle off.
      path.clear();
      std::uint32_t x = s;
      auto next = [&](std::uint32_t y) -> std::int64_t {
        auto& list = out_of[y];
        while (!list.empty() && flow[list.back()] == 0) list.pop_back();
        return list.empty() ? -1 : static_cast<std::int64_t>(list.back());
      };
      if (next(x) < 0) break;
      while (at[x] == 0xffffffffu) {
        at[x] = static_cast<std::uint32_t>(path.size());
        const auto k = static_cast<std::uint32_t>(next(x));
        path.push_back(k);
        x = arcs[2 * k].to;
      }
      const std::vector<std::uint32_t> cycle(path.begin() + at[x], path.end());
      for (const std::uint32_t k : path) at[arcs[2 * k].from] = 0xffffffffu;
      std::int64_t push = unbounded;
      Wide weight = 0;
      for (const std::uint32_t k : cycle) {
        push = std::min(push, flow[k]);
        weight += arcs[2 * k].cost;
      }
      for (const std::uint32_t k : cycle) flow[k] -= push;
      if (weight < 0 && ++out.negative_cycles == 1) out.cycle = cycle;
      if (out.negative_cycles >= 2) return;
    }
  }
}

Circulation least_circulation(const Compact& c) {
  std::vector<Arc> arcs;
  for (const Edge& e : c.edges) {
    const Wide w = PathWeight::of(e.bound).packed();
    const std::int64_t cap = e.tag == kInternal ? kUnbounded : 1;
    arcs.push_back(Arc{e.from.index(), e.to.index(), cap, w});
    arcs.push_back(Arc{e.to.index(), e.from.index(), 0, -w});
  }
  Wide total = 0;
  std::vector<detail::Digraph::Arc> residual;
  std::vector<std::uint32_t> which, cycle;
  std::vector<Wide> h;
  for (int round = 0; round < 100000; ++round) {
    residual.clear();
    which.clear();
    for (std::uint32_t i = 0; i < arcs.size(); ++i) {
      if (arcs[i].cap <= 0) continue;
      residual.push_back({arcs[i].from, arcs[i].to, arcs[i].cost});
      which.push_back(i);
    }
    const detail::Digraph g(residual, c.points);
    if (detail::potentials(g, h, &cycle)) {
      Circulation out{total, 0, {}};
      decompose(std::move(arcs), c.points, kUnbounded, out);
      return out;
    }
    std::int64_t push = kUnbounded;
    for (std::uint32_t k : cycle) push = std::min(push, arcs[which[k]].cap);
    for (std::uint32_t k : cycle) {
      Arc& arc = arcs[which[k]];
      arc.cap -= push;
      arcs[which[k] ^ 1].cap += push;
      total += arc.cost * push;
    }
  }
  throw Error("internal error: the least relaxation did not converge");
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
  std::array<Compact, kMaxDimensions> axes;
  for (int a = 0; a < p.dimensions; ++a) axes[a] = compact(mine[a], points);
  Wide sum = 0;
  std::array<Wide, kMaxDimensions> least{};
  Circulation flowing;  // on the conflict's axis
  for (int a = 0; a < p.dimensions; ++a) {
    Circulation circ = least_circulation(axes[a]);
    least[a] = circ.cost;
    if (a == axis) flowing = std::move(circ);
    const PathWeight cost = PathWeight::from_packed(least[a]);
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
  const Compact& es = axes[axis];
  auto consider = [&](std::size_t i, const std::optional<PathWeight>& d) {
    const Edge& e = es.edges[i];
    if (!d) return;
    const PathWeight cycle = PathWeight::of(e.bound) + *d;
    if (!(cycle < PathWeight())) return;  // not on a negative cycle
    ConflictBound b{e.tag,
                    es.original[e.from.index()],
                    es.original[e.to.index()],
                    e.bound,
                    Bound::from_raw(d->raw()),
                    Fixed::from_millionths(static_cast<std::int64_t>(-cycle.sum()))};
    if (better(b, cycle.packed())) {
      best = b;
      best_total = cycle.packed();
    }
  };
  // The user bounds in the order `better` prefers them at equal shortfall (no
  // bound falls short by less than the conflict's least relaxation on its axis:
  // the first that equals it, once its constraint is done, is the answer).
  std::vector<std::uint32_t> bounds;
  for (std::uint32_t i = 0; i < es.edges.size(); ++i) {
    if (es.edges[i].tag != kInternal) bounds.push_back(i);
  }
  std::stable_sort(bounds.begin(), bounds.end(), [&](std::uint32_t x, std::uint32_t y) {
    const std::uint32_t tx = es.edges[x].tag, ty = es.edges[y].tag;
    const int rx = kind_rank(p.constraints[tx]), ry = kind_rank(p.constraints[ty]);
    return rx != ry ? rx < ry : tx < ty;
  });
  // A bound alone can absorb the conflict only if every negative cycle passes
  // through it: then the least circulation is one cycle through it, and the
  // bound falls short by exactly the least relaxation. So the candidates are
  // the bounds of the one negative cycle of the least circulation (none when it
  // has two), and the first that absorbs it, in that order, is the answer.
  std::vector<char> on_cycle(es.edges.size(), 0);
  if (flowing.negative_cycles == 1) {
    for (const std::uint32_t i : flowing.cycle) on_cycle[i] = 1;
  }
  detail::IncrementalPotentials potentials(es.edges, es.points);
  detail::AllBut all_but(potentials, es.edges.size());
  Wide d = 0;
  for (std::size_t first = 0; first < bounds.size() && !best;) {
    std::size_t last = first;
    while (last < bounds.size() && es.edges[bounds[last]].tag == es.edges[bounds[first]].tag) {
      ++last;
    }
    for (std::size_t j = first; j < last; ++j) {
      const std::uint32_t i = bounds[j];
      const Edge& e = es.edges[i];
      if (!on_cycle[i]) continue;
      if (all_but.make(std::span(&i, 1)) && potentials.distance(e.to.index(), e.from.index(), d)) {
        consider(i, PathWeight::from_packed(d));
      }
    }
    first = last;
  }
  // Where no bound alone can (each cycle has a parallel one), the first
  // constraint in that order, each of its bounds against the rest without the
  // whole constraint, which irreducibility makes consistent.
  for (std::size_t first = 0; first < bounds.size() && !best;) {
    std::size_t last = first;
    while (last < bounds.size() && es.edges[bounds[last]].tag == es.edges[bounds[first]].tag) {
      ++last;
    }
    const std::span<const std::uint32_t> mine(bounds.data() + first, last - first);
    if (all_but.make(mine)) {
      for (const std::uint32_t i : mine) {
        const Edge& e = es.edges[i];
        if (potentials.distance(e.to.index(), e.from.index(), d)) {
          consider(i, PathWeight::from_packed(d));
        }
      }
    }
    first = last;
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
  Network net = problem.network(options.grid);
  const AddResult first = net.add_all(problem.constraints);  // checks every constraint
  if (first) return {};
  std::vector<std::size_t> tags;
  for (ConstraintId id : first.conflict()) tags.push_back(id.value());
  return find_conflicts(problem, tags, first.conflict_axis(), options);
}

std::vector<ConflictAmount> find_conflicts(const Problem& problem,
                                           std::span<const std::size_t> first, int first_axis,
                                           const ConflictOptions& options) {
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
  for (std::size_t i : first) tags.push_back(static_cast<std::uint32_t>(i));
  int axis = first_axis;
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
