// SPDX-License-Identifier: MIT
// `ara recover FILE [--json] [--rigidity pairwise|reference] [--grid G]`: the
// culprit search of the paper's Section VI and where to put the objects to move.
#include "araplus/recover.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <variant>

#include "araplus/explain.h"
#include "araplus/reader.h"
#include "araplus/search.h"
#include "commands.h"
#include "report.h"
#include "scenario.h"

namespace ara {

using namespace araplus;

RecoverOptions recover_options(const SearchOptions& o) {
  RecoverOptions r;
  r.rigidity = parse_rigidity(o.rigidity);
  if (!o.grid.empty()) r.grid = nonnegative_option("--grid", o.grid);
  r.place = parse_place(o.place);
  r.max_candidates = whole_option("--max-candidates", o.max_candidates);
  r.timeout =
      std::chrono::milliseconds(nonnegative_option("--timeout", o.timeout).millionths() / 1000);
  return r;
}

namespace {

std::string list(const Problem& p, std::span<const ObjectId> objects) {
  std::string s;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == objects.size() ? " and " : ", ") + p.names[objects[i].index()];
  }
  return s;
}

Json names(const Problem& p, std::span<const ObjectId> objects) {
  Json j = Json::array();
  for (ObjectId o : objects) j.push_back(p.names[o.index()]);
  return j;
}

// `lower corner x- [61,74], y- [5,19]; upper corner x+ [65,82], y+ [23,43]`; in
// 1-D `start x- [61,74]; end x+ [65,82]`.
std::string region_text(const Region& r, int dims) {
  std::string lower, upper;
  for (int a = 0; a < dims; ++a) {
    lower += fmt::format("{}{} {}", a ? ", " : "", point_key(a, Side::start), text(r.lower[a]));
    upper += fmt::format("{}{} {}", a ? ", " : "", point_key(a, Side::end), text(r.upper[a]));
  }
  if (dims == 1) return "start " + lower + "; end " + upper;
  return "lower corner " + lower + "; upper corner " + upper;
}

// `x [40,46], y [10,29]` for an exact observation (Move::observed); the window
// of every point otherwise: `x- [38,42], x+ [44,48], y- ...` (never its middle).
std::string observed_text(const Region& at, int dims) {
  bool exact = true;
  for (int a = 0; a < dims; ++a)
    exact = exact && only_value(at.lower[a]) && only_value(at.upper[a]);
  std::string s;
  for (int a = 0; a < dims; ++a) {
    s += a ? ", " : "";
    s += exact ? fmt::format("{} [{},{}]", axis_name(a), *only_value(at.lower[a]),
                             *only_value(at.upper[a]))
               : fmt::format("{} {}, {} {}", point_key(a, Side::start), text(at.lower[a]),
                             point_key(a, Side::end), text(at.upper[a]));
  }
  return s;
}

// `x- +21, x+ +21, y- 0, y+ 0`: how far each point moves from its observation.
std::string shift_text(const Box& shift, int dims) {
  std::string s;
  for (int a = 0; a < dims; ++a) {
    for (Side side : {Side::start, Side::end}) {
      const Fixed v = side == Side::start ? shift.start[a] : shift.end[a];
      s += fmt::format("{}{} {}{}", s.empty() ? "" : ", ", point_key(a, side),
                       v > Fixed() ? "+" : "", text(v));
    }
  }
  return s;
}

Conflict conflict_of(const Culprits& c) { return {c.conflict, c.conflict_axis}; }

std::string conflict_story(const Problem& p, const Culprits& c) {
  std::string out = conflict_text(p, conflict_of(c));
  // In short: which observations clash with which rules.
  std::vector<ObjectId> observed;
  std::vector<int> rules;
  for (std::size_t i : c.conflict) {
    const Constraint& k = p.constraints[i];
    if (const auto* a = std::get_if<AtConstraint>(&k.what)) {
      if (std::find(observed.begin(), observed.end(), a->object) == observed.end()) {
        observed.push_back(a->object);
      }
    } else {
      rules.push_back(k.source ? k.source->line : 0);
    }
  }
  if (!observed.empty() && !rules.empty()) {
    const std::size_t n = observed.size();
    out += fmt::format("In short: the observation{} of {} {} hold with the rule{} {}.\n",
                       n == 1 ? "" : "s", list(p, observed),
                       n == 1   ? "cannot"
                       : n == 2 ? "cannot both"
                                : "cannot all",
                       rules.size() == 1 ? " of line" : "s of lines", fmt::join(rules, ", "));
  }
  return out;
}

