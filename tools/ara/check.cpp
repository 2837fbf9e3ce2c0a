// SPDX-License-Identifier: MIT
// `ara check FILE [--json]`: is the network consistent; the admissible range of
// every point, or the conflict.
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "araplus/reader.h"
#include "araplus/scene.h"
#include "commands.h"
#include "report.h"

namespace ara {

using namespace araplus;

int check(const Input& in, std::string& out) {
  return check_answer(read_input(in.file, in.strict), in, out);
}

int check_answer(const Problem& p, const Input& in, std::string& out) {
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
    out = inconsistent(in.file, in.json, p, conflict_of(p, r));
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
      objects[p.names[i]] = std::move(points);
      opens[p.names[i]] = std::move(open_ends);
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
