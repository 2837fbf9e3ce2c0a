// SPDX-License-Identifier: MIT
// `ara check FILE [--json]`: is the network consistent; the admissible range of
// every point, or the conflict.
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "araplus/conflicts.h"
#include "araplus/reader.h"
#include "araplus/scene.h"
#include "commands.h"
#include "report.h"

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

int check(const Input& in, std::string& out) {
  conflict_limit(in.conflicts);  // a bad --conflicts is an error, before the file is read
  return check_answer(read_input(in.file, in.strict), in, out);
}

int check_answer(const Problem& p, const Input& in, std::string& out) {
  conflict_limit(in.conflicts);
  // Large scenes take the sparse path (sparse.h): only consistency, conflicts
  // and bounds against the origin are asked, and those need no N^2 matrix.
  std::optional<Network> net;
  std::optional<SparseScene> sparse;
  AddResult r;
  if (use_sparse_check(p.names.size())) {
    sparse.emplace(p);
    r = sparse->result();
  } else {
    net.emplace(p.network());
    r = net->add_all(p.constraints);
  }
  if (!r) {
    out = inconsistent_check(in, p, conflict_of(p, r));
    return 1;
  }
  auto range_of = [&](std::size_t i, int a, Side s) {
    return sparse ? sparse->range(p.id(i), a, s) : net->range(p.id(i), a, s);
  };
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
    return 0;
  }
  out = fmt::format("{}: consistent ({}, {}, {}-D).\nAdmissible range of every point:\n", in.file,
                    count(p.names.size(), "object", "objects"),
                    count(p.constraints.size(), "constraint", "constraints"), p.dimensions);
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
  return 0;
}

}  // namespace ara