// What the recovery puts where: the culprits (Recovery::moves), then the objects
// the repaired network still leaves loose, placed by the same centred solution;
// and whether the scene with all of them placed exactly is consistent.
struct Placed {
  std::vector<ObjectId> loose;
  bool consistent = true;
};

// Pinned as difference edges on each axis rather than as `At` constraints: a
// centred box may frame an unbounded end beyond the format's 1e9, which an `At`
// would refuse, while the exact range of the network holds it.
Placed place(const Problem& p, const Recovery& r) {
  Placed out;
  std::vector<Stn> axes;
  for (int a = 0; a < p.dimensions; ++a) axes.push_back(r.repaired.axis(a));
  auto pin = [&](ObjectId o, const Box& b) {
    for (int a = 0; a < p.dimensions; ++a) {
      const PointId origin = axes[a].origin();
      std::vector<Edge> edges;
      for (Side side : {Side::start, Side::end}) {
        const PointId x = endpoint(o, side);
        const Fixed v = side == Side::start ? b.start[a] : b.end[a];
        edges.push_back(Edge{origin, x, Bound::le(v), kInternal});
        edges.push_back(Edge{x, origin, Bound::le(-v), kInternal});
      }
      if (!axes[a].add(edges)) return false;
    }
    return true;
  };
  auto exact = [&](ObjectId o) {
    for (int a = 0; a < p.dimensions; ++a) {
      for (Side side : {Side::start, Side::end}) {
        if (!only_value(axes[a].range(endpoint(o, side)))) return false;
      }
    }
    return true;
  };
  for (const Move& m : r.moves) out.consistent = out.consistent && pin(m.object, m.to);
  for (std::size_t i = 0; i < p.names.size() && out.consistent; ++i) {
    if (!exact(p.id(i))) out.loose.push_back(p.id(i));
  }
  for (ObjectId l : out.loose) {
    out.consistent = out.consistent && pin(l, r.solution.boxes[l.index()]);
  }
  return out;
}

std::vector<ObjectId> fixed_objects(const Problem& p) {
  std::vector<ObjectId> fixed;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (p.fixed[i]) fixed.push_back(p.id(i));
  }
  return fixed;
}

