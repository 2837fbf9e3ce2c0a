// SPDX-License-Identifier: MIT
// Fuzz target: the whole pipeline on small scenes. The input is read as `.ara`
// text; when it is not a problem, its bytes are decoded into a small random one.
// Then: check (lazy and on closed matrices), ranges, every placement method, describe,
// conflicts, recovery (against the reference enumeration), pictures, and every
// command's answer in text and JSON, with these invariants:
// - every placement the library calls exact satisfies every constraint, by the
//   independent evaluator of harness.h (exact Fixed arithmetic, strict kept
//   strict), and lies within the ranges of the network;
// - the closed matrices give the lazy answer: consistency, conflict, ranges;
// - a rejected addition leaves the network as it was (bounds before and after);
// - every conflict reported is inconsistent and irreducible;
// - every recovery's repaired problem is consistent and its placement satisfies it;
// - the commands' exit codes and JSON agree with the library.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/conflicts.h"
#include "araplus/describe.h"
#include "araplus/error.h"
#include "araplus/reader.h"
#include "araplus/recover.h"
#include "araplus/render.h"
#include "araplus/solve.h"
#include "commands.h"
#include "harness.h"

namespace {

using araplus::AddResult;
using araplus::Constraint;
using araplus::Network;
using araplus::Problem;
using araplus::Range;
using araplus::Side;

constexpr const char* kFile = "fuzz.ara";

std::vector<Constraint> pick(const Problem& p, const std::vector<std::size_t>& indices) {
  std::vector<Constraint> cs;
  for (std::size_t i : indices) cs.push_back(p.constraints[i]);
  return cs;
}

std::vector<std::size_t> indices_of(const AddResult& r) {
  std::vector<std::size_t> out;
  for (araplus::ConstraintId id : r.conflict()) out.push_back(id.value());
  return out;
}

// The closure of `r`: its ends closed.
Range closure(Range r) {
  r.lo.open = r.lo.infinite;
  r.hi.open = r.hi.infinite;
  return r;
}

// Every point of every box of `s` within the network's range (within its
// closure when `s` is not exact: then a point may sit on an open end).
void check_within(const Network& net, const araplus::Solution& s, const char* what) {
  FUZZ_CHECK(s.boxes.size() == net.object_count(), std::string(what) + ": a box per object");
  const auto range = [&](araplus::ObjectId o, int a, Side side) {
    return s.exact ? net.range(o, a, side) : closure(net.range(o, a, side));
  };
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    for (int a = 0; a < net.dimensions(); ++a) {
      const auto o = net.object(i);
      FUZZ_CHECK(fuzz::contains(range(o, a, Side::start), s.boxes[i].start[a]) &&
                     fuzz::contains(range(o, a, Side::end), s.boxes[i].end[a]),
                 std::string(what) + ": a point outside its range, object " + std::to_string(i));
    }
  }
}

void check_placements(const Problem& p, const Network& net) {
  for (araplus::Method m :
       {araplus::Method::lower, araplus::Method::upper, araplus::Method::centered}) {
    const araplus::Solution s = araplus::solve(net, m);
    const std::string what = "solve " + araplus::to_string(m);
    check_within(net, s, what.c_str());
    if (s.exact) {
      const std::string why = fuzz::first_violation(p.constraints, s.boxes, p.dimensions);
      FUZZ_CHECK(why.empty(), what + " called exact breaks " + why);
    }
    if (m == araplus::Method::centered) continue;
    // lower (upper): every point at the finite end of its range.
    for (std::size_t i = 0; i < net.object_count(); ++i) {
      for (int a = 0; a < net.dimensions(); ++a) {
        for (Side side : {Side::start, Side::end}) {
          const Range r = net.range(net.object(i), a, side);
          const araplus::Limit& end = m == araplus::Method::lower ? r.lo : r.hi;
          const araplus::Fixed v = side == Side::start ? s.boxes[i].start[a] : s.boxes[i].end[a];
          FUZZ_CHECK(end.infinite || end.value == v, what + ": a point not at its bound");
        }
      }
    }
  }
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    const araplus::Placement pl = araplus::instantiate(net, net.object(i));
    for (int a = 0; a < net.dimensions(); ++a) {
      FUZZ_CHECK(fuzz::contains(pl.region.lower[a], pl.centered.start[a]) &&
                     fuzz::contains(pl.region.upper[a], pl.centered.end[a]),
                 "instantiate: the centred box outside its region");
    }
  }
}

