// SPDX-License-Identifier: MIT
// `ara solve` and `ara describe` (docs/cli.md): placements of a consistent
// network, and the relations between the exactly placed objects.
#include "araplus/solve.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "araplus/describe.h"
#include "araplus/explain.h"
#include "araplus/reader.h"
#include "commands.h"
#include "report.h"
#include "scenario.h"

namespace ara {
namespace {

using namespace araplus;

Method method_named(const std::string& m) {
  if (m == "centered") return Method::centered;
  if (m == "lower") return Method::lower;
  if (m == "upper") return Method::upper;
  throw Error("unknown method " + m + ": expected centered, lower or upper");
}

std::size_t name_width(const Problem& p) {
  std::size_t width = 6;
  for (const auto& n : p.names) width = std::max(width, n.size());
  return width;
}

// `lower corner x [47,52] y (11,20]  upper corner x [51,59] y (15,27]`; in 1-D
// an interval has a start and an end: `start [47,52]  end [51,59]`.
std::string region_line(const Region& reg, int dims) {
  if (dims == 1) return fmt::format("start {}  end {}", text(reg.lower[0]), text(reg.upper[0]));
  std::string lower = "lower corner", upper = "upper corner";
  for (int a = 0; a < dims; ++a) {
    lower += fmt::format(" {} {}", axis_name(a), text(reg.lower[a]));
    upper += fmt::format(" {} {}", axis_name(a), text(reg.upper[a]));
  }
  return lower + "  " + upper;
}

// A problem with disjunctions: no scenario (the answer, exit 1, in `out`), or the
// scenario found, a problem of the convex kind, to answer on.
std::optional<Decided> with_scenario(const Problem& p, const std::string& file, bool json,
                                     std::string& out) {
  Decided d = decide(p);
  if (d.result.consistent) return d;
  Problem convex = p;
  convex.disjunctions.clear();
  Network net = convex.network();
  const AddResult r = net.add_all(convex.constraints);
  out = r ? disjunctive_inconsistent(file, json, p, false)
          : inconsistent(file, json, convex, conflict_of(convex, r));
  return std::nullopt;
}

// The most bytes describe's answer can take for the exactly placed objects
// `exact`: a line for every pair, the header and the list of names. Throws
// Error when that and the pairs' list would take more than kDenseBytes: the
// answer is quadratic in them, though the check is linear.
std::size_t require_pairs(const std::vector<std::string>& exact, int dims, bool json,
                          const std::string& file) {
  const double k = static_cast<double>(exact.size());
  double names = 0;
  for (const std::string& n : exact) names += static_cast<double>(n.size());
  const double pairs = k * (k - 1) / 2;
  // Each name is on k - 1 lines. Besides, a line's relation takes at most 4
  // bytes an axis, and its separators (or JSON's keys) the rest of 24 (64);
  // each pair's entry in the list about 24.
  const double text = (k - 1) * names + pairs * ((json ? 64.0 : 24.0) + 8.0 * dims) +
                      (names + 4 * k) + static_cast<double>(file.size()) + 256;
  const double need = text + pairs * 24;
  if (need > static_cast<double>(kDenseBytes)) {
    throw Error(fmt::format(
        "{}: describe would list {:.0f} pairs of {} exactly placed objects, {:.1f} GB (at most 1 "
        "GiB); ara check gives the bounds of every object",
        file, pairs, exact.size(), need / 1e9));
  }
  return static_cast<std::size_t>(text);
}

}  // namespace

int solve(const SolveOptions& o, std::string& out) {
  method_named(o.method);  // a bad method is refused before the file is read
  return solve_answer(read_input(o.in.file, o.in.strict), o, out);
}

int solve_answer(const Problem& p, const SolveOptions& o, std::string& out) {
  const Method method = method_named(o.method);
  if (!p.disjunctions.empty()) {
    require_dense(p, o.in.file, "solve");  // the search closes each axis
    const std::optional<Decided> d = with_scenario(p, o.in.file, o.in.json, out);
    if (!d) return 1;
    const int status = solve_answer(*d->scenario, o, out);
    if (o.in.json) {
      append_key(out, "scenario", scenario_json(p, d->result.scenario));
      append_key(out, "search", search_json(d->result.stats));
    } else {
      const std::size_t first = out.find('\n') + 1;
      out = out.substr(0, first) + scenario_text(p, d->result) + out.substr(first);
    }
    return status;
  }
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  if (!r) {
    out = inconsistent(o.in.file, o.in.json, p, conflict_of(p, r));
    return 1;
  }
  // Large sparse axes are solved on their edges; only a matrix is bounded.
  for (int a = 0; a < net.dimensions(); ++a) {
    if (!solves_on_edges(net, a)) require_dense(p, o.in.file, "solve");
  }
  const Solution sol = araplus::solve(net, method);
  const int dims = p.dimensions;
  std::vector<std::size_t> loose;  // not exactly known: their admissible region is shown
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (!net.is_exact(p.id(i))) loose.push_back(i);
  }
  if (o.in.json) {
    Json placement = Json::object(), regions = Json::object(), opens = Json::object();
    for (std::size_t i = 0; i < p.names.size(); ++i)
      placement[p.names[i]] = box(sol.boxes[i], dims);
    for (std::size_t i : loose) {
      const Region reg = region(net, p.id(i));
      regions[p.names[i]] = region(reg, dims);
      opens[p.names[i]] = region_open(reg, dims);
    }
    out = dump({{"consistent", true},
                {"dimensions", dims},
                {"method", to_string(method)},
                {"exact", sol.exact},
                {"placement", std::move(placement)},
                {"regions", std::move(regions)},
                {"regions_open", std::move(opens)},
                {"notes", sol.notes},
                {"note_codes", note_codes(sol.notes)}}) +
          "\n";
    return 0;
  }
  const char* what = method == Method::centered ? "centred placement (the paper's Section V)"
                     : method == Method::lower  ? "lower-bound placement"
                                                : "upper-bound placement";
  out = fmt::format("{}: consistent; {} of {}, {}-D{}:\n", o.in.file, what,
                    count(p.names.size(), "object", "objects"), dims,
                    sol.exact ? "" : " (NOT EXACT: see below)");
  const std::size_t width = name_width(p);
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    std::string line = fmt::format("  {:<{}}", p.names[i], width);
    const Box& b = sol.boxes[i];
    for (Side s : {Side::start, Side::end}) {
      for (int a = 0; a < dims; ++a) {
        line += fmt::format("  {} {:<10}", point_key(a, s),
                            text(s == Side::start ? b.start[a] : b.end[a]));
      }
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out += line + "\n";
  }
  if (!loose.empty()) {
    out += dims == 1 ? "Admissible interval of each object not exactly known (start and end "
                       "ranges):\n"
                     : "Admissible region of each object not exactly known (corner ranges):\n";
  }
  for (std::size_t i : loose) {
    out +=
        fmt::format("  {:<{}}  {}\n", p.names[i], width, region_line(region(net, p.id(i)), dims));
  }
  if (!sol.exact) {
    out +=
        "This placement is not exact: it sits on bounds that the constraints do not let it "
        "touch, so some strict constraint holds only with equality:\n";
  } else if (!sol.notes.empty()) {
    out += "Notes:\n";
  }
  for (const auto& n : sol.notes) out += "  " + n + "\n";
  return 0;
}

