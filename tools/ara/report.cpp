// SPDX-License-Identifier: MIT
#include "report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "araplus/explain.h"
#include "araplus/reader.h"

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
// read back here, in one place, so a program gets the parameters. Plain string
// search, not std::regex: a note may name every point of a large scene.
Json note_codes(const std::vector<std::string>& notes) {
  Json out = Json::array();
  for (const std::string& n : notes) {
    const std::string_view v = n;
    const bool on_axis = v.size() > 2 && (v[0] == 'x' || v[0] == 'y' || v[0] == 'z');
    const std::string axis = on_axis ? std::string(1, v[0]) : "";
    Json j = {{"code", "other"}};
    constexpr std::string_view kFramed = " axis: unbounded points framed to [";
    constexpr std::string_view kOffGrid = " axis: no placement on the 1e-6 grid";
    constexpr std::string_view kTies = "meeting with equality: ";
    constexpr std::string_view kUnattainable = ", not attainable";
    if (on_axis && v.substr(1).starts_with(kFramed)) {
      const std::size_t open = 1 + kFramed.size();
      const std::size_t close = v.find("]: ", open);
      const std::size_t comma = v.find(',', open);
      if (close != std::string_view::npos && comma < close) {
        j = {{"code", "framed"},
             {"axis", axis},
             {"frame", Json::array({decimal(n.substr(open, comma - open)),
                                    decimal(n.substr(comma + 1, close - comma - 1))})},
             {"points", names_of(n.substr(close + 3))}};
      }
    } else if (on_axis && v.substr(1).starts_with(kOffGrid)) {
      const std::size_t ties = v.find(kTies);
      j = {{"code", "off_grid"},
           {"axis", axis},
           {"tied", ties == std::string_view::npos ? "" : n.substr(ties + kTies.size())}};
    } else if (v.ends_with(kUnattainable)) {
      const std::size_t eq = v.find(" = ");
      const std::size_t is = v.find(" is the ", eq == std::string_view::npos ? 0 : eq);
      for (std::string_view bound : {"infimum", "supremum"}) {
        const std::string of = fmt::format(" is the {} of ", bound);
        if (eq == std::string_view::npos || is == std::string_view::npos || v.find(of, is) != is) {
          continue;
        }
        const std::size_t range = is + of.size();
        j = {{"code", "unattainable"},
             {"point", n.substr(0, eq)},
             {"value", decimal(n.substr(eq + 3, is - eq - 3))},
             {"bound", bound},
             {"range", n.substr(range, v.size() - kUnattainable.size() - range)}};
      }
    }
    j["text"] = n;
    out.push_back(std::move(j));
  }
  return out;
}

Problem read_input(const std::string& file, bool strict) {
  Problem p = read_problem_file(file, ReadOptions{.strict = strict});
  for (const Diagnostic& w : p.warnings) {
    const std::string line = w.to_string() + "\n";
    std::fputs(line.c_str(), stderr);
  }
  return p;
}

void require_dense(const Problem& p, const std::string& file, std::string_view command) {
  const std::size_t dims = static_cast<std::size_t>(p.dimensions);
  auto bytes = [&](std::size_t objects) {
    const double points = 2.0 * static_cast<double>(objects) + 1;
    return 2 * dims * points * points * sizeof(std::int64_t);
  };
  const double need = bytes(p.names.size());
  if (need <= static_cast<double>(kDenseBytes)) return;
  std::size_t most = 1;
  while (bytes(most * 2) <= static_cast<double>(kDenseBytes)) most *= 2;
  for (std::size_t step = most / 2; step > 0; step /= 2) {
    if (bytes(most + step) <= static_cast<double>(kDenseBytes)) most += step;
  }
  throw Error(fmt::format(
      "{}: {} needs {:.1f} GB of distance matrices for {} (at most 1 GiB, {} objects in {}-D); "
      "{}ara check answers scenes of any size",
      file, command, need / 1e9, count(p.names.size(), "object", "objects"), most, dims,
      command.starts_with("check") ? "without disjunctions, " : ""));
}

}  // namespace ara
