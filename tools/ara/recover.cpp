// SPDX-License-Identifier: MIT
// `ara recover FILE [--json] [--rigidity pairwise|reference] [--grid G]`: the
// culprit search of the paper's Section VI and where to put the objects to move.
#include "araplus/recover.h"

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <variant>

#include "araplus/explain.h"
#include "araplus/reader.h"
#include "commands.h"
#include "json.h"

namespace ara {

using namespace araplus;

RecoverOptions recover_options(const Options& o) {
  RecoverOptions r;
  r.rigidity = parse_rigidity(o.rigidity);
  if (!o.grid.empty()) {
    std::string why;
    const auto g = parse_fixed(o.grid, &why);
    if (!g) throw Error("invalid --grid " + o.grid + ": " + why);
    if (*g < araplus::Fixed())
      throw Error("invalid --grid " + o.grid + ": the grid must not be negative");
    r.grid = *g;
  }
  return r;
}

namespace {

std::string list(const Problem& p, std::span<const ObjectId> objects) {
  std::string s;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == objects.size() ? " and " : ", ") + p.names[objects[i].index()];
  }
  return s;
}

std::string box_text(const Box& b, int dims) {
  std::string s;
  for (int a = 0; a < dims; ++a) {
    s += std::string(a ? ", " : "") + axis_name(a) + " [" + format_fixed(b.start[a]) + "," +
         format_fixed(b.end[a]) + "]";
  }
  return s;
}

std::string region_text(const Region& r, int dims) {
  std::string lower, upper;
  for (int a = 0; a < dims; ++a) {
    lower += std::string(a ? ", " : "") + axis_name(a) + "- " + r.lower[a].to_string();
    upper += std::string(a ? ", " : "") + axis_name(a) + "+ " + r.upper[a].to_string();
  }
  return "lower corner " + lower + "; upper corner " + upper;
}

// An `At` that puts `o` exactly at `b`.
Constraint at(ObjectId o, const Box& b, int dims) {
  AtConstraint c{o, {}, {}};
  for (int a = 0; a < dims; ++a) {
    c.start[a] = Range::point(b.start[a]);
    c.end[a] = Range::point(b.end[a]);
  }
  return Constraint{c, std::nullopt};
}

void write_conflict(std::ostream& out, const Problem& p, const Culprits& c) {
  out << "These " << c.conflict.size()
      << " constraints cannot all hold at once (the contradiction is on the "
      << axis_name(c.conflict_axis) << " axis):\n";
  for (std::size_t i : c.conflict) {
    const Constraint& k = p.constraints[i];
    out << "  line " << (k.source ? k.source->line : 0) << ": " << (k.source ? k.source->text : "")
        << "\n      " << explain(k, p.names, p.dimensions) << "\n";
  }
  // In short: which observations clash with which rules.
  std::vector<ObjectId> observed;
  std::string rules;
  for (std::size_t i : c.conflict) {
    const Constraint& k = p.constraints[i];
    const std::string line = std::to_string(k.source ? k.source->line : 0);
    if (const auto* a = std::get_if<AtConstraint>(&k.what)) {
      if (std::find(observed.begin(), observed.end(), a->object) == observed.end()) {
        observed.push_back(a->object);
      }
    } else {
      rules += (rules.empty() ? "" : ", ") + line;
    }
  }
  if (!observed.empty() && !rules.empty()) {
    const std::size_t n = observed.size();
    out << "In short: the observation" << (n == 1 ? " of " : "s of ") << list(p, observed)
        << (n == 1   ? " cannot"
            : n == 2 ? " cannot both"
                     : " cannot all")
        << " hold with the rule"
        << (rules.find(',') == std::string::npos ? " of line " : "s of lines ") << rules << ".\n";
  }
}

int write_json(std::ostream& out, const Problem& p, const Recovery& r) {
  const Culprits& c = r.search;
  JsonWriter j;
  j.begin_object().key("consistent").boolean(c.outcome == Culprits::Outcome::consistent);
  j.key("culprits").begin_array();
  for (ObjectId o : c.culprits()) j.string(p.names[o.index()]);
  j.end_array();
  if (c.outcome != Culprits::Outcome::consistent) {
    j.key("candidates").begin_array();
    for (const Candidate& k : c.candidates) {
      j.begin_object().key("remove").begin_array();
      for (ObjectId o : k.remove) j.string(p.names[o.index()]);
      j.end_array().key("rigidity").number(k.rigidity).end_object();
    }
    j.end_array();
  }
  if (c.outcome == Culprits::Outcome::recovered) {
    j.key("placement").begin_object();
    for (const Move& m : r.moves) {
      j.key(p.names[m.object.index()]).begin_object();
      for (int s = 0; s < 2; ++s) {
        for (int a = 0; a < p.dimensions; ++a) {
          j.key(std::string(1, axis_name(a)) + (s ? "+" : "-"));
          j.number(s ? m.to.end[a] : m.to.start[a]);
        }
      }
      j.end_object();
    }
    j.end_object();
  }
  if (c.outcome == Culprits::Outcome::impossible) {
    j.key("conflict").begin_array();
    for (std::size_t i : c.conflict) {
      const Constraint& k = p.constraints[i];
      j.begin_object().key("line").integer(k.source ? k.source->line : 0);
      j.key("text").string(k.source ? k.source->text : "").end_object();
    }
    j.end_array();
  }
  out << j.end_object().str() << "\n";
  return c.outcome == Culprits::Outcome::impossible ? 1 : 0;
}

}  // namespace