int describe(const Input& in, std::string& out) {
  return describe_answer(read_input(in.file, in.strict), in, out);
}

int describe_answer(const Problem& p, const Input& in, std::string& out) {
  if (!p.disjunctions.empty()) {
    require_dense(p, in.file, "describe");  // the search closes each axis
    const std::optional<Decided> d = with_scenario(p, in.file, in.json, out);
    return d ? describe_answer(*d->scenario, in, out) : 1;
  }
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  if (!r) {
    out = inconsistent(in.file, in.json, p, conflict_of(p, r));
    return 1;
  }
  std::vector<std::string> exact;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (net.is_exact(p.id(i))) exact.push_back(p.names[i]);
  }
  const std::size_t most = require_pairs(exact, p.dimensions, in.json, in.file);
  const std::vector<PairRelation> rels = araplus::describe(net);
  out.clear();
  out.reserve(most);  // grown once, not doubled on the way
  if (in.json) {
    // The relations, the last key, written one at a time: a tree of them took
    // about 540 bytes a pair, ten times their text.
    out += dump({{"consistent", true}, {"dimensions", p.dimensions}, {"exact", exact}});
    out.pop_back();  // the closing brace
    out += ", \"relations\": [";
    for (std::size_t i = 0; i < rels.size(); ++i) {
      if (i > 0) out += ", ";
      out += dump({{"a", p.names[rels[i].a.index()]},
                   {"b", p.names[rels[i].b.index()]},
                   {"relation", to_string(rels[i], p.dimensions)}});
    }
    out += "]}\n";
    return 0;
  }
  if (p.dimensions != 2) out += fmt::format("dimensions {}\n", p.dimensions);
  out += fmt::format("# {}: the atomic relations between the {} exactly placed object{}\n", in.file,
                     exact.size(), exact.size() == 1 ? "" : "s");
  for (const PairRelation& rel : rels) {
    out += fmt::format("{} {} {}\n", p.names[rel.a.index()], to_string(rel, p.dimensions),
                       p.names[rel.b.index()]);
  }
  return 0;
}

}  // namespace ara
