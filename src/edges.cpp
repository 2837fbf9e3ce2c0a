// SPDX-License-Identifier: MIT
#include "araplus/edges.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace araplus {

const char* const kExactRangeMessage =
    "the bounds of the network sum past the exact range (2^60 millionths)";

ExactRangeError::ExactRangeError(std::uint32_t tag) : RangeError(kExactRangeMessage), tag_(tag) {}

void MagnitudeGuard::count(const Edge& e, std::vector<Change>& trail) {
  if (e.bound.is_infinite()) return;
  const std::uint64_t pair = (std::uint64_t{e.from.index()} << 32) | e.to.index();
  auto [it, fresh] = tightest_.try_emplace(pair, kRawInf);
  const std::int64_t old = it->second;
  if (e.bound.raw() >= old) return;
  const std::uint64_t total = total_ - magnitude(Bound::from_raw(old)) + magnitude(e.bound);
  if (total > kMaxMagnitudeSum) {
    if (fresh) tightest_.erase(it);
    throw ExactRangeError(e.tag);
  }
  it->second = e.bound.raw();
  total_ = total;
  trail.push_back(Change{pair, old});
}

void MagnitudeGuard::revert(const Change& c) {
  auto it = tightest_.find(c.pair);
  total_ = total_ - magnitude(Bound::from_raw(it->second)) + magnitude(Bound::from_raw(c.old));
  if (c.old == kRawInf) {
    tightest_.erase(it);
  } else {
    it->second = c.old;
  }
}

std::vector<std::uint32_t> negative_cycle(std::span<const Edge> edges, std::size_t points) {
  // A walk of Bellman-Ford can grow far beyond `points` edges around a negative
  // cycle, past PathWeight's packing, so sums and counts are kept apart here.
  struct Weight {
    Wide sum = 0;
    std::int64_t strict = 0;
    bool operator<(const Weight& o) const {
      return sum < o.sum || (sum == o.sum && strict > o.strict);
    }
  };
  std::vector<Weight> dist(points);  // a virtual source at distance 0 from every point
  std::vector<std::int64_t> parent(points, -1);
  std::size_t last = points;
  for (std::size_t round = 0; round <= points; ++round) {
    last = points;
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const Edge& e = edges[k];
      if (e.bound.is_infinite()) continue;
      const Weight& from = dist[e.from.index()];
      Weight cand{from.sum + e.bound.value().millionths(),
                  from.strict + (e.bound.strict() ? 1 : 0)};
      if (cand < dist[e.to.index()]) {
        dist[e.to.index()] = cand;
        parent[e.to.index()] = static_cast<std::int64_t>(k);
        last = e.to.index();
      }
    }
    if (last == points) return {};  // converged: no negative cycle
  }
  // `last` was relaxed in round points + 1; walking back `points` parents lands on the cycle.
  std::size_t x = last;
  for (std::size_t k = 0; k < points; ++k) x = edges[parent[x]].from.index();
  std::vector<std::uint32_t> tags;
  std::size_t y = x;
  do {
    const Edge& e = edges[parent[y]];
    if (e.tag != kInternal) tags.push_back(e.tag);
    y = e.from.index();
  } while (y != x);
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                       std::span<const std::vector<Edge>> axes, std::size_t points,
                                       int& axis) {
  std::vector<Edge> edges;  // reused by every trial
  auto cycle_among = [&](const std::vector<std::uint32_t>& tags) {
    for (std::size_t b = 0; b < axes.size(); ++b) {
      edges.clear();
      for (const Edge& e : axes[b]) {
        if (e.tag == kInternal || std::binary_search(tags.begin(), tags.end(), e.tag)) {
          edges.push_back(e);
        }
      }
      std::vector<std::uint32_t> cycle = negative_cycle(edges, points);
      if (!cycle.empty()) {
        axis = static_cast<int>(b);
        return cycle;
      }
    }
    return std::vector<std::uint32_t>{};
  };
  // A tag whose removal leaves the rest consistent is needed, and stays needed
  // in every inconsistent subset; any other one goes.
  std::vector<std::uint32_t> needed;
  for (;;) {
    auto next = std::find_if(conflict.begin(), conflict.end(), [&](std::uint32_t t) {
      return std::find(needed.begin(), needed.end(), t) == needed.end();
    });
    if (next == conflict.end()) return conflict;
    std::vector<std::uint32_t> trial = conflict;
    trial.erase(trial.begin() + (next - conflict.begin()));
    std::vector<std::uint32_t> smaller = cycle_among(trial);
    if (smaller.empty()) {
      needed.push_back(*next);
    } else {
      conflict = std::move(smaller);
    }
  }
}

