// SPDX-License-Identifier: MIT
#include "araplus/edges.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdlib>
#include <memory_resource>
#include <string>

#include "araplus/potentials.h"

namespace araplus {

const char* const kExactRangeMessage =
    "the bounds of the network sum past the exact range (2^60 millionths)";

ExactRangeError::ExactRangeError(std::uint32_t tag) : RangeError(kExactRangeMessage), tag_(tag) {}

void MagnitudeGuard::count(const Edge& e, std::vector<Change>* trail) {
  if (e.bound.is_infinite()) return;
  const std::uint64_t pair = (std::uint64_t{e.from.index()} << 32) | e.to.index();
  if (4 * (used_ + 1) > 3 * slots_.size()) grow();
  const std::size_t i = slot(pair);
  const bool fresh = slots_[i].pair == kEmpty;
  const std::int64_t old = fresh ? kRawInf : slots_[i].raw;
  if (e.bound.raw() >= old) return;
  const std::uint64_t total = total_ - magnitude(Bound::from_raw(old)) + magnitude(e.bound);
  if (total > kMaxMagnitudeSum) throw ExactRangeError(e.tag);
  if (fresh) {
    slots_[i].pair = pair;
    ++used_;
  }
  slots_[i].raw = e.bound.raw();
  total_ = total;
  if (trail) trail->push_back(Change{pair, old});
}

void MagnitudeGuard::revert(const Change& c) {
  const std::size_t i = slot(c.pair);
  total_ = total_ - magnitude(Bound::from_raw(slots_[i].raw)) + magnitude(Bound::from_raw(c.old));
  if (c.old == kRawInf) {
    erase(i);
  } else {
    slots_[i].raw = c.old;
  }
}

std::size_t MagnitudeGuard::slot(std::uint64_t pair) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = home(pair);
  while (slots_[i].pair != pair && slots_[i].pair != kEmpty) i = (i + 1) & mask;
  return i;
}

void MagnitudeGuard::grow() {
  std::vector<Slot> old = std::move(slots_);
  const std::size_t size = old.empty() ? 16 : 2 * old.size();
  slots_.assign(size, Slot{kEmpty, 0});
  shift_ = 64 - std::countr_zero(size);
  for (const Slot& s : old) {
    if (s.pair != kEmpty) slots_[slot(s.pair)] = s;
  }
}

void MagnitudeGuard::erase(std::size_t i) {
  // Entries after i in its run move back when their home is not in (i, j].
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t j = (i + 1) & mask; slots_[j].pair != kEmpty; j = (j + 1) & mask) {
    const std::size_t k = home(slots_[j].pair);
    const bool stays = i <= j ? (i < k && k <= j) : (i < k || k <= j);
    if (!stays) {
      slots_[i] = slots_[j];
      i = j;
    }
  }
  slots_[i].pair = kEmpty;
  --used_;
}

namespace {

// Sums the magnitudes of `fresh` into `sum` while `plain + sum` stays within
// the exact range; false once it would not (a guard's table is then needed).
bool plain_sum_within(std::span<const Edge> fresh, std::uint64_t plain, std::uint64_t& sum) {
  for (const Edge& e : fresh) {
    sum += magnitude(e.bound);  // at most 2^60 + 2^63 before the test stops it: no overflow
    if (sum > kMaxMagnitudeSum - plain) return false;
  }
  return true;
}

}  // namespace

void LazyMagnitudeGuard::count(std::span<const Edge> counted, std::span<const Edge> fresh,
                               Change* change) {
  if (!exact_) {
    std::uint64_t sum = 0;
    if (plain_sum_within(fresh, plain_, sum)) {
      plain_ += sum;
      if (change) change->plain += sum;
      return;
    }
    // Each pair once from now on; the edges counted so far are within range,
    // since even their plain sum is.
    exact_.emplace();
    for (const Edge& e : counted) exact_->count(e, nullptr);
  }
  for (const Edge& e : fresh) exact_->count(e, change ? &change->exact : nullptr);
}

void LazyMagnitudeGuard::revert(const Change& c) {
  if (exact_) {
    for (auto it = c.exact.rbegin(); it != c.exact.rend(); ++it) exact_->revert(*it);
  }
  plain_ -= c.plain;
}

void LazyMagnitudeGuard::recount(std::span<const Edge> edges) {
  plain_ = 0;
  exact_.reset();
  count({}, edges, nullptr);
}

