// SPDX-License-Identifier: MIT
#include "report.h"

#include <fmt/format.h>

#include <algorithm>
#include <regex>

#include "araplus/explain.h"

namespace ara {

using namespace araplus;

Conflict conflict_of(const Problem& p, const AddResult& r) {
  Conflict c;
  c.axis = r.conflict_axis();
  for (std::size_t i = 0; i < p.constraints.size(); ++i) {
    if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i])) {
      c.constraints.push_back(i);
    }
  }
  return c;
}

std::string count(std::size_t n, std::string_view thing, std::string_view things) {
  return fmt::format("{} {}", n, n == 1 ? thing : things);
}

std::string axis_text(int axis) { return std::string(1, axis_name(axis)); }

void add_conflict(Json& j, const Problem& p, const Conflict& c) {
  Json list = Json::array();
  for (std::size_t i : c.constraints) {
    const Constraint& k = p.constraints[i];
    list.push_back({{"line", k.source ? k.source->line : 0},
                    {"column", k.source ? k.source->column : 0},
                    {"text", k.source ? k.source->text : ""},
                    {"words", explain(k, p.names, p.dimensions)}});
  }
  j["conflict"] = std::move(list);
  j["conflict_axis"] = c.axis >= 0 ? Json(axis_text(c.axis)) : Json(nullptr);
}

std::string conflict_text(const Problem& p, const Conflict& c) {
  const std::string axis = c.axis >= 0 ? axis_text(c.axis) : "?";
  std::string out =
      c.constraints.size() == 1
          ? fmt::format("This constraint cannot hold (the contradiction is on the {} axis):\n",
                        axis)
          : fmt::format(
                "These {} constraints cannot all hold at once (the contradiction is on the {} "
                "axis):\n",
                c.constraints.size(), axis);
  for (std::size_t i : c.constraints) {
    const Constraint& k = p.constraints[i];
    out += fmt::format("  line {}: {}\n      {}\n", k.source ? k.source->line : 0,
                       k.source ? k.source->text : "", explain(k, p.names, p.dimensions));
  }
  return out;
}

std::string inconsistent(const std::string& file, bool json, const Problem& p, const Conflict& c) {
  if (json) {
    Json j = {{"consistent", false}, {"dimensions", p.dimensions}};
    add_conflict(j, p, c);
    return dump(j) + "\n";
  }
  return file + ": inconsistent.\n" + conflict_text(p, c);
}

namespace {

// A decimal of a note as a JSON number (the notes print exact decimals).
Json decimal(const std::string& s) {
  const auto f = parse_fixed(s);
  return f ? number(*f) : Json(s);
}

Json names_of(const std::string& list) {
  Json out = Json::array();
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(", ", at), list.size());
    if (comma > at) out.push_back(list.substr(at, comma - at));
    at = comma + 2;
  }
  return out;
}

}  // namespace

// The library states its notes as sentences (araplus::solve); their forms are
// read back here, in one place, so a program gets the parameters.
Json note_codes(const std::vector<std::string>& notes) {
  static const std::regex framed(
      R"(^([xyz]) axis: unbounded points framed to \[([^,]+),([^\]]+)\]: (.*)$)");
  static const std::regex unattainable(
      R"(^(\S+\.[xyz][-+]) = (\S+) is the (infimum|supremum) of (\S+), not attainable$)");
  static const std::regex off_grid(R"(^([xyz]) axis: no placement on the 1e-6 grid.*: (.*)$)");
  Json out = Json::array();
  for (const std::string& n : notes) {
    std::smatch m;
    Json j;
    if (std::regex_match(n, m, framed)) {
      j = {{"code", "framed"},
           {"axis", m[1].str()},
           {"frame", Json::array({decimal(m[2]), decimal(m[3])})},
           {"points", names_of(m[4])}};
    } else if (std::regex_match(n, m, unattainable)) {
      j = {{"code", "unattainable"},
           {"point", m[1].str()},
           {"value", decimal(m[2])},
           {"bound", m[3].str()},
           {"range", m[4].str()}};
    } else if (std::regex_match(n, m, off_grid)) {
      j = {{"code", "off_grid"}, {"axis", m[1].str()}, {"tied", m[2].str()}};
    } else {
      j = {{"code", "other"}};
    }
    j["text"] = n;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace ara