namespace {

void check_range(const Range& r, const char* what) {
  for (const Limit* l : {&r.lo, &r.hi}) {
    if (!l->infinite && abs(l->value) > kMaxMagnitude) {
      throw InvalidConstraint(std::string(what) + " bound " + format_fixed(l->value) +
                              " is out of range: at most 1e9 in magnitude");
    }
  }
  if (r.empty())
    throw InvalidConstraint(std::string(what) + " range " + r.to_string() + " is empty");
}

}  // namespace

void check_network_shape(int dimensions, Fixed grid) {
  if (dimensions < 1 || dimensions > kMaxDimensions) {
    throw InvalidConstraint("a network has 1, 2 or 3 dimensions, not " +
                            std::to_string(dimensions));
  }
  if (grid < Fixed()) throw InvalidConstraint("the grid must not be negative");
}

void throw_located(const ExactRangeError& e, std::span<const Constraint> cs, std::uint32_t first) {
  const std::size_t i = e.tag() - first;
  if (e.tag() == kInternal || i >= cs.size()) throw RangeError(e.what());
  if (const auto& at = cs[i].source) {
    throw LocatedRangeError(Diagnostic{at->file, at->line, at->column, e.what()});
  }
  throw RangeError("constraint " + std::to_string(e.tag()) + ": " + e.what());
}

void check_object(ObjectId o, IdFamily family, std::size_t objects) {
  if (o.family() != family) {
    throw InvalidConstraint("object " + std::to_string(o.index()) + " belongs to another network");
  }
  if (o.index() >= objects) {
    throw InvalidConstraint("no object " + std::to_string(o.index()) + " in the network");
  }
}

void check_constraint(const Constraint& c, int dimensions, std::size_t objects, IdFamily family) {
  auto known = [&](ObjectId o) { check_object(o, family, objects); };
  auto no_axis = [&](int a, const char* what) {
    static constexpr const char* kNames[] = {"x", "y", "z"};
    throw InvalidConstraint(std::string(what) + " on the " + kNames[a] + " axis, which a " +
                            std::to_string(dimensions) + "-D network does not have");
  };
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    known(r->a);
    known(r->b);
    for (int a = dimensions; a < kMaxDimensions; ++a) {
      if (r->axes[a].bounded || !r->axes[a].relation.is_universal()) no_axis(a, "a relation");
    }
    for (int a = 0; a < dimensions; ++a) {
      const AxisRelation& ar = r->axes[a];
      if (ar.relation.empty()) throw InvalidConstraint("the empty relation is not allowed");
      if (!ar.relation.is_convex()) {
        throw InvalidConstraint("relation " + ar.relation.to_string() +
                                " is not convex; its convex closure is " +
                                ar.relation.convex_closure().to_string());
      }
      if (!ar.bounded) continue;
      if (!ar.relation.is_atomic()) {
        throw InvalidConstraint("bounds on the disjunction " + ar.relation.to_string() +
                                " are not allowed; bounds go on a single atomic relation");
      }
      const AtomInfo& atom = info(ar.relation.atom());
      for (int k = 0; k < atom.slot_count; ++k) check_range(ar.slots[k], "gap");
    }
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    known(s->object);
    for (int a = dimensions; a < kMaxDimensions; ++a) {
      if (s->length[a] != Range::all()) no_axis(a, "a Size bound");
    }
    for (int a = 0; a < dimensions; ++a) check_range(s->length[a], "Size");
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    known(at.object);
    for (int a = dimensions; a < kMaxDimensions; ++a) {
      if (at.start[a] != Range::all() || at.end[a] != Range::all()) no_axis(a, "an At bound");
    }
    for (int a = 0; a < dimensions; ++a) {
      check_range(at.start[a], "At");
      check_range(at.end[a], "At");
    }
  }
}