// Describe: the atom between every pair of exact objects, from their values.
void check_describe(const Network& net) {
  const auto value = [&](araplus::ObjectId o, int a, Side s) {
    return net.range(o, a, s).lo.value;
  };
  for (const araplus::PairRelation& r : araplus::describe(net)) {
    FUZZ_CHECK(net.is_exact(r.a) && net.is_exact(r.b), "describe: a pair not exactly known");
    for (int a = 0; a < net.dimensions(); ++a) {
      const araplus::Atom expected =
          fuzz::atom_of(value(r.a, a, Side::start), value(r.a, a, Side::end),
                        value(r.b, a, Side::start), value(r.b, a, Side::end));
      FUZZ_CHECK(r.atoms[a] == expected, "describe: a wrong atom");
    }
  }
}

// Adding the constraints one at a time: the same network as all at once when
// consistent; every refusal changes nothing and names an irreducible conflict.
void check_incremental(const Problem& p, const Network& whole, bool consistent) {
  Network net = p.network();
  std::vector<Constraint> kept;
  for (const Constraint& c : p.constraints) {
    const std::vector<Range> before = fuzz::bounds(net);
    const AddResult r = net.add(c);
    if (r) {
      kept.push_back(c);
      continue;
    }
    FUZZ_CHECK(!consistent, "add: a refusal in a consistent problem");
    FUZZ_CHECK(fuzz::bounds(net) == before, "add: a refused addition changed the bounds");
    FUZZ_CHECK(net.constraints().size() == kept.size(), "add: a refused addition was kept");
    std::vector<Constraint> conflict;
    for (const araplus::ConstraintEntry& e : r.conflicting()) conflict.push_back(e.constraint);
    fuzz::check_irreducible(p, conflict, "add");
  }
  if (consistent) {
    FUZZ_CHECK(fuzz::bounds(net) == fuzz::bounds(whole), "add one by one and add_all differ");
  }
  // In two batches: a refused second batch changes nothing either.
  Network halves = p.network();
  const auto middle = p.constraints.begin() + static_cast<std::ptrdiff_t>(p.constraints.size() / 2);
  if (!halves.add_all(std::span<const Constraint>(p.constraints.begin(), middle))) return;
  const std::vector<Range> before = fuzz::bounds(halves);
  const AddResult second = halves.add_all(std::span<const Constraint>(middle, p.constraints.end()));
  FUZZ_CHECK(static_cast<bool>(second) == consistent, "add_all in two batches: consistency");
  if (!second) {
    FUZZ_CHECK(fuzz::bounds(halves) == before, "add_all: a refused second batch changed bounds");
    std::vector<Constraint> conflict;
    for (const araplus::ConstraintEntry& e : second.conflicting()) conflict.push_back(e.constraint);
    fuzz::check_irreducible(p, conflict, "add_all second batch");
  }
}

