// SPDX-License-Identifier: MIT
// `ara check FILE [--json]`: is the network consistent; the admissible range of
// every point, or the conflict.
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "araplus/conflicts.h"
#include "araplus/reader.h"
#include "araplus/search.h"
#include "commands.h"
#include "report.h"
#include "scenario.h"

namespace ara {

using namespace araplus;

namespace {

// `--conflicts K`: a whole number, at least 1; nothing for all.
std::size_t conflict_limit(const std::string& k) {
  if (k.empty()) return 0;
  const auto v = whole_number(k);
  if (!v || *v < 1)
    throw Error("invalid --conflicts " + k + ": expected a whole number, at least 1");
  return *v;
}

// The bound the words name: its constraint's place, and how much it alone is short.
Json blamed_json(const Problem& p, const ConflictBound& b) {
  const Constraint& c = p.constraints[b.constraint];
  return {{"line", c.source ? c.source->line : 0},
          {"column", c.source ? c.source->column : 0},
          {"shortfall", number(b.shortfall)}};
}

// What `check` answers for an inconsistent problem: what solve and describe
// answer (the first conflict), then every disjoint conflict with its amount.
std::string inconsistent_check(const Input& in, const Problem& p, const Conflict& first) {
  const std::size_t limit = conflict_limit(in.conflicts);
  const std::vector<ConflictAmount> all =
      find_conflicts(p, first.constraints, first.axis, ConflictOptions{limit, Fixed()});
  if (in.json) {
    Json j = {{"consistent", false}, {"dimensions", p.dimensions}};
    add_conflict(j, p, first);
    Json list = Json::array();
    for (const ConflictAmount& c : all) {
      Json one = Json::object();
      add_conflict(one, p, Conflict{c.constraints, c.axis});
      Json entry = {{"constraints", one["conflict"]},     {"axis", axis_text(c.axis)},
                    {"amount", number(c.amount)},         {"amount_strict", c.strict},
                    {"blamed", blamed_json(p, c.blamed)}, {"words", c.words}};
      list.push_back(std::move(entry));
    }
    j["conflicts"] = std::move(list);
    return dump(j) + "\n";
  }
  std::string out = in.file + ": inconsistent.\n" + conflict_text(p, first);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) {
      out += fmt::format("Conflict {} of {}, disjoint from the ones above:\n", i + 1, all.size());
      out += conflict_text(p, Conflict{all[i].constraints, all[i].axis});
    }
    out += fmt::format("By how much: {}.\n", all[i].words);
  }
  if (all.size() > 1 || limit != 0) {
    out += fmt::format(
        "{} found{}.\n", count(all.size(), "disjoint conflict", "disjoint conflicts"),
        limit != 0 && all.size() == limit ? fmt::format(" (at most {} asked)", limit) : "");
  }
  return out;
}

}  // namespace