void translate(const Constraint& c, int dimensions, Fixed grid, std::uint32_t tag,
               std::span<std::vector<Edge>> out) {
  auto edge = [&](PointId from, PointId to, Bound b) {
    return Edge{from, to, on_grid(b, grid), tag};
  };
  // `to - from` within r.
  auto gap = [&](std::vector<Edge>& edges, PointId from, PointId to, const Range& r) {
    if (!r.hi.infinite) edges.push_back(edge(from, to, r.upper_bound()));
    if (!r.lo.infinite) edges.push_back(edge(to, from, r.lower_bound()));
  };
  const PointId origin = PointId::at(0);
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    for (int a = 0; a < dimensions; ++a) {
      std::vector<Edge>& edges = out[a];
      const std::array<PointId, 4> p{endpoint(r->a, Side::start), endpoint(r->a, Side::end),
                                     endpoint(r->b, Side::start), endpoint(r->b, Side::end)};
      auto at = [&](Endpoint e) { return p[static_cast<int>(e)]; };
      const AxisRelation& ar = r->axes[a];
      if (ar.bounded) {
        const AtomInfo& atom = info(ar.relation.atom());
        for (int k = 0; k < atom.equal_count; ++k) {
          gap(edges, at(atom.equal[k].from), at(atom.equal[k].to), Range::point(Fixed()));
        }
        for (int k = 0; k < atom.slot_count; ++k) {
          gap(edges, at(atom.slots[k].from), at(atom.slots[k].to), ar.slots[k]);
        }
        continue;
      }
      // A convex relation is a box of Ligozat's lattice: a range of places for
      // A- and one for A+ among B's endpoints; each bounds the point on its own.
      int lo[2] = {4, 4}, hi[2] = {0, 0};
      for (int i = 0; i < kAtomCount; ++i) {
        if (!ar.relation.contains(static_cast<Atom>(i))) continue;
        const AtomInfo& atom = info(static_cast<Atom>(i));
        lo[0] = std::min<int>(lo[0], atom.start_place);
        hi[0] = std::max<int>(hi[0], atom.start_place);
        lo[1] = std::min<int>(lo[1], atom.end_place);
        hi[1] = std::max<int>(hi[1], atom.end_place);
      }
      const PointId bs = p[2], be = p[3];
      for (int k = 0; k < 2; ++k) {
        const PointId x = p[k];
        switch (lo[k]) {  // x above its lowest place
          case 1:
            edges.push_back(edge(x, bs, Bound::le(Fixed())));
            break;
          case 2:
            edges.push_back(edge(x, bs, Bound::lt(Fixed())));
            break;
          case 3:
            edges.push_back(edge(x, be, Bound::le(Fixed())));
            break;
          case 4:
            edges.push_back(edge(x, be, Bound::lt(Fixed())));
            break;
          default:
            break;
        }
        switch (hi[k]) {  // x below its highest place
          case 0:
            edges.push_back(edge(bs, x, Bound::lt(Fixed())));
            break;
          case 1:
            edges.push_back(edge(bs, x, Bound::le(Fixed())));
            break;
          case 2:
            edges.push_back(edge(be, x, Bound::lt(Fixed())));
            break;
          case 3:
            edges.push_back(edge(be, x, Bound::le(Fixed())));
            break;
          default:
            break;
        }
      }
    }
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    for (int a = 0; a < dimensions; ++a) {
      gap(out[a], endpoint(s->object, Side::start), endpoint(s->object, Side::end), s->length[a]);
    }
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    for (int a = 0; a < dimensions; ++a) {
      gap(out[a], origin, endpoint(at.object, Side::start), at.start[a]);
      gap(out[a], origin, endpoint(at.object, Side::end), at.end[a]);
    }
  }
}

}  // namespace araplus