void check_recovery(const Problem& p, bool consistent) {
  araplus::RecoverOptions options;
  const araplus::Culprits fast = araplus::find_culprits(p, options);
  const araplus::Culprits slow = araplus::find_culprits_reference(p, options);
  FUZZ_CHECK(fast.outcome == slow.outcome, "find_culprits and the reference differ in outcome");
  FUZZ_CHECK(fast.candidates.size() == slow.candidates.size(),
             "find_culprits and the reference differ in candidates");
  for (std::size_t k = 0; k < fast.candidates.size(); ++k) {
    FUZZ_CHECK(fast.candidates[k].remove == slow.candidates[k].remove &&
                   fast.candidates[k].rigidity == slow.candidates[k].rigidity,
               "find_culprits and the reference differ in candidate " + std::to_string(k));
  }
  FUZZ_CHECK(fast.chosen == slow.chosen, "find_culprits and the reference choose differently");
  using Outcome = araplus::Culprits::Outcome;
  FUZZ_CHECK((fast.outcome == Outcome::consistent) == consistent, "recover: wrong outcome");
  if (fast.outcome == Outcome::impossible) {
    fuzz::check_irreducible(p, pick(p, fast.conflict), "recover impossible");
  }
  for (const araplus::Candidate& c : fast.candidates) {
    FUZZ_CHECK(fuzz::consistent(p, araplus::without_at(p, c.remove)),
               "recover: a candidate set that does not restore consistency");
  }
  for (araplus::Place place : {araplus::Place::nearest, araplus::Place::centred}) {
    options.place = place;
    const araplus::Recovery rec = araplus::recommend_recovery(p, options);
    if (rec.search.outcome == Outcome::impossible) continue;
    const std::vector<Constraint> repaired = araplus::without_at(p, rec.search.culprits());
    FUZZ_CHECK(rec.moves.size() == rec.search.culprits().size(), "recover: a move per culprit");
    if (rec.solution.exact) {
      const std::string why = fuzz::first_violation(repaired, rec.solution.boxes, p.dimensions);
      FUZZ_CHECK(why.empty(), "recover " + std::string(araplus::to_string(place)) +
                                  ": the placement breaks the repaired " + why);
    }
    for (const araplus::Move& m : rec.moves) {
      const araplus::Box& b = rec.solution.boxes[m.object.index()];
      FUZZ_CHECK(b.start == m.to.start && b.end == m.to.end,
                 "recover: a culprit not placed at its move");
    }
  }
}

void check_conflicts(const Problem& p, const std::vector<std::size_t>& first) {
  const std::vector<araplus::ConflictAmount> all = araplus::find_conflicts(p);
  FUZZ_CHECK(!all.empty(), "find_conflicts: none in an inconsistent problem");
  FUZZ_CHECK(all.front().constraints == first, "find_conflicts: the first is not add_all's");
  std::vector<bool> used(p.constraints.size(), false);
  for (const araplus::ConflictAmount& c : all) {
    for (std::size_t i : c.constraints) {
      FUZZ_CHECK(!used[i], "find_conflicts: conflicts that share a constraint");
      used[i] = true;
    }
    fuzz::check_irreducible(p, pick(p, c.constraints), "find_conflicts");
  }
}

// The commands answer as the library does: exit codes, and JSON that parses.
// `variant` picks text or JSON and the recovery's placement and picture, so
// that each input runs each command once.
void check_commands(const Problem& p, bool consistent, unsigned variant) {
  std::string out;
  const bool json = variant & 1;
  const ara::Input in{kFile, json};
  const auto parses = [&] {
    if (json) FUZZ_CHECK(nlohmann::json::accept(out), "an answer that is not JSON");
  };
  FUZZ_CHECK(ara::check_answer(p, in, out) == (consistent ? 0 : 1), "check: exit code");
  if (json) {
    FUZZ_CHECK(nlohmann::json::parse(out).at("consistent") == consistent, "check --json");
  }
  for (const char* method : {"centered", "lower", "upper"}) {
    FUZZ_CHECK(ara::solve_answer(p, {in, method}, out) == (consistent ? 0 : 1), "solve: exit code");
    parses();
  }
  FUZZ_CHECK(ara::describe_answer(p, in, out) == (consistent ? 0 : 1), "describe: exit code");
  parses();
  ara::RecoverCommand rc{in, {}};
  rc.search.place = variant & 2 ? "centred" : "nearest";
  const int recovered = ara::recover_answer(p, rc, out);
  FUZZ_CHECK(recovered == 0 || recovered == 1, "recover: exit code");
  parses();
  ara::RenderOptions ro;
  ro.file = kFile;
  ro.output = "-";
  ro.solve = (variant >> 2) % 3 == 1;
  ro.recover = (variant >> 2) % 3 == 2;
  const int drawn = ara::render_answer(p, ro, out);
  FUZZ_CHECK(drawn == 0 || drawn == 1, "render: exit code");
  FUZZ_CHECK(out.starts_with("<svg") || out.starts_with("<?xml"), "render: not an SVG");
}