void TrailedMagnitudeGuard::count(std::span<const Edge> counted, std::span<const Edge> fresh,
                                  std::vector<Change>* trail) {
  if (!exact_) {
    std::uint64_t sum = 0;
    if (plain_sum_within(fresh, plain_, sum)) {
      plain_ += sum;
      if (trail && sum != 0) trail->push_back(Change{kPlain, static_cast<std::int64_t>(sum)});
      return;
    }
    // Each pair once from now on; the edges counted so far are within range,
    // since even their plain sum is.
    for (const Edge& e : counted) table_.count(e, nullptr);
    exact_ = true;
    if (trail) trail->push_back(Change{kBuilt, 0});
  }
  for (const Edge& e : fresh) table_.count(e, trail);
}

void TrailedMagnitudeGuard::revert(const Change& c) {
  if (c.pair == kPlain) {
    plain_ -= static_cast<std::uint64_t>(c.old);
  } else if (c.pair == kBuilt) {
    table_.clear();
    exact_ = false;
  } else {
    table_.revert(c);
  }
}

std::uint64_t TrailedMagnitudeGuard::total(std::span<const Edge> counted) const {
  if (exact_) return table_.total();
  MagnitudeGuard aside;
  for (const Edge& e : counted) aside.count(e, nullptr);
  return aside.total();
}

std::vector<std::uint32_t> negative_cycle(std::span<const Edge> edges, std::size_t points) {
  const std::span<const Edge> parts[1] = {edges};
  const detail::Digraph g(parts, points);
  std::vector<Wide> h;
  std::vector<std::uint32_t> cycle;
  if (detail::potentials(g, h, &cycle)) return {};
  return cycle_tags(edges, cycle);
}

