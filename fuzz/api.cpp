// SPDX-License-Identifier: MIT
// Fuzz target: random sequences of API operations, each checked against a
// rebuild from scratch. The first byte chooses the layer:
// - a Network: objects added, `add`, `add_all`, `remove`, `remove_all`, copies; after each
//   operation the network must have the consistency and the bounds of a fresh
//   network given the kept constraints in one `add_all`; a refusal changes
//   nothing and names an irreducible conflict;
// - an Stn: points, `add`, `add_batch`, `remove`, and levels (`push_level`,
//   `pop_level`, `commit_level`); after each operation every distance must equal
//   that of an independent Floyd-Warshall (128-bit, written here) on the edges
//   kept, and a pop must restore exactly the state of its push.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "araplus/edges.h"
#include "araplus/error.h"
#include "araplus/network.h"
#include "araplus/problem.h"
#include "araplus/stn.h"
#include "harness.h"

namespace {

using araplus::AddResult;
using araplus::Bound;
using araplus::Constraint;
using araplus::Network;

// --- Networks ----------------------------------------------------------------------

// A network and the constraints it should keep, in order.
struct Tracked {
  Network net;
  std::vector<Constraint> kept;
};

// The network rebuilt from its objects and kept constraints, in one add_all.
void check_against_rebuild(const Tracked& t) {
  const araplus::Problem p = araplus::problem_of(t.net);
  FUZZ_CHECK(p.constraints.size() == t.kept.size(), "the network keeps other constraints");
  Network fresh = p.network();
  const AddResult r = fresh.add_all(p.constraints);
  FUZZ_CHECK(static_cast<bool>(r), "the kept constraints are inconsistent from scratch");
  FUZZ_CHECK(fuzz::bounds(fresh) == fuzz::bounds(t.net),
             "bounds differ from a rebuild: " + fuzz::text(fuzz::bounds(t.net)) + "vs " +
                 fuzz::text(fuzz::bounds(fresh)));
}

// A refused addition: nothing changed; the conflict is irreducible and made of
// kept constraints and the refused ones; the kept plus the refused are
// inconsistent from scratch.
void check_refusal(const Tracked& t, const std::vector<araplus::Range>& before,
                   std::size_t kept_before, const AddResult& r,
                   const std::vector<Constraint>& refused) {
  FUZZ_CHECK(fuzz::bounds(t.net) == before, "a refused addition changed the bounds");
  FUZZ_CHECK(t.net.constraints().size() == kept_before, "a refused addition changed the kept");
  const araplus::Problem p = araplus::problem_of(t.net);
  std::vector<Constraint> all = p.constraints;
  all.insert(all.end(), refused.begin(), refused.end());
  FUZZ_CHECK(!fuzz::consistent(p, all), "refused, but consistent from scratch");
  std::vector<Constraint> conflict;
  for (const araplus::ConstraintEntry& e : r.conflicting()) conflict.push_back(e.constraint);
  FUZZ_CHECK(conflict.size() == r.conflict().size(), "a conflict id without its constraint");
  fuzz::check_irreducible(p, conflict, "refusal");
}

// One addition (`batch`: add_all), tracked and checked.
void add(Tracked& t, std::vector<Constraint> cs, bool batch) {
  const std::vector<araplus::Range> before = fuzz::bounds(t.net);
  const std::size_t kept_before = t.net.constraints().size();
  AddResult r;
  try {
    r = batch ? t.net.add_all(cs) : t.net.add(cs.front());
  } catch (const araplus::Error&) {
    FUZZ_CHECK(fuzz::bounds(t.net) == before && t.net.constraints().size() == kept_before,
               "an addition refused by exception changed the network");
    return;
  }
  if (r) {
    t.kept.insert(t.kept.end(), cs.begin(), cs.end());
  } else {
    check_refusal(t, before, kept_before, r, cs);
  }
}

void networks(fuzz::Bytes& in) {
  const int dimensions = 1 + static_cast<int>(in.below(3));
  Tracked t{Network(dimensions), {}};
  std::vector<araplus::ObjectId> ids;
  ids.push_back(t.net.add_object("O0"));
  std::optional<Tracked> copy;  // a copy taken earlier must not follow later changes
  std::vector<araplus::Range> copy_bounds;
  for (int step = 0; step < 24 && !in.empty(); ++step) {
    switch (in.below(8)) {
      case 0:
        if (ids.size() < 6) ids.push_back(t.net.add_object("O" + std::to_string(ids.size())));
        break;
      case 1:
      case 2:
        add(t, {fuzz::constraint(in, ids, dimensions)}, false);
        break;
      case 3:
      case 4: {
        std::vector<Constraint> cs;
        for (unsigned k = 1 + in.below(4); k > 0; --k) {
          cs.push_back(fuzz::constraint(in, ids, dimensions));
        }
        add(t, cs, true);
        break;
      }
      case 5: {  // one removal, or remove_all of a few (an id may repeat)
        const auto entries = t.net.constraints();
        if (entries.empty()) break;
        std::vector<char> goes(entries.size(), 0);
        std::vector<araplus::ConstraintId> gone;
        for (unsigned k = in.flag() ? 1 + in.below(3) : 1; k > 0; --k) {
          const std::size_t i = in.below(static_cast<unsigned>(entries.size()));
          goes[i] = 1;
          gone.push_back(entries[i].id);
        }
        if (gone.size() == 1) {
          t.net.remove(gone[0]);
        } else {
          t.net.remove_all(gone);
        }
        for (std::size_t i = goes.size(); i-- > 0;) {
          if (goes[i]) t.kept.erase(t.kept.begin() + static_cast<std::ptrdiff_t>(i));
        }
        break;
      }
      case 6:
        t.net.set_fixed(ids[in.below(static_cast<unsigned>(ids.size()))], in.flag());
        break;
      default:
        copy = t;
        copy_bounds = fuzz::bounds(copy->net);
        break;
    }
    check_against_rebuild(t);
    if (copy) FUZZ_CHECK(fuzz::bounds(copy->net) == copy_bounds, "a copy followed its original");
  }
  if (copy) check_against_rebuild(*copy);
}

// --- Stns ----------------------------------------------------------------------------

__extension__ typedef __int128 Wide;  // no -Wpedantic warning: a GCC and clang type
constexpr Wide kInf = (Wide{1} << 120);

// `Bound` raw words, added as Bound does, without any limit.
Wide plus(Wide x, Wide y) {
  if (x >= kInf || y >= kInf) return kInf;
  return x + y - ((x | y) & 1);
}

// The closure of `edges` over `points` points (each with its own `x_q - x_p`
// bounds), or nothing on a negative cycle.
std::optional<std::vector<Wide>> floyd_warshall(const std::vector<araplus::Edge>& edges,
                                                std::size_t points) {
  std::vector<Wide> d(points * points, kInf);
  for (std::size_t i = 0; i < points; ++i) d[i * points + i] = araplus::kRawZero;
  for (const araplus::Edge& e : edges) {
    Wide& w = d[e.from.index() * points + e.to.index()];
    if (e.bound.is_finite() && e.bound.raw() < w) w = e.bound.raw();
  }
  for (std::size_t k = 0; k < points; ++k) {
    for (std::size_t i = 0; i < points; ++i) {
      for (std::size_t j = 0; j < points; ++j) {
        const Wide via = plus(d[i * points + k], d[k * points + j]);
        if (via < d[i * points + j]) d[i * points + j] = via;
      }
    }
  }
  for (std::size_t i = 0; i < points; ++i) {
    if (d[i * points + i] < araplus::kRawZero) return std::nullopt;
  }
  return d;
}

// What an Stn must be: its points and edges (the oracle's), and every distance.
struct StnState {
  std::size_t points = 1;
  std::vector<araplus::Edge> edges;
};

void check_stn(const araplus::Stn& stn, const StnState& s) {
  FUZZ_CHECK(stn.size() == s.points, "stn: the number of points");
  FUZZ_CHECK(stn.edges().size() == s.edges.size(), "stn: the number of edges");
  const auto d = floyd_warshall(s.edges, s.points);
  FUZZ_CHECK(d.has_value(), "stn: the kept edges are inconsistent");
  for (std::size_t i = 0; i < s.points; ++i) {
    for (std::size_t j = 0; j < s.points; ++j) {
      const Wide expected = (*d)[i * s.points + j];
      const Bound got = stn.distance(stn.point(i), stn.point(j));
      FUZZ_CHECK(expected >= kInf ? got.is_infinite() : Wide{got.raw()} == expected,
                 "stn: distance " + std::to_string(i) + "->" + std::to_string(j) + " is " +
                     got.to_string());
    }
  }
}

araplus::Edge edge(fuzz::Bytes& in, std::size_t points, std::uint32_t tag) {
  const auto p = [&] { return araplus::PointId::at(in.below(static_cast<unsigned>(points))); };
  const araplus::PointId from = p(), to = p();
  return {from, to, Bound::of(fuzz::number(in), in.flag()), tag};
}

void stns(fuzz::Bytes& in) {
  araplus::Stn stn;
  StnState state;
  std::vector<StnState> levels;  // the state at each open push
  std::uint32_t next_tag = 0;
  for (int step = 0; step < 32 && !in.empty(); ++step) {
    switch (in.below(8)) {
      case 0:
        if (state.points < 8) {
          stn.add_point();
          ++state.points;
        }
        break;
      case 1:
      case 2: {
        const bool batch = in.flag();
        std::vector<araplus::Edge> es;
        for (unsigned k = 1 + in.below(4); k > 0; --k)
          es.push_back(edge(in, state.points, next_tag));
        ++next_tag;
        std::vector<araplus::Edge> all = state.edges;
        all.insert(all.end(), es.begin(), es.end());
        const bool expect = floyd_warshall(all, state.points).has_value();
        araplus::Status s;
        try {
          s = batch ? stn.add_batch(es) : stn.add(es);
        } catch (const araplus::ExactRangeError&) {
          break;  // refused whole, checked below
        }
        FUZZ_CHECK(static_cast<bool>(s) == expect, "stn: consistency differs from the oracle");
        if (s) {
          state.edges = all;
        } else {
          FUZZ_CHECK(!s.conflict().empty(), "stn: a conflict without tags");
        }
        break;
      }
      case 3:
        if (!levels.empty() || state.edges.empty()) break;
        {
          const std::uint32_t tag =
              state.edges[in.below(static_cast<unsigned>(state.edges.size()))].tag;
          stn.remove(tag);
          std::erase_if(state.edges, [&](const araplus::Edge& e) { return e.tag == tag; });
        }
        break;
      case 4:
      case 5:
        stn.push_level();
        levels.push_back(state);
        break;
      case 6:
        if (levels.empty()) break;
        stn.pop_level();
        state = levels.back();
        levels.pop_back();
        break;
      default:
        if (levels.empty()) break;
        stn.commit_level();
        levels.pop_back();
        break;
    }
    FUZZ_CHECK(stn.levels() == levels.size(), "stn: the number of levels");
    check_stn(stn, state);
  }
  while (!levels.empty()) {
    stn.pop_level();
    state = levels.back();
    levels.pop_back();
    check_stn(stn, state);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  if (in.flag()) {
    stns(in);
  } else {
    networks(in);
  }
  return 0;
}
