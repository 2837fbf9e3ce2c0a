// SPDX-License-Identifier: MIT
#include "scenario.h"

#include <fmt/format.h>

#include <variant>

#include "araplus/explain.h"
#include "report.h"

namespace ara {

using namespace araplus;

Decided decide(const Problem& p) {
  Decided d{search(p), std::nullopt};
  if (d.result.consistent) d.scenario = scenario_problem(p, d.result.scenario);
  return d;
}

std::string disjunct_text(const Disjunct& d, int dimensions) {
  std::string out = "<";
  for (int a = 0; a < dimensions; ++a) {
    out += a ? ", " : "";
    const AxisRelation& ar = d[a];
    out += ar.relation.to_string();
    if (ar.bounded) {
      for (int k = 0; k < info(ar.relation.atom()).slot_count; ++k) out += ar.slots[k].to_string();
    }
  }
  return out + ">";
}

namespace {

std::string disjunction_words(const Problem& p, const Disjunction& d) {
  std::string out = "one of these holds: ";
  for (std::size_t k = 0; k < d.disjuncts.size(); ++k) {
    out += fmt::format("{}({}) {}", k ? "; or " : "", k + 1,
                       explain(d.choose(k), p.names, p.dimensions));
  }
  return out;
}

const SourceLocation& where(const std::optional<SourceLocation>& s) {
  static const SourceLocation none{};
  return s ? *s : none;
}

// The same axis relations, bounds included (a chosen disjunct is a copy of one).
bool same(const Disjunct& x, const Disjunct& y) {
  for (int a = 0; a < kMaxDimensions; ++a) {
    if (x[a].relation != y[a].relation || x[a].bounded != y[a].bounded || x[a].slots != y[a].slots)
      return false;
  }
  return true;
}

}  // namespace

Json scenario_json(const Problem& p, std::span<const std::size_t> scenario) {
  Json list = Json::array();
  for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
    const Disjunction& d = p.disjunctions[j];
    const SourceLocation& at = where(d.source);
    list.push_back({{"line", at.line},
                    {"column", at.column},
                    {"text", at.text},
                    {"disjunct", scenario[j]},
                    {"relation", disjunct_text(d.disjuncts[scenario[j]], p.dimensions)}});
  }
  return list;
}

std::vector<std::size_t> chosen_disjuncts(const Problem& p, const Problem& scenario) {
  const std::size_t first = p.constraints.size();
  if (scenario.constraints.size() != first + p.disjunctions.size()) {
    throw Error("not a scenario of the problem: expected " +
                std::to_string(first + p.disjunctions.size()) + " constraints");
  }
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
    const Disjunction& d = p.disjunctions[j];
    const auto* chosen = std::get_if<BoxRelation>(&scenario.constraints[first + j].what);
    std::size_t k = 0;
    while (chosen && k < d.disjuncts.size() && !same(d.disjuncts[k], chosen->axes)) ++k;
    if (!chosen || k == d.disjuncts.size()) {
      throw Error("not a scenario of the problem: constraint " + std::to_string(first + j) +
                  " is no disjunct of disjunction " + std::to_string(j));
    }
    out.push_back(k);
  }
  return out;
}

bool consistent(const Problem& convex) {
  Network net = convex.network();
  return static_cast<bool>(net.add_all(convex.constraints));
}

std::optional<std::pair<Problem, Conflict>> convex_conflict(const Problem& p) {
  Problem convex = p;
  convex.disjunctions.clear();
  Network net = convex.network();
  const AddResult r = net.add_all(convex.constraints);
  if (r) return std::nullopt;
  Conflict c = conflict_of(convex, r);
  return std::pair{std::move(convex), std::move(c)};
}

std::vector<std::size_t> scenario_conflict(const Problem& p) {
  if (auto c = convex_conflict(p)) return c->second.constraints;
  std::vector<std::size_t> out;
  for (const ConstraintRef& c : irreducible_conflict(p)) {
    out.push_back(c.disjunctive ? p.constraints.size() + c.index : c.index);
  }
  return out;
}

Json search_json(const SearchStats& s) {
  return {{"nodes", s.nodes},     {"backtracks", s.backtracks}, {"backjumps", s.backjumps},
          {"nogoods", s.nogoods}, {"pruned", s.pruned},         {"path_pruned", s.path_pruned},
          {"forced", s.forced}};
}

std::string scenario_text(const Problem& p, const SearchResult& r) {
  return fmt::format(
             "Scenario found ({}; the disjunct chosen for each; {} by search):\n",
             count(p.disjunctions.size(), "disjunctive constraint", "disjunctive constraints"),
             count(r.stats.nodes, "decision", "decisions")) +
         scenario_lines(p, r.scenario);
}

std::string scenario_lines(const Problem& p, std::span<const std::size_t> scenario) {
  std::string out;
  for (std::size_t j = 0; j < p.disjunctions.size(); ++j) {
    const Disjunction& d = p.disjunctions[j];
    const SourceLocation& at = where(d.source);
    out +=
        fmt::format("  line {}: {}\n      chosen {} of {}: {}\n", at.line, at.text, scenario[j] + 1,
                    d.disjuncts.size(), disjunct_text(d.disjuncts[scenario[j]], p.dimensions));
  }
  return out;
}

std::string disjunctive_inconsistent(const std::string& file, bool json, const Problem& p,
                                     bool with_search) {
  SearchStats stats;
  const std::vector<ConstraintRef> conflict = irreducible_conflict(p, &stats);
  if (json) {
    Json list = Json::array();
    for (const ConstraintRef& c : conflict) {
      const auto& source =
          c.disjunctive ? p.disjunctions[c.index].source : p.constraints[c.index].source;
      const SourceLocation& at = where(source);
      list.push_back(
          {{"line", at.line},
           {"column", at.column},
           {"text", at.text},
           {"words", c.disjunctive ? disjunction_words(p, p.disjunctions[c.index])
                                   : explain(p.constraints[c.index], p.names, p.dimensions)}});
    }
    Json j = {{"consistent", false},
              {"dimensions", p.dimensions},
              {"conflict", std::move(list)},
              {"conflict_axis", nullptr}};
    if (with_search) j["search"] = search_json(stats);
    return dump(j) + "\n";
  }
  std::string out = file + ": inconsistent: no scenario of the disjunctive constraints is.\n";
  out += conflict.size() == 1
             ? std::string("This constraint cannot hold:\n")
             : fmt::format(
                   "These {} constraints cannot all hold at once, whichever disjuncts are "
                   "chosen:\n",
                   conflict.size());
  for (const ConstraintRef& c : conflict) {
    const auto& source =
        c.disjunctive ? p.disjunctions[c.index].source : p.constraints[c.index].source;
    const SourceLocation& at = where(source);
    out += fmt::format("  line {}: {}\n      {}\n", at.line, at.text,
                       c.disjunctive ? disjunction_words(p, p.disjunctions[c.index])
                                     : explain(p.constraints[c.index], p.names, p.dimensions));
  }
  return out;
}

void append_key(std::string& answer, const std::string& key, const Json& value) {
  const std::size_t close = answer.rfind('}');
  answer =
      answer.substr(0, close) + ", " + dump(Json(key)) + ": " + dump(value) + answer.substr(close);
}

}  // namespace ara
