// SPDX-License-Identifier: MIT
// `ara solve` and `ara describe` (docs/cli.md): placements of a consistent
// network, and the relations between the exactly placed objects.
#include "araplus/solve.h"

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "araplus/describe.h"
#include "araplus/explain.h"
#include "araplus/reader.h"
#include "commands.h"
#include "json.h"
#include "report.h"

namespace ara {
namespace {

using namespace araplus;

Method method_named(const std::string& m) {
  if (m == "centered") return Method::centered;
  if (m == "lower") return Method::lower;
  if (m == "upper") return Method::upper;
  throw Error("unknown method " + m + ": expected centered, lower or upper");
}

// Reports an inconsistent network as `ara check` does; returns exit status 1.
int inconsistent(const Options& o, std::ostream& out, const Problem& p, const AddResult& r) {
  if (o.json) {
    JsonWriter j;
    j.begin_object().key("consistent").boolean(false);
    write_conflict_json(j, conflicting(p, r));
    out << j.end_object().str() << "\n";
  } else {
    out << o.file << ": inconsistent.\n";
    write_conflict_text(out, p, r);
  }
  return 1;
}

std::size_t name_width(const Problem& p) {
  std::size_t width = 6;
  for (const auto& n : p.names) width = std::max(width, n.size());
  return width;
}

}  // namespace

int solve(const Options& o, std::ostream& out) {
  const Method method = method_named(o.method);
  const Problem p = read_problem_file(o.file);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  if (!r) return inconsistent(o, out, p, r);
  const Solution sol = araplus::solve(net, method);
  const int dims = p.dimensions;
  if (o.json) {
    JsonWriter j;
    j.begin_object().key("consistent").boolean(true).key("method").string(to_string(method));
    j.key("exact").boolean(sol.exact);
    j.key("placement").begin_object();
    for (std::size_t i = 0; i < p.names.size(); ++i) {
      j.key(p.names[i]).begin_object();
      for (int s = 0; s < 2; ++s) {
        for (int a = 0; a < dims; ++a) {
          const Box& b = sol.boxes[i];
          j.key(std::string(1, axis_name(a)) + kSide[s]).number(s == 0 ? b.start[a] : b.end[a]);
        }
      }
      j.end_object();
    }
    j.end_object().key("notes").begin_array();
    for (const auto& n : sol.notes) j.string(n);
    j.end_array();
    out << j.end_object().str() << "\n";
    return 0;
  }
  const char* what = method == Method::centered ? "centred placement (the paper's Section V)"
                     : method == Method::lower  ? "lower-bound placement"
                                                : "upper-bound placement";
  out << o.file << ": consistent; " << what << " of " << p.names.size() << " objects, " << dims
      << "-D" << (sol.exact ? "" : " (NOT EXACT: see below)") << ":\n";
  const int width = static_cast<int>(name_width(p));
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    std::ostringstream line;
    line << "  " << std::left << std::setw(width) << p.names[i];
    for (int s = 0; s < 2; ++s) {
      for (int a = 0; a < dims; ++a) {
        const Box& b = sol.boxes[i];
        line << "  " << axis_name(a) << kSide[s] << " " << std::setw(10)
             << format_fixed(s == 0 ? b.start[a] : b.end[a]);
      }
    }
    std::string text = line.str();
    text.erase(text.find_last_not_of(' ') + 1);
    out << text << "\n";
  }
  bool header = false;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (net.is_exact(p.id(i))) continue;
    if (!header) out << "Admissible region of each object not exactly known (corner ranges):\n";
    header = true;
    const Region reg = region(net, p.id(i));
    out << "  " << std::left << std::setw(width) << p.names[i] << "  lower corner";
    for (int a = 0; a < dims; ++a) out << " " << axis_name(a) << " " << reg.lower[a].to_string();
    out << "  upper corner";
    for (int a = 0; a < dims; ++a) out << " " << axis_name(a) << " " << reg.upper[a].to_string();
    out << "\n";
  }
  if (!sol.exact) {
    out << "This placement is not exact: it sits on bounds that the constraints do not let it "
           "touch, so some strict constraint holds only with equality:\n";
  } else if (!sol.notes.empty()) {
    out << "Notes:\n";
  }
  for (const auto& n : sol.notes) out << "  " << n << "\n";
  return 0;
}

int describe(const Options& o, std::ostream& out) {
  const Problem p = read_problem_file(o.file);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  if (!r) return inconsistent(o, out, p, r);
  const std::vector<PairRelation> rels = araplus::describe(net);
  std::vector<std::string> exact;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (net.is_exact(p.id(i))) exact.push_back(p.names[i]);
  }
  if (o.json) {
    JsonWriter j;
    j.begin_object().key("consistent").boolean(true).key("dimensions").integer(p.dimensions);
    j.key("exact").begin_array();
    for (const auto& n : exact) j.string(n);
    j.end_array().key("relations").begin_array();
    for (const PairRelation& rel : rels) {
      j.begin_object().key("a").string(p.names[rel.a.index()]);
      j.key("b").string(p.names[rel.b.index()]);
      j.key("relation").string(to_string(rel, p.dimensions)).end_object();
    }
    out << j.end_array().end_object().str() << "\n";
    return 0;
  }
  if (p.dimensions != 2) out << "dimensions " << p.dimensions << "\n";
  out << "# " << o.file << ": the atomic relations between the " << exact.size()
      << " exactly placed objects\n";
  for (const PairRelation& rel : rels) {
    out << p.names[rel.a.index()] << " " << to_string(rel, p.dimensions) << " "
        << p.names[rel.b.index()] << "\n";
  }
  return 0;
}

}  // namespace ara