namespace {

// `--hull`: every point's range over all scenarios, as JSON `hull` and
// `hull_open` or as a table after the answer. `convex`: the network of a
// problem without disjunctions, whose ranges are the hull.
void add_hull(const Problem& p, const Input& in, std::string& out,
              const Network* convex = nullptr) {
  std::vector<BoxRanges> h;
  if (convex) {  // one scenario: the ranges themselves
    const Network& net = *convex;
    h.resize(p.names.size());
    for (std::size_t o = 0; o < p.names.size(); ++o) {
      for (int a = 0; a < p.dimensions; ++a) {
        h[o][a] = {net.range(p.id(o), a, Side::start), net.range(p.id(o), a, Side::end)};
      }
    }
  } else {
    h = hull(p);
  }
  if (in.json) {
    Json ranges = Json::object(), opens = Json::object();
    for (std::size_t o = 0; o < p.names.size(); ++o) {
      Json points = Json::object(), open_ends = Json::object();
      for (int a = 0; a < p.dimensions; ++a) {
        for (int s = 0; s < 2; ++s) {
          const Side side = s == 0 ? Side::start : Side::end;
          points[point_key(a, side)] = range(h[o][a][s]);
          open_ends[point_key(a, side)] = open(h[o][a][s]);
        }
      }
      ranges[p.names[o]] = std::move(points);
      opens[p.names[o]] = std::move(open_ends);
    }
    append_key(out, "hull", ranges);
    append_key(out, "hull_open", opens);
    return;
  }
  out += "Range of every point over all scenarios (--hull):\n";
  std::size_t width = 6;
  for (const auto& n : p.names) width = std::max(width, n.size());
  for (std::size_t o = 0; o < p.names.size(); ++o) {
    std::string line = fmt::format("  {:<{}}", p.names[o], width);
    for (int a = 0; a < p.dimensions; ++a) {
      for (int s = 0; s < 2; ++s) {
        line += fmt::format("  {} {:<14}", point_key(a, s == 0 ? Side::start : Side::end),
                            text(h[o][a][s]));
      }
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out += line + "\n";
  }
}

}  // namespace

int disjunctive_check(const Problem& p, const Input& in, std::string& out) {
  Decided d = decide(p);
  if (!d.result.consistent) {
    if (auto c = convex_conflict(p)) {
      out = inconsistent_check(in, c->first, c->second);
    } else {
      out = disjunctive_inconsistent(in.file, in.json, p, true);
    }
    return 1;
  }
  Input plain = in;
  plain.hull = false;
  const int status = check_answer(std::move(*d.scenario), plain, out);
  if (in.json) {
    append_key(out, "scenario", scenario_json(p, d.result.scenario));
    append_key(out, "search", search_json(d.result.stats));
  } else {
    const std::string ranges = "Admissible range of every point:\n";
    const std::size_t at = out.find(ranges);
    out = out.substr(0, at) + scenario_text(p, d.result) +
          "Admissible range of every point in this scenario:\n" + out.substr(at + ranges.size());
  }
  if (in.hull) add_hull(p, in, out);
  return status;
}

int check(const Input& in, std::string& out) {
  conflict_limit(in.conflicts);  // a bad --conflicts is an error, before the file is read
  return check_answer(read_input(in.file, in.strict), in, out);
}

int check_answer(Problem p, const Input& in, std::string& out) {
  conflict_limit(in.conflicts);
  if (!p.disjunctions.empty()) {
    require_dense(p, in.file, "check with disjunctions");  // the search closes each axis
    return disjunctive_check(p, in, out);
  }
  // Consistency, conflicts and bounds against the origin: the network answers
  // them from potentials, without closing any matrix. It takes the problem's
  // constraints over (a refusal leaves them where they were).
  Network net = p.network();
  std::vector<Constraint> taken = std::move(p.constraints);
  const AddResult r = net.add_all(std::move(taken));
  if (!r) {
    p.constraints = std::move(taken);
    out = inconsistent_check(in, p, conflict_of(p, r));
    return 1;
  }
  auto range_of = [&](std::size_t i, int a, Side s) { return net.range(p.id(i), a, s); };
  if (in.json) {
    Json objects = Json::object(), opens = Json::object();
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      Json points = Json::object(), open_ends = Json::object();
      for (int a = 0; a < p.dimensions; ++a) {
        for (Side s : {Side::start, Side::end}) {
          const Range r = range_of(i, a, s);
          points[point_key(a, s)] = range(r);
          open_ends[point_key(a, s)] = open(r);
        }
      }
      append(objects, p.names[i], std::move(points));
      append(opens, p.names[i], std::move(open_ends));
    }
    out = dump({{"consistent", true},
                {"dimensions", p.dimensions},
                {"objects", std::move(objects)},
                {"objects_open", std::move(opens)}}) +
          "\n";
    if (in.hull) add_hull(p, in, out, &net);
    return 0;
  }
  out = fmt::format("{}: consistent ({}, {}, {}-D).\nAdmissible range of every point:\n", in.file,
                    count(p.names.size(), "object", "objects"),
                    count(net.constraints().size(), "constraint", "constraints"), p.dimensions);
  std::size_t width = 6;
  for (const auto& n : p.names) width = std::max(width, n.size());
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    std::string line = fmt::format("  {:<{}}", p.names[i], width);
    for (int a = 0; a < p.dimensions; ++a) {
      for (Side s : {Side::start, Side::end}) {
        line += fmt::format("  {} {:<14}", point_key(a, s), text(range_of(i, a, s)));
      }
    }
    line.erase(line.find_last_not_of(' ') + 1);  // no trailing blanks
    out += line + "\n";
  }
  if (in.hull) add_hull(p, in, out, &net);
  return 0;
}

}  // namespace ara
