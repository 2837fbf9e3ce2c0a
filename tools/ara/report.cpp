// SPDX-License-Identifier: MIT
#include "report.h"

#include <algorithm>
#include <ostream>

#include "araplus/explain.h"

namespace ara {

using namespace araplus;

std::vector<std::size_t> conflict_indices(const Problem& p, const AddResult& r) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.constraints.size(); ++i) {
    if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i])) out.push_back(i);
  }
  return out;
}

std::vector<const Constraint*> conflicting(const Problem& p, const AddResult& r) {
  std::vector<const Constraint*> out;
  for (std::size_t i : conflict_indices(p, r)) out.push_back(&p.constraints[i]);
  return out;
}

void write_conflict_json(JsonWriter& j, const std::vector<const Constraint*>& cs) {
  j.key("conflict").begin_array();
  for (const Constraint* c : cs) {
    j.begin_object().key("line").integer(c->source ? c->source->line : 0);
    j.key("text").string(c->source ? c->source->text : "").end_object();
  }
  j.end_array();
}

void write_conflict_text(std::ostream& out, const Problem& p, const AddResult& r) {
  const auto cs = conflicting(p, r);
  out << "These " << cs.size()
      << " constraints cannot all hold at once (the contradiction is on the "
      << axis_name(r.conflict_axis()) << " axis):\n";
  for (const Constraint* c : cs) {
    out << "  line " << (c->source ? c->source->line : 0) << ": "
        << (c->source ? c->source->text : "") << "\n      " << explain(*c, p.names, p.dimensions)
        << "\n";
  }
}

}  // namespace ara