int recover(const Options& o, std::ostream& out) {
  const RecoverOptions options = recover_options(o);
  const Problem p = read_problem_file(o.file);
  const Recovery r = recommend_recovery(p, options);
  if (o.json) return write_json(out, p, r);

  const Culprits& c = r.search;
  if (c.outcome == Culprits::Outcome::consistent) {
    out << o.file << ": consistent as observed; nothing needs to move.\n";
    return 0;
  }
  out << o.file << ": inconsistent.\n";
  if (c.outcome == Culprits::Outcome::impossible) {
    out << "No recovery exists: even without the observations of the movable objects"
        << (c.movable.empty() ? " (there are none)" : " (" + list(p, c.movable) + ")")
        << ", the rest conflicts.\n";
    write_conflict(out, p, c);
    return 1;
  }
  write_conflict(out, p, c);

  const std::span<const ObjectId> culprits = c.culprits();
  const std::size_t k = culprits.size();
  std::vector<ObjectId> fixed;
  for (std::size_t i = 0; i < p.names.size(); ++i) {
    if (p.fixed[i]) fixed.push_back(p.id(i));
  }
  out << "\nObserved objects that may be moved: " << list(p, c.movable);
  if (!fixed.empty())
    out << " (" << list(p, fixed) << (fixed.size() == 1 ? " is" : " are") << " fixed)";
  out << ".\n";
  std::ostringstream how;
  how << to_string(options.rigidity) << " rigidity";
  if (options.grid > araplus::Fixed())
    how << ", strict x < y read as x + " << format_fixed(options.grid) << " <= y";
  out << "Culprit sets of the least size, " << k << ", that restore consistency, each with the\n"
      << "rigidity of the network without it (the least rigid is chosen; " << how.str() << "):\n";
  std::size_t width = 0;
  for (const Candidate& cand : c.candidates) width = std::max(width, list(p, cand.remove).size());
  for (std::size_t i = 0; i < c.candidates.size(); ++i) {
    const Candidate& cand = c.candidates[i];
    out << "  remove " << std::left << std::setw(static_cast<int>(width)) << list(p, cand.remove)
        << "  rigidity " << std::fixed << std::setprecision(6) << cand.rigidity
        << (i == c.chosen ? "   <- chosen" : "") << "\n";
  }
  out << "\nRecovery: move " << list(p, culprits) << ".\n";
  std::size_t nw = 0;
  for (const auto& n : p.names) nw = std::max(nw, n.size());
  const std::string pad(nw + 2, ' ');
  for (const Move& m : r.moves) {
    out << "  " << std::left << std::setw(static_cast<int>(nw)) << p.names[m.object.index()]
        << "  observed at " << box_text(m.from, p.dimensions) << "\n"
        << "  " << pad << "put it at   " << box_text(m.to, p.dimensions) << "\n"
        << "  " << pad << "admissible: " << region_text(m.region, p.dimensions) << "\n";
  }

  // The objects still not placed once the culprits are: those the repaired
  // network leaves loose. The same centred solution places them.
  Network placed = r.repaired;
  bool ok = true;
  for (const Move& m : r.moves) ok = ok && placed.add(at(m.object, m.to, p.dimensions));
  std::vector<ObjectId> loose;
  for (std::size_t i = 0; i < p.names.size() && ok; ++i) {
    if (!placed.is_exact(p.id(i))) loose.push_back(p.id(i));
  }
  if (!loose.empty()) {
    out << "Then place the objects that are still loose (the same centred solution):\n";
    for (ObjectId l : loose) {
      out << "  " << std::left << std::setw(static_cast<int>(nw)) << p.names[l.index()] << "  at "
          << box_text(r.solution.boxes[l.index()], p.dimensions) << "\n";
      ok = ok && placed.add(at(l, r.solution.boxes[l.index()], p.dimensions));
    }
  }
  for (const std::string& note : r.solution.notes) out << "Note: " << note << "\n";
  std::vector<ObjectId> all(culprits.begin(), culprits.end());
  all.insert(all.end(), loose.begin(), loose.end());
  out << "Check: without the observation" << (k == 1 ? "" : "s") << " of " << list(p, culprits)
      << ", and with " << list(p, all) << " placed there, the scene is "
      << (ok ? "consistent.\n" : "NOT consistent (the placement sits on an open bound).\n");
  return 0;
}

}  // namespace ara
