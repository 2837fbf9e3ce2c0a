// SPDX-License-Identifier: MIT
#include "commands.h"

#include <algorithm>
#include <iomanip>
#include <optional>
#include <ostream>

#include "araplus/explain.h"
#include "araplus/reader.h"
#include "araplus/scene.h"
#include "json.h"
#include "report.h"

namespace ara {

using namespace araplus;

int check(const Options& o, std::ostream& out) {
  const Problem p = read_problem_file(o.file);
  // Large scenes take the sparse path (scene.h): only consistency, conflicts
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
  auto range = [&](std::size_t i, int a, int s) {
    return sparse ? sparse->range(p.id(i), a, Side(s)) : net->range(p.id(i), a, Side(s));
  };
  if (o.json) {
    JsonWriter j;
    j.begin_object().key("consistent").boolean(bool(r));
    if (r) {
      j.key("objects").begin_object();
      for (std::size_t i = 0; i < p.names.size(); ++i) {
        j.key(p.names[i]).begin_object();
        for (int a = 0; a < p.dimensions; ++a) {
          for (int s = 0; s < 2; ++s) {
            j.key(std::string(1, axis_name(a)) + kSide[s]).range(range(i, a, s));
          }
        }
        j.end_object();
      }
      j.end_object();
    } else {
      write_conflict_json(j, conflicting(p, r));
    }
    out << j.end_object().str() << "\n";
    return r ? 0 : 1;
  }
  if (!r) {
    out << o.file << ": inconsistent.\n";
    write_conflict_text(out, p, r);
    return 1;
  }
  out << o.file << ": consistent (" << p.names.size() << " objects, " << p.constraints.size()
      << " constraints, " << p.dimensions << "-D).\nAdmissible range of every point:\n";
  std::size_t width = 6;
  for (const auto& n : p.names) width = std::max(width, n.size());
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    out << "  " << std::left << std::setw(static_cast<int>(width)) << p.names[i];
    for (int a = 0; a < p.dimensions; ++a) {
      for (int s = 0; s < 2; ++s) {
        const bool last = a + 1 == p.dimensions && s == 1;  // no trailing blanks
        out << "  " << axis_name(a) << kSide[s] << " " << std::setw(last ? 0 : 14)
            << range(i, a, s).to_string();
      }
    }
    out << "\n";
  }
  return 0;
}

}  // namespace ara
