// SPDX-License-Identifier: MIT
#include "araplus/network.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <exception>
#include <numeric>
#include <system_error>
#include <thread>
#include <type_traits>

namespace araplus {

static_assert(std::random_access_iterator<KeptConstraints::iterator>);

IdFamily IdFamily::fresh() {
  // Ids only need to differ between families; a counter is the cheapest way.
  static std::atomic<std::uint32_t> next{1};
  return IdFamily(next.fetch_add(1, std::memory_order_relaxed));
}

std::string_view to_string(Side s) { return s == Side::start ? "start" : "end"; }

const ConstraintEntry* AddResult::find(ConstraintId id) const {
  for (const ConstraintEntry& e : conflicting_) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

Network::Network(int dimensions, Fixed grid) : Network(dimensions, grid, IdFamily::fresh()) {}

Network::Network(int dimensions, Fixed grid, IdFamily family)
    : dimensions_(dimensions), grid_(grid), family_(family) {
  check_network_shape(dimensions, grid);
  // Each axis starts with its origin; the axes beyond `dimensions` hold nothing
  // (no allocation, so nothing to copy with the network).
  for (int a = 0; a < dimensions_; ++a) axes_[a].potentials = detail::IncrementalPotentials(1);
}

void Network::reserve(std::size_t objects) {
  names_.reserve(objects);
  fixed_.reserve(objects);
  for (int a = 0; a < dimensions_; ++a) {
    Axis& ax = axes_[a];
    if (ax.closed) ax.closed->reserve(point_count(objects));
    ax.potentials.reserve_points(point_count(objects));
    // Each new object's own edge (its positive length).
    const std::size_t more = objects > names_.size() ? objects - names_.size() : 0;
    ax.potentials.reserve(ax.potentials.edges().size() + more);
  }
}

ObjectId Network::add_object(std::string name) {
  if (find(name)) throw InvalidConstraint("object " + name + " exists already");
  const ObjectId o(static_cast<std::uint32_t>(names_.size()), family_);
  // Every interval has positive length: x- - x+ < 0. Counted on every axis
  // first, so that a refusal changes nothing.
  const Edge positive = positive_length(o, grid_);
  std::array<std::size_t, kMaxDimensions> kept{};
  Counted counted;
  for (int a = 0; a < dimensions_; ++a) {
    kept[a] = axes_[a].potentials.edges().size();
    try {
      axes_[a].guard.count(axes_[a].potentials.edges(), std::span(&positive, 1),
                           &counted.change[a]);
    } catch (...) {
      abandon(a, kept, counted);
      throw;
    }
  }
  index_.insert(name, o.index());
  names_.push_back(std::move(name));
  fixed_.push_back(false);
  for (int a = 0; a < dimensions_; ++a) {
    Axis& ax = axes_[a];
    // The two points land where `endpoint` says: 2 o + 1 and 2 o + 2.
    ax.potentials.add_point();
    ax.potentials.add_point();
    ax.potentials.add(ax.potentials.append(positive));  // two fresh points: no cycle
    ax.bounds.reset();
    if (ax.closed) {
      ax.closed->add_point();
      ax.closed->add_point();
      ax.closed->add(std::span(&positive, 1));
    }
  }
  return o;
}

std::optional<ObjectId> Network::find(std::string_view name) const {
  const std::uint32_t i = index_.find(name, names_);
  if (i == detail::NameTable::kNone) return std::nullopt;
  return object(i);
}

ObjectId Network::object(std::size_t index) const {
  if (index >= names_.size()) {
    throw InvalidConstraint("no object " + std::to_string(index) + " in the network");
  }
  return ObjectId(static_cast<std::uint32_t>(index), family_);
}

void Network::check(ObjectId o) const { check_object(o, family_, names_.size()); }

void Network::check_axis(int axis) const {
  if (axis < 0 || axis >= dimensions_) {
    throw InvalidConstraint("no axis " + std::to_string(axis) + " in a " +
                            std::to_string(dimensions_) + "-D network");
  }
}

const Stn& Network::axis(int a) const {
  check_axis(a);
  const Axis& ax = axes_[a];
  if (!ax.closed) {
    Stn stn(ax.potentials.points());
    [[maybe_unused]] const Status s = stn.add_batch(ax.potentials.edges());
    assert(s);  // the potentials say the edges are consistent
    ax.closed = std::move(stn);
  }
  return *ax.closed;
}

Range Network::range(ObjectId o, int axis, Side s) const {
  check(o);
  check_axis(axis);
  const Axis& ax = axes_[axis];
  const PointId p = endpoint(o, s);
  if (ax.closed) return ax.closed->range(p);
  if (!ax.bounds) {
    ax.bounds =
        origin_bounds(ax.potentials.edges(), ax.potentials.points(), ax.potentials.potentials());
  }
  return ax.bounds->range(p.index());
}

std::array<std::vector<Edge>, kMaxDimensions> Network::metric(const Constraint& c) const {
  check_constraint(c, dimensions_, names_.size(), family_);
  std::array<std::vector<Edge>, kMaxDimensions> out;
  translate(c, dimensions_, grid_, kInternal, out);
  return out;
}

void Network::keep(std::span<const ConstraintId> ids, std::span<const Constraint> cs) {
  const detail::PackedConstraints::Mark before = kept_.mark();
  kept_.append(cs);
  try {
    kept_ids_.insert(kept_ids_.end(), ids.begin(), ids.end());
  } catch (...) {
    kept_.truncate(before);
    throw;
  }
}

AddResult Network::add(Constraint c) { return commit(std::span(&c, 1), false); }

AddResult Network::add_all(std::vector<Constraint>&& cs) {
  AddResult r = add_all(std::span<const Constraint>(cs));
  if (r) std::vector<Constraint>().swap(cs);
  return r;
}

AddResult Network::add_all(std::span<const Constraint> cs) { return commit(cs, true); }

namespace {
constexpr std::size_t kSizedBatch = std::size_t{1} << 14;  // constraints; see commit
constexpr std::size_t kEdgesGuess = 4;  // a constraint's edges on an axis, about (an At's 4)
}  // namespace

AddResult Network::commit(std::span<const Constraint> cs, bool batch) {
  for (const Constraint& c : cs) check_constraint(c, dimensions_, names_.size(), family_);
  const std::uint32_t first = next_id_;
  std::vector<ConstraintId> ids;
  ids.reserve(cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) ids.push_back(ConstraintId::from_tag(next_id_++));
  // The new edges go into each axis's list, sized exactly: the guess of room
  // it had (4 edges a constraint, where the random scenes have 2.6 an axis)
  // left a third of the lists unused, 50 KB of a 100-object network's 350. A
  // small batch is translated once into scratch space, freed on return; a
  // large one twice, counting first, since its scratch would double the
  // edges' memory (47 MB of 540 at 100,000 objects).
  std::array<std::size_t, kMaxDimensions> kept{};
  for (int a = 0; a < dimensions_; ++a) kept[a] = axes_[a].potentials.edges().size();
  Counted counted;
  auto translate_onto = [&](int a) {
    detail::IncrementalPotentials& list = axes_[a].potentials;
    std::vector<Edge> scratch;
    if (batch && cs.size() >= kSizedBatch) {
      std::size_t count = kept[a];
      for (std::size_t i = 0; i < cs.size(); ++i) {
        scratch.clear();
        translate_axis(cs[i], a, grid_, ids[i].value(), scratch);
        count += scratch.size();
      }
      list.reserve(count);
      for (std::size_t i = 0; i < cs.size(); ++i) {
        scratch.clear();
        translate_axis(cs[i], a, grid_, ids[i].value(), scratch);
        for (const Edge& e : scratch) list.append(e);
      }
      return;
    }
    scratch.reserve(kEdgesGuess * cs.size());
    for (std::size_t i = 0; i < cs.size(); ++i) {
      translate_axis(cs[i], a, grid_, ids[i].value(), scratch);
    }
    list.reserve(kept[a] + scratch.size());
    for (const Edge& e : scratch) list.append(e);
  };
  const std::size_t points = point_count(names_.size());
  // A batch on a large network takes both cores (closure.h's rule): each axis
  // translated and settled on its own thread (below).
  const bool threaded =
      batch && dimensions_ > 1 && kernel_threads(ClosureOptions{}, points, dimensions_) > 1;
  if (!threaded) {
    try {
      for (int a = 0; a < dimensions_; ++a) translate_onto(a);
    } catch (...) {
      abandon(dimensions_ - 1, kept, counted);
      throw;
    }
  }
  auto fresh = [&](int a) { return axes_[a].potentials.edges().subspan(kept[a]); };
  // Whether a Stn would take `added` new edges as one batch (one reclosure).
  auto stn_batch = [&](std::size_t added) { return batch && Stn::batch_pays(added, points); };
  // Axis by axis, as one Stn per axis would: the magnitude guard, then
  // consistency; the first axis that refuses undoes them all. The axes share
  // nothing, so threaded, they are settled at once and the outcomes then taken
  // in the order of the axes.
  struct Settled {
    bool ok = true;
    bool pass = false;
    std::size_t used = 0;  // the new edges the refusal's cycle is sought among
    std::exception_ptr error;
  };
  auto settle = [&](int a) {
    Axis& ax = axes_[a];
    Settled r;
    try {
      if (threaded) translate_onto(a);
      const std::size_t added = fresh(a).size();
      r.pass = one_pass(batch, added, kept[a] + added);
      r.used = added;
      counted.recount[a] = r.pass;
      ax.guard.count(ax.potentials.edges().first(kept[a]), fresh(a),
                     r.pass ? nullptr : &counted.change[a]);
      if (r.pass) {
        std::vector<std::uint32_t> which(added);
        std::iota(which.begin(), which.end(), static_cast<std::uint32_t>(kept[a]));
        r.ok = ax.potentials.add_all(which);
      } else {
        for (std::size_t k = 0; k < added && r.ok; ++k) {
          r.ok = ax.potentials.add(kept[a] + k);
          r.used = k + 1;
        }
      }
    } catch (...) {
      r.error = std::current_exception();
    }
    return r;
  };
  std::array<Settled, kMaxDimensions> settled;
  std::array<bool, kMaxDimensions> done{};
  if (threaded) {
    std::vector<std::jthread> pool;
    for (int a = 1; a < dimensions_; ++a) {
      try {
        pool.emplace_back([&, a] { settled[a] = settle(a); });
        done[a] = true;
      } catch (const std::system_error&) {
        break;  // no thread to be had: the axes left are taken in turn below
      }
    }
    settled[0] = settle(0);
    done[0] = true;
  }  // joined
  for (int a = 0; a < dimensions_; ++a) {
    Axis& ax = axes_[a];
    if (!done[a]) settled[a] = settle(a);
    const Settled& r = settled[a];
    const std::size_t added = fresh(a).size();
    std::size_t used = r.used;
    if (r.error) {
      abandon(dimensions_ - 1, kept, counted);
      try {
        std::rethrow_exception(r.error);
      } catch (const ExactRangeError& e) {
        throw_located(e, cs, first);
      }
    }
    if (!r.ok) {
      // The cycle a Stn would report: among the kept edges and the new ones
      // up to the first refused (all of a batch that a Stn would close). After
      // one pass, the first refused is the shortest inconsistent prefix.
      // Every axis's edges, the kept ones and all the new, read in the lists
      // (no copy): where the cycle is sought, and the deletion filter's pools.
      // The new ones are taken out once the conflict is found (or on a throw).
      std::array<std::span<const Edge>, kMaxDimensions> pools{};
      for (int b = 0; b < dimensions_; ++b) pools[b] = axes_[b].potentials.edges();
      const std::span<const Edge> searched = pools[a];
      int axis = a;  // the shrunk conflict's cycle may lie on another axis
      std::vector<std::uint32_t> tags;
      try {
        // A pass ran on exactly the list (every kept edge is active, the new ones
        // follow), from zero labels, as `negative_cycle` on it would: its cycle
        // is that one, when the prefix is the whole list.
        std::vector<std::uint32_t> first_cycle;
        if (r.pass) {
          for (std::size_t i = 0; i < kept[a]; ++i) assert(ax.potentials.active(i));
          first_cycle = cycle_tags(searched, ax.potentials.cycle());
        }
        if (r.pass && !stn_batch(added)) {
          std::size_t lo = 0, hi = added;  // prefixes: of lo consistent, of hi not
          while (hi - lo > 1) {
            const std::size_t mid = lo + (hi - lo) / 2;
            (edges_consistent(searched.first(kept[a] + mid), points) ? lo : hi) = mid;
          }
          used = hi;
        }
        if (!r.pass || used < added)
          first_cycle = negative_cycle(searched.first(kept[a] + used), points);
        tags = irreducible(std::move(first_cycle),
                           std::span(pools.data(), static_cast<std::size_t>(dimensions_)), points,
                           axis);
      } catch (...) {
        abandon(dimensions_ - 1, kept, counted);
        throw;
      }
      abandon(dimensions_ - 1, kept, counted);
      std::vector<ConstraintId> conflict;
      conflict.reserve(tags.size());
      for (const std::uint32_t tag : tags) conflict.push_back(ConstraintId::from_tag(tag));
      std::vector<ConstraintEntry> entries = conflicting(cs, first, conflict);
      return AddResult(std::move(ids), std::move(conflict), axis, std::move(entries));
    }
  }
  // Accepted: the constraints kept before the closed matrices change, so that
  // running out of memory there still changes nothing.
  try {
    keep(ids, cs);
  } catch (...) {
    abandon(dimensions_ - 1, kept, counted);
    throw;
  }
  for (int a = 0; a < dimensions_; ++a) {
    Axis& ax = axes_[a];
    ax.bounds.reset();
    if (!ax.closed) continue;
    const std::span<const Edge> edges = fresh(a);
    [[maybe_unused]] const Status s =
        stn_batch(edges.size()) ? ax.closed->add_batch(edges) : ax.closed->add(edges);
    assert(s);  // the potentials accepted the same edges
  }
  return AddResult(std::move(ids));
}

bool Network::one_pass(bool batch, std::size_t added, std::size_t edges) {
  return batch && 4 * added >= edges;
}

void Network::abandon(int last, const std::array<std::size_t, kMaxDimensions>& kept,
                      const Counted& counted) {
  for (int a = last; a >= 0; --a) {
    Axis& ax = axes_[a];
    // Removing edges keeps the potentials feasible: nothing else to undo.
    while (ax.potentials.edges().size() > kept[a]) {
      ax.potentials.remove(ax.potentials.edges().size() - 1);
      ax.potentials.pop_back();
    }
    if (counted.recount[a]) {
      ax.guard.recount(ax.potentials.edges());  // they passed before
    } else {
      ax.guard.revert(counted.change[a]);
    }
  }
}

std::vector<ConstraintEntry> Network::conflicting(std::span<const Constraint> added,
                                                  std::uint32_t first,
                                                  const std::vector<ConstraintId>& conflict) const {
  std::vector<ConstraintEntry> out;
  out.reserve(conflict.size());
  for (ConstraintId id : conflict) {
    const std::size_t i = index_of(id);
    out.push_back(ConstraintEntry{id, i < kept_ids_.size() ? kept_[i] : added[id.value() - first]});
  }
  return out;
}

void Network::remove(ConstraintId id) { remove_all(std::span(&id, 1)); }

void Network::remove_all(std::span<const ConstraintId> ids) {
  std::vector<std::size_t> at;  // positions in kept_
  at.reserve(ids.size());
  for (const ConstraintId id : ids) {
    const std::size_t i = index_of(id);
    if (i == kept_ids_.size()) {
      throw InvalidConstraint("no constraint " + std::to_string(id.value()) + " in the network");
    }
    at.push_back(i);
  }
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  if (at.empty()) return;
  std::vector<std::uint32_t> gone;  // their tags, ascending as the positions
  gone.reserve(at.size());
  for (const std::size_t i : at) gone.push_back(kept_ids_[i].value());
  // Per axis, the indices of the edges that go. An axis's tags increase along
  // its list (ids are given in the order added, internal edges aside), so one
  // walk finds them; a tag below the one before restarts the walk by search.
  auto going = [](std::span<const Edge> edges, std::span<const std::uint32_t> tags) {
    std::vector<std::uint32_t> out;
    std::size_t next = 0;  // the first of `tags` not below the last tag seen
    std::uint32_t last = 0;
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const std::uint32_t tag = edges[k].tag;
      if (tag == kInternal) continue;
      if (tag < last) next = 0;
      last = tag;
      while (next < tags.size() && tags[next] < tag) ++next;
      if (next < tags.size() && tags[next] == tag) out.push_back(static_cast<std::uint32_t>(k));
    }
    return out;
  };
  using Drops = std::array<std::vector<std::uint32_t>, kMaxDimensions>;  // per axis, ascending
  Drops out;
  for (int a = 0; a < dimensions_; ++a) out[a] = going(axes_[a].potentials.edges(), gone);
  // The guards first, aside. A subset of consistent edges is consistent, but
  // not always within the exact range: where a pair loses its tightest edge, a
  // looser one counts, of a larger magnitude. Then the removal is refused,
  // changing nothing. A guard on its plain sum only loses the edges' sum; one
  // with its table counts the rest again, without the edges `drop[a]`.
  auto recount = [&](const Drops& drop) {
    std::array<std::optional<LazyMagnitudeGuard>, kMaxDimensions> guards;
    std::vector<Edge> rest;
    for (int a = 0; a < dimensions_; ++a) {
      if (!axes_[a].guard.exact()) continue;
      const std::span<const Edge> edges = axes_[a].potentials.edges();
      rest.clear();
      std::size_t d = 0;
      for (std::size_t k = 0; k < edges.size(); ++k) {
        if (d < drop[a].size() && drop[a][d] == k) {
          ++d;
        } else {
          rest.push_back(edges[k]);
        }
      }
      guards[a].emplace().recount(rest);
    }
    return guards;
  };
  std::array<std::optional<LazyMagnitudeGuard>, kMaxDimensions> guards;
  try {
    guards = recount(out);
  } catch (const ExactRangeError&) {
    // Named: the first constraint, in the order given, whose removal with
    // those before it is refused.
    std::vector<std::uint32_t> prefix;
    Drops drop;
    for (const ConstraintId id : ids) {
      prefix.insert(std::upper_bound(prefix.begin(), prefix.end(), id.value()), id.value());
      for (int a = 0; a < dimensions_; ++a) drop[a] = going(axes_[a].potentials.edges(), prefix);
      try {
        recount(drop);
      } catch (const ExactRangeError&) {
        const Constraint c = kept_[index_of(id)];
        throw_located(ExactRangeError(id.value()), std::span(&c, 1), id.value());
      }
    }
    throw;  // not reached: the whole set is refused
  }
  // The constraints first: their erasure can run out of memory, and does so
  // before anything has changed.
  kept_.erase(at);
  // The potentials stay: they satisfy every edge, so every edge left. The
  // edges last added (a frame's observations) are popped; others relinked.
  for (int a = 0; a < dimensions_; ++a) {
    Axis& ax = axes_[a];
    detail::IncrementalPotentials& list = ax.potentials;
    for (const std::uint32_t k : out[a]) {
      if (!guards[a]) ax.guard.uncount(list.edges()[k]);
      list.remove(k);
    }
    if (guards[a]) ax.guard = std::move(*guards[a]);
    if (!out[a].empty() && out[a].front() == list.edges().size() - out[a].size()) {
      for (std::size_t k = 0; k < out[a].size(); ++k) list.pop_back();
    } else if (!out[a].empty()) {
      list.erase_inactive();
    }
    ax.bounds.reset();
    ax.closed.reset();
  }
  std::size_t next = 0, kept = 0;
  for (std::size_t i = 0; i < kept_ids_.size(); ++i) {
    if (next < at.size() && at[next] == i) {
      ++next;
    } else {
      kept_ids_[kept++] = kept_ids_[i];
    }
  }
  kept_ids_.erase(kept_ids_.begin() + static_cast<std::ptrdiff_t>(kept), kept_ids_.end());
}

std::size_t Network::index_of(ConstraintId id) const {
  // Ids are given in increasing order and kept in the order given.
  const auto it = std::lower_bound(kept_ids_.begin(), kept_ids_.end(), id);
  return it != kept_ids_.end() && *it == id ? static_cast<std::size_t>(it - kept_ids_.begin())
                                            : kept_ids_.size();
}

std::optional<Constraint> Network::find(ConstraintId id) const {
  const std::size_t i = index_of(id);
  if (i == kept_ids_.size()) return std::nullopt;
  return kept_[i];
}

Range Network::length(ObjectId o, int axis) const {
  check(o);
  check_axis(axis);
  const Axis& ax = axes_[axis];
  const PointId s = endpoint(o, Side::start), e = endpoint(o, Side::end);
  if (ax.closed) return Range::from_bounds(ax.closed->distance(e, s), ax.closed->distance(s, e));
  auto distance = [&](PointId from, PointId to) {
    Wide w;
    if (!ax.potentials.distance(from.index(), to.index(), w)) return Bound::infinity();
    return Bound::from_raw(PathWeight::from_packed(w).raw());
  };
  return Range::from_bounds(distance(e, s), distance(s, e));
}

bool Network::is_exact(ObjectId o) const {
  check(o);
  for (int a = 0; a < dimensions_; ++a) {
    for (Side s : {Side::start, Side::end}) {
      const Range r = range(o, a, s);
      if (r.lo.infinite || r.hi.infinite || r.lo.value != r.hi.value) return false;
    }
  }
  return true;
}

}  // namespace araplus