std::string json_answer(const Problem& p, const Recovery& r) {
  const Culprits& c = r.search;
  const int dims = p.dimensions;
  Json j = {{"consistent", c.outcome == Culprits::Outcome::consistent},
            {"dimensions", dims},
            {"culprits", names(p, c.culprits())}};
  if (c.outcome != Culprits::Outcome::consistent) {
    Json candidates = Json::array();
    for (const Candidate& k : c.candidates) {
      candidates.push_back({{"remove", names(p, k.remove)}, {"rigidity", k.rigidity}});
    }
    j["candidates"] = std::move(candidates);
  }
  if (c.outcome == Culprits::Outcome::recovered) {
    Json placement = Json::object();
    for (const Move& m : r.moves) placement[p.names[m.object.index()]] = box(m.to, dims);
    j["placement"] = std::move(placement);
  }
  if (c.outcome == Culprits::Outcome::consistent) return dump(j) + "\n";
  add_conflict(j, p, conflict_of(c));
  j["movable"] = names(p, c.movable);
  j["fixed"] = names(p, fixed_objects(p));
  if (c.outcome == Culprits::Outcome::recovered) {
    j["chosen"] = c.candidates.empty() ? Json(nullptr) : Json(c.chosen);
    Json moves = Json::array();
    for (const Move& m : r.moves) {
      Json move = {{"object", p.names[m.object.index()]}};
      move["observed"] = region(m.observed, dims);
      move["observed_open"] = region_open(m.observed, dims);
      move["to"] = box(m.to, dims);
      move["shift"] = box(m.shift, dims);
      move["displacement"] = number(m.displacement);
      move["size_kept"] = m.size_kept;
      move["region"] = region(m.region, dims);
      move["region_open"] = region_open(m.region, dims);
      moves.push_back(std::move(move));
    }
    j["moves"] = std::move(moves);
    const Placed placed = place(p, r);
    Json loose = Json::object();
    for (ObjectId l : placed.loose)
      loose[p.names[l.index()]] = box(r.solution.boxes[l.index()], dims);
    j["loose"] = std::move(loose);
    j["notes"] = r.solution.notes;
    j["note_codes"] = note_codes(r.solution.notes);
    j["placed_consistent"] = placed.consistent;
    j["place"] = std::string(to_string(r.place));
    j["displacement"] = number(r.displacement);
    Json groups = Json::array();
    for (const CulpritGroup& g : c.groups) {
      Json sets = Json::array();
      for (const Candidate& k : g.candidates) {
        sets.push_back({{"remove", names(p, k.remove)}, {"rigidity", k.rigidity}});
      }
      groups.push_back({{"objects", names(p, g.objects)},
                        {"candidates", std::move(sets)},
                        {"chosen", g.chosen}});
    }
    j["groups"] = std::move(groups);
    j["candidate_count"] = c.candidate_count();
  }
  return dump(j) + "\n";
}