std::vector<std::uint32_t> cycle_tags(std::span<const Edge> edges,
                                      std::span<const std::uint32_t> cycle) {
  std::vector<std::uint32_t> tags;
  tags.reserve(cycle.size());
  for (const std::uint32_t i : cycle) {
    if (edges[i].tag != kInternal) tags.push_back(edges[i].tag);
  }
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

namespace {

// The edges of a conflict's constraints on each axis, renumbered onto the
// points they touch (the intervals' positive lengths along where both ends are
// touched: elsewhere they close no cycle), with incremental potentials: each
// trial of the deletion filter costs what changes from the trial before, not
// what the scene has. Constraints are named by their position among the
// conflict's tags (sorted), so that every step is a flat array's.
class ConflictEdges {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  ConflictEdges(std::vector<std::uint32_t> tags, std::span<const std::span<const Edge>> axes,
                std::size_t points)
      : tags_(std::move(tags)), state_(tags_.size(), kIn) {
    // The lists only the construction needs, from one buffer: a scene's
    // conflict fits in it whole; a larger one takes the rest from the heap,
    // freed on return.
    std::array<std::byte, 4096> buffer;
    std::pmr::monotonic_buffer_resource memory(buffer.data(), buffer.size());
    std::pmr::vector<std::uint32_t> slot(points, kNone, &memory), used(&memory);
    struct Found {
      std::uint32_t x, axis, edge;  // position, axis, index in the axis's list
    };
    std::pmr::vector<Found> found(&memory);
    std::pmr::vector<Edge> list(&memory);
    axes_.reserve(axes.size());  // never moved: the subsets keep references to the potentials
    for (std::size_t b = 0; b < axes.size(); ++b) {
      list.clear();
      std::uint32_t count = 0;
      auto at = [&](PointId p) {
        std::uint32_t& s = slot[p.index()];
        if (s == kNone) {
          s = count++;
          used.push_back(p.index());
        }
        return PointId::at(s);
      };
      // A constraint's edges come together: its position looked up once.
      std::uint32_t last_tag = kInternal, x = position(kInternal);
      for (const Edge& e : axes[b]) {
        if (e.tag != last_tag) {
          last_tag = e.tag;
          x = position(e.tag);
        }
        if (x == kNone) continue;
        found.push_back(
            {x, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(list.size())});
        list.push_back(Edge{at(e.from), at(e.to), e.bound, e.tag});
      }
      for (const Edge& e : axes[b]) {
        if (e.tag != kInternal || slot[e.from.index()] == kNone || slot[e.to.index()] == kNone) {
          continue;
        }
        list.push_back(Edge{at(e.from), at(e.to), e.bound, e.tag});
      }
      for (const std::uint32_t p : used) slot[p] = kNone;
      used.clear();
      axes_.emplace_back(list, count);
    }
    // Each position's edges together, in the order found (a counting sort).
    first_edge_.assign(tags_.size() + 1, 0);
    for (const Found& f : found) ++first_edge_[f.x + 1];
    for (std::size_t x = 0; x < tags_.size(); ++x) first_edge_[x + 1] += first_edge_[x];
    edges_.resize(found.size());
    std::pmr::vector<std::uint32_t> next(first_edge_.begin(), first_edge_.end() - 1, &memory);
    for (const Found& f : found) edges_[next[f.x]++] = {f.axis, f.edge};
    std::uint32_t most = 0;  // edges of one constraint
    for (std::size_t x = 0; x < tags_.size(); ++x) {
      most = std::max(most, first_edge_[x + 1] - first_edge_[x]);
    }
    out_.reserve(most);
  }

  std::uint32_t tag(std::uint32_t x) const { return tags_[x]; }
  // Whether the constraint at position `x` is still in the conflict.
  bool in(std::uint32_t x) const { return (state_[x] & kIn) != 0; }

  // Whether the constraints still in but the one at position `x` (kNone: all
  // of them) hold together; if not, sets `cycle` to the positions of a
  // negative cycle among them, each once, in the cycle's order, and `axis` to
  // its axis. On axis `cyclic`, known to close a negative cycle, a batch goes
  // straight to the solver (the same outcome, without the sweeps).
  bool consistent_without(std::uint32_t x, std::vector<std::uint32_t>& cycle, int& axis,
                          int cyclic = -1) {
    // x's edges come axis by axis: each axis's are the next of them.
    const auto mine = x == kNone ? std::span<const Placed>() : edges_of(x);
    std::size_t next = 0;
    for (std::size_t b = 0; b < axes_.size(); ++b) {
      Axis& a = axes_[b];
      out_.clear();
      for (; next < mine.size() && mine[next].first == b; ++next) out_.push_back(mine[next].second);
      const detail::Pass pass =
          static_cast<int>(b) == cyclic ? detail::solver_potentials : detail::potentials;
      if (a.subset.make(out_, pass)) continue;
      cycle.clear();
      const std::span<const Edge> edges = a.potentials.edges();
      for (const std::uint32_t k : a.potentials.cycle()) {
        const std::uint32_t y = position(edges[k].tag);  // kNone: an internal edge
        if (y == kNone || (state_[y] & kMark)) continue;
        state_[y] |= kMark;
        cycle.push_back(y);
      }
      for (const std::uint32_t y : cycle) state_[y] &= ~kMark;
      axis = static_cast<int>(b);
      return false;
    }
    return true;
  }

  // Takes every constraint not at the positions `kept` out for good.
  void keep_only(std::span<const std::uint32_t> kept) {
    for (const std::uint32_t y : kept) state_[y] |= kMark;
    for (std::size_t y = 0; y < tags_.size(); ++y) {
      if (state_[y] != kIn) continue;  // out already, or kept
      state_[y] = 0;
      for (const auto& [b, i] : edges_of(y)) axes_[b].subset.drop(i);
    }
    for (const std::uint32_t y : kept) state_[y] &= ~kMark;
  }

  // Every position's tag, sorted.
  const std::vector<std::uint32_t>& tags() const { return tags_; }

 private:
  // The position of `tag` among the conflict's, or kNone (kInternal among them).
  std::uint32_t position(std::uint32_t tag) const {
    const auto it = std::lower_bound(tags_.begin(), tags_.end(), tag);
    return it != tags_.end() && *it == tag ? static_cast<std::uint32_t>(it - tags_.begin()) : kNone;
  }

  std::vector<std::uint32_t> tags_;  // the first conflict, sorted
  // Per position: still in the conflict (kIn); kMark, scratch, clear between calls.
  static constexpr char kIn = 1, kMark = 2;
  std::vector<char> state_;
  // The edges of the constraint at position `x`: (axis, index in its list),
  // in the order of the axes.
  using Placed = std::pair<std::uint32_t, std::uint32_t>;
  std::span<const Placed> edges_of(std::uint32_t x) const {
    return std::span(edges_).subspan(first_edge_[x], first_edge_[x + 1] - first_edge_[x]);
  }

  std::vector<Placed> edges_;              // by position
  std::vector<std::uint32_t> first_edge_;  // per position, its first in edges_
  std::vector<std::uint32_t> out_;         // consistent_without's, one axis's at a time
  // One axis's edges, renumbered, and the subsets of them tried.
  struct Axis {
    Axis(std::span<const Edge> edges, std::size_t points)
        : potentials(edges, points), subset(potentials, edges.size()) {}
    detail::IncrementalPotentials potentials;
    detail::AllBut subset;
  };
  std::vector<Axis> axes_;
};

}  // namespace

std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                       std::span<const std::span<const Edge>> axes,
                                       std::size_t points, int& axis) {
  std::sort(conflict.begin(), conflict.end());
  conflict.erase(std::unique(conflict.begin(), conflict.end()), conflict.end());
  ConflictEdges edges(std::move(conflict), axes, points);
  // A constraint whose removal leaves the rest consistent is needed, and stays
  // needed in every inconsistent subset; any other one goes, and the cycle left
  // without it (a subset that keeps every needed one) replaces the conflict.
  // They are tried in the order of the first cycle, each trial downstream of
  // the one before, so re-adding the previous one lowers few potentials; so
  // ordered, the needed ones are always a prefix of `order`, and each new
  // cycle is `order` filtered (in O(conflict), not sorted again).
  std::vector<std::uint32_t> cycle;
  cycle.reserve(edges.tags().size());  // positions, each once
  // All of them close the cycle they came from, on `axis`.
  if (edges.consistent_without(ConflictEdges::kNone, cycle, axis, axis)) return edges.tags();
  std::vector<std::uint32_t> order = cycle;  // positions, in the first cycle's order
  edges.keep_only(order);
  for (std::size_t needed = 0; needed < order.size();) {
    if (edges.consistent_without(order[needed], cycle, axis)) {
      ++needed;
      continue;
    }
    // The cycle lies among the constraints still in: keeping it alone leaves
    // exactly its positions in, which filter `order`.
    edges.keep_only(cycle);
    std::erase_if(order, [&](std::uint32_t y) { return !edges.in(y); });
  }
  std::vector<std::uint32_t> out;
  out.reserve(order.size());
  for (const std::uint32_t y : order) out.push_back(edges.tag(y));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint32_t> irreducible(std::vector<std::uint32_t> conflict,
                                       std::span<const std::vector<Edge>> axes, std::size_t points,
                                       int& axis) {
  const std::vector<std::span<const Edge>> views(axes.begin(), axes.end());
  return irreducible(std::move(conflict), views, points, axis);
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

void translate_axis(const Constraint& c, int a, Fixed grid, std::uint32_t tag,
                    std::vector<Edge>& edges) {
  auto edge = [&](PointId from, PointId to, Bound b) {
    return Edge{from, to, on_grid(b, grid), tag};
  };
  // `to - from` within r.
  auto gap = [&](PointId from, PointId to, const Range& r) {
    if (!r.hi.infinite) edges.push_back(edge(from, to, r.upper_bound()));
    if (!r.lo.infinite) edges.push_back(edge(to, from, r.lower_bound()));
  };
  const PointId origin = PointId::at(0);
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    const std::array<PointId, 4> p{endpoint(r->a, Side::start), endpoint(r->a, Side::end),
                                   endpoint(r->b, Side::start), endpoint(r->b, Side::end)};
    auto at = [&](Endpoint e) { return p[static_cast<int>(e)]; };
    const AxisRelation& ar = r->axes[a];
    if (ar.bounded) {
      const AtomInfo& atom = info(ar.relation.atom());
      for (int k = 0; k < atom.equal_count; ++k) {
        gap(at(atom.equal[k].from), at(atom.equal[k].to), Range::point(Fixed()));
      }
      for (int k = 0; k < atom.slot_count; ++k) {
        gap(at(atom.slots[k].from), at(atom.slots[k].to), ar.slots[k]);
      }
      return;
    }
    // A convex relation is a box of Ligozat's lattice: a range of places for
    // A- and one for A+ among B's endpoints; each bounds the point on its own.
    const Relation::Places places = ar.relation.places();
    const int lo[2] = {places.start_lo, places.end_lo}, hi[2] = {places.start_hi, places.end_hi};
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
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    gap(endpoint(s->object, Side::start), endpoint(s->object, Side::end), s->length[a]);
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    gap(origin, endpoint(at.object, Side::start), at.start[a]);
    gap(origin, endpoint(at.object, Side::end), at.end[a]);
  }
}

void translate(const Constraint& c, int dimensions, Fixed grid, std::uint32_t tag,
               std::span<std::vector<Edge>> out) {
  for (int a = 0; a < dimensions; ++a) translate_axis(c, a, grid, tag, out[a]);
}

}  // namespace araplus