void run(const Problem& p, unsigned variant) {
  Network net = p.network();
  const std::vector<Range> fresh = fuzz::bounds(net);
  AddResult r;
  try {
    r = net.add_all(p.constraints);
  } catch (const araplus::Error&) {
    // Malformed or out of the exact range: refused, and nothing changed.
    FUZZ_CHECK(fuzz::bounds(net) == fresh && net.constraints().empty(),
               "add_all: a refusal by exception changed the network");
    return;
  }
  const bool consistent = static_cast<bool>(r);
  FUZZ_CHECK(r.ids().size() == p.constraints.size(), "add_all: an id per constraint");
  // The same batch on matrices closed from the start: the lazy answers must agree.
  Network closed = p.network();
  for (int a = 0; a < p.dimensions; ++a) (void)closed.axis(a);
  const AddResult rc = closed.add_all(p.constraints);
  FUZZ_CHECK(static_cast<bool>(rc) == consistent, "the closed matrices differ on consistency");
  try {
    if (consistent) {
      for (std::size_t i = 0; i < p.names.size(); ++i) {
        for (int a = 0; a < p.dimensions; ++a) {
          for (Side s : {Side::start, Side::end}) {
            FUZZ_CHECK(closed.range(p.id(i), a, s) == net.range(p.id(i), a, s),
                       "the closed matrices differ on a range");
          }
        }
      }
      check_placements(p, net);
      check_describe(net);
    } else {
      FUZZ_CHECK(fuzz::bounds(net) == fresh && net.constraints().empty(),
                 "add_all: a refused batch changed the network");
      FUZZ_CHECK(rc.conflict() == r.conflict() && rc.conflict_axis() == r.conflict_axis(),
                 "the closed matrices differ on the conflict");
      fuzz::check_irreducible(p, pick(p, indices_of(r)), "add_all");
      check_conflicts(p, indices_of(r));
    }
    check_incremental(p, net, consistent);
    check_recovery(p, consistent);
    araplus::Drawing d;
    d.problem = &p;
    d.network = consistent ? &net : nullptr;
    FUZZ_CHECK(!araplus::render_svg(d).empty(), "render_svg: nothing");
    check_commands(p, consistent, variant);
  } catch (const araplus::RangeError&) {
    // Placements and recovery may pass the exact range near the number limit
    // (documented); any other exception is a finding.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Problem p;
  try {
    p = araplus::read_problem(text, kFile);
  } catch (const araplus::ParseError&) {
    fuzz::Bytes in(data, size);
    p = fuzz::problem(in, 5, 8);
  }
  // Disjunctions take the search (search.h), checked against z3 by the oracle
  // test; this target's invariants are those of the convex path.
  if (!p.disjunctions.empty()) return 0;
  // Keep each run short: recovery enumerates subsets of the movable objects.
  if (p.names.size() > 8 || p.constraints.size() > 24) return 0;
  // FUZZ_PRINT=1: the problem as `.ara` text on standard error, to replay with `ara`.
  if (std::getenv("FUZZ_PRINT")) std::fprintf(stderr, "%s", fuzz::to_ara(p).c_str());
  unsigned variant = 0;  // a hash of the input
  for (std::size_t k = 0; k < size; ++k) variant = variant * 31 + data[k];
  run(p, variant);
  return 0;
}