std::string text_answer(const std::string& file, const Problem& p, const Recovery& r,
                        const RecoverOptions& options) {
  const Culprits& c = r.search;
  if (c.outcome == Culprits::Outcome::consistent) {
    return file + ": consistent as observed; nothing needs to move.\n";
  }
  std::string out = file + ": inconsistent.\n";
  if (c.outcome == Culprits::Outcome::impossible) {
    out += fmt::format(
        "No recovery exists: even without the observations of the movable objects{}, the rest "
        "conflicts.\n",
        c.movable.empty() ? " (there are none)" : " (" + list(p, c.movable) + ")");
    return out + conflict_story(p, c);
  }
  out += conflict_story(p, c);

  const std::span<const ObjectId> culprits = c.culprits();
  const std::size_t k = culprits.size();
  const std::vector<ObjectId> fixed = fixed_objects(p);
  out += "\nObserved objects that may be moved: " + list(p, c.movable);
  if (!fixed.empty()) {
    out += fmt::format(" ({} {} fixed)", list(p, fixed), fixed.size() == 1 ? "is" : "are");
  }
  out += ".\n";
  std::string how = fmt::format("{} rigidity", to_string(options.rigidity));
  if (const auto g = grid_text(options.grid))
    how += fmt::format(", strict x < y read as x + {} <= y", *g);
  auto sets = [&](const std::vector<Candidate>& cs, std::size_t chosen, const char* indent) {
    std::size_t width = 0;
    for (const Candidate& cand : cs) width = std::max(width, list(p, cand.remove).size());
    for (std::size_t i = 0; i < cs.size(); ++i) {
      out += fmt::format("{}remove {:<{}}  rigidity {:.6f}{}\n", indent, list(p, cs[i].remove),
                         width, cs[i].rigidity, i == chosen ? "   <- chosen" : "");
    }
  };
  if (!c.candidates.empty()) {
    out += fmt::format(
        "Culprit sets of the least size, {}, that restore consistency, each with the\n"
        "rigidity of the network without it (the least rigid is chosen; {}):\n",
        k, how);
    sets(c.candidates, c.chosen, "  ");
  } else {
    out += fmt::format(
        "Culprit sets of the least size, {}, that restore consistency: {}, one set of each of\n"
        "{} independent groups, united (more than --max-candidates {}, so not listed). Each\n"
        "group's sets, with the rigidity of the network without the set and without the\n"
        "other groups' observations (the least rigid of each is chosen; {}):\n",
        k, c.candidate_count(), c.groups.size(), options.max_candidates, how);
    for (std::size_t g = 0; g < c.groups.size(); ++g) {
      out += fmt::format("  group {} ({}):\n", g + 1, list(p, c.groups[g].objects));
      sets(c.groups[g].candidates, c.groups[g].chosen, "    ");
    }
  }
  out += fmt::format("\nRecovery: move {}", list(p, culprits));
  out += r.place == Place::nearest
             ? fmt::format(" by the least displacement, {} (the largest shift of a {}).\n",
                           text(r.displacement), p.dimensions == 1 ? "start or end" : "corner")
             : std::string(" to the centred solution (Section V).\n");
  std::size_t nw = 0;
  for (const auto& n : p.names) nw = std::max(nw, n.size());
  const std::string pad(nw + 2, ' ');
  for (const Move& m : r.moves) {
    out += fmt::format("  {:<{}}  observed at {}\n", p.names[m.object.index()], nw,
                       observed_text(m.observed, p.dimensions));
    out += fmt::format("  {}put it at   {}\n", pad, box_text(m.to, p.dimensions));
    out += fmt::format(
        "  {}moved by    {} ({}); {}\n", pad, text(m.displacement),
        shift_text(m.shift, p.dimensions),
        m.size_kept ? "size kept" : "size changed: the knowledge does not admit the observed one");
    out += fmt::format("  {}admissible: {}\n", pad, region_text(m.region, p.dimensions));
  }
  const Placed placed = place(p, r);
  if (!placed.loose.empty()) {
    out += r.place == Place::nearest
               ? "Then place the objects that are still loose (centred around the moved ones):\n"
               : "Then place the objects that are still loose (the same centred solution):\n";
    for (ObjectId l : placed.loose) {
      out += fmt::format("  {:<{}}  at {}\n", p.names[l.index()], nw,
                         box_text(r.solution.boxes[l.index()], p.dimensions));
    }
  }
  for (const std::string& note : r.solution.notes) out += "Note: " + note + "\n";
  std::vector<ObjectId> all(culprits.begin(), culprits.end());
  all.insert(all.end(), placed.loose.begin(), placed.loose.end());
  out += fmt::format(
      "Check: without the observation{} of {}, and with {} placed there, the scene is {}\n",
      k == 1 ? "" : "s", list(p, culprits), list(p, all),
      placed.consistent ? "consistent." : "NOT consistent (the placement sits on an open bound).");
  return out;
}

}  // namespace

int recover(const RecoverCommand& o, std::string& out) {
  recover_options(o.search);  // bad options are refused before the file is read
  return recover_answer(read_input(o.in.file, o.in.strict), o, out);
}

int recover_answer(const Problem& p, const RecoverCommand& o, std::string& out) {
  require_dense(p, o.in.file, "recover");
  if (!p.disjunctions.empty()) {
    // Each consistency test is a search: the recovery of the scenario found
    // for the first culprit set that restores one (search.h), said by line.
    const Problem taken = recovery_scenario(p);
    const int status = recover_answer(taken, o, out);
    const std::vector<std::size_t> chosen = chosen_disjuncts(p, taken);
    if (o.in.json) {
      append_key(out, "scenario", scenario_json(p, chosen));
    } else {
      const std::size_t first = out.find('\n') + 1;
      out = out.substr(0, first) +
            fmt::format(
                "{} ({}; the disjunct chosen for each):\n",
                consistent(taken) ? "Scenario found" : "Recovery taken on this scenario",
                count(p.disjunctions.size(), "disjunctive constraint", "disjunctive constraints")) +
            scenario_lines(p, chosen) + out.substr(first);
    }
    return status;
  }
  const RecoverOptions options = recover_options(o.search);
  const Recovery r = recommend_recovery(p, options);
  out = o.in.json ? json_answer(p, r) : text_answer(o.in.file, p, r, options);
  return r.search.outcome == Culprits::Outcome::impossible ? 1 : 0;
}

}  // namespace ara
