// SPDX-License-Identifier: MIT
// Python bindings of araplus/search.h: problems with disjunctions decided by
// search (the scenario found and what the search did), a scenario as a problem
// of the convex kind, the hull over all scenarios, the scenario recovery is
// taken on, and an irreducible conflict among constraints of both kinds.
#include "araplus/search.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

namespace {

std::string stats_text(const SearchStats& s) {
  return "nodes=" + std::to_string(s.nodes) + ", backtracks=" + std::to_string(s.backtracks) +
         ", backjumps=" + std::to_string(s.backjumps) + ", nogoods=" + std::to_string(s.nogoods) +
         ", pruned=" + std::to_string(s.pruned) + ", path_pruned=" + std::to_string(s.path_pruned) +
         ", forced=" + std::to_string(s.forced) + ", restarts=" + std::to_string(s.restarts);
}

// The preconditions of hull and irreducible_conflict, as errors rather than
// undefined behaviour: one search says which answer the problem has.
void require_consistent(const Problem& p, bool consistent, const char* what) {
  if (search(p).consistent != consistent) {
    throw Error(std::string(what) + ": the problem " +
                (consistent ? "has no consistent scenario" : "is consistent"));
  }
}

// `x-`, `x+`, ...: the command line's keys of an object's points.
std::string point_key(int axis, int side) {
  return std::string(1, "xyz"[axis]) + (side == 0 ? "-" : "+");
}

}  // namespace

void bind_search(py::module_& m) {
  py::class_<SearchStats>(
      m, "SearchStats",
      "What a search did: `nodes` (decisions tried), `backtracks`, "
      "`backjumps`, `nogoods` (dead ends learned), `pruned` (disjuncts "
      "dropped by forward checking), `path_pruned` (of those, by path consistency over "
      "the labels), `forced` (constraints left with one "
      "disjunct), `restarts` (of a search with labels). `to_dict()` is the command "
      "line's JSON `search`, whose schema has no `restarts`.")
      .def(py::init<>())
      .def_readonly("nodes", &SearchStats::nodes)
      .def_readonly("backtracks", &SearchStats::backtracks)
      .def_readonly("backjumps", &SearchStats::backjumps)
      .def_readonly("nogoods", &SearchStats::nogoods)
      .def_readonly("pruned", &SearchStats::pruned)
      .def_readonly("path_pruned", &SearchStats::path_pruned)
      .def_readonly("forced", &SearchStats::forced)
      .def_readonly("restarts", &SearchStats::restarts)
      .def("to_dict",
           [](const SearchStats& s) {
             py::dict d;
             d["nodes"] = s.nodes;
             d["backtracks"] = s.backtracks;
             d["backjumps"] = s.backjumps;
             d["nogoods"] = s.nogoods;
             d["pruned"] = s.pruned;
             d["path_pruned"] = s.path_pruned;
             d["forced"] = s.forced;
             return d;
           })
      .def("__repr__", [](const SearchStats& s) { return "SearchStats(" + stats_text(s) + ")"; });

  py::class_<SearchResult>(m, "SearchResult",
                           "The outcome of a search: true when consistent; `scenario` holds "
                           "the disjunct chosen for each of the problem's disjunctions.")
      .def_readonly("consistent", &SearchResult::consistent)
      .def_readonly("decided", &SearchResult::decided)
      .def_readonly("scenario", &SearchResult::scenario)
      .def_readonly("stats", &SearchResult::stats)
      .def("__bool__", [](const SearchResult& r) { return r.consistent; })
      .def("__repr__", [](const SearchResult& r) {
        std::string s = "SearchResult(";
        if (!r.decided) {
          s += "not decided";
        } else if (!r.consistent) {
          s += "inconsistent";
        } else {
          s += "consistent, scenario [";
          for (std::size_t i = 0; i < r.scenario.size(); ++i)
            s += (i ? ", " : "") + std::to_string(r.scenario[i]);
          s += "]";
        }
        return s + ", " + std::to_string(r.stats.nodes) + " nodes)";
      });

  py::class_<ConstraintRef>(m, "ConstraintRef",
                            "An input constraint of a problem: `disjunctions[index]` when "
                            "`disjunctive`, else `constraints[index]`.")
      .def(py::init([](bool disjunctive, std::size_t index) {
             return ConstraintRef{disjunctive, index};
           }),
           py::arg("disjunctive"), py::arg("index"))
      .def_readonly("disjunctive", &ConstraintRef::disjunctive)
      .def_readonly("index", &ConstraintRef::index)
      .def("__eq__", [](const ConstraintRef& x, const ConstraintRef& y) { return x == y; })
      .def("__hash__",
           [](const ConstraintRef& c) { return py::hash(py::make_tuple(c.disjunctive, c.index)); })
      .def("__repr__", [](const ConstraintRef& c) {
        return std::string("ConstraintRef(") + (c.disjunctive ? "disjunction " : "constraint ") +
               std::to_string(c.index) + ")";
      });

  m.def(
      "search",
      [](const Problem& p, bool forward_checking, bool learning, bool path_consistency,
         std::uint64_t node_limit, std::uint64_t restart_nodes) {
        SearchOptions o;
        o.forward_checking = forward_checking;
        o.learning = learning;
        o.path_consistency = path_consistency;
        o.node_limit = node_limit;
        o.restart_nodes = restart_nodes;
        py::gil_scoped_release unlocked;
        return search(p, o);
      },
      py::arg("problem"), py::kw_only(), py::arg("forward_checking") = true,
      py::arg("learning") = true, py::arg("path_consistency") = true, py::arg("node_limit") = 0,
      py::arg("restart_nodes") = SearchOptions{}.restart_nodes,
      "Decides the problem, disjunctions included, exactly: complete backtracking with "
      "forward checking, conflict-directed backjumping and nogoods (`learning`), path "
      "consistency over the qualitative labels (`path_consistency`); "
      "`node_limit` nodes at most (0: no limit; past it the result is not decided); with "
      "labels, a restart after `restart_nodes` nodes times the Luby sequence (0: never).");

  auto check_refs = [](const Problem& p, const std::vector<ConstraintRef>& refs) {
    for (const ConstraintRef& c : refs) {
      const std::size_t n = c.disjunctive ? p.disjunctions.size() : p.constraints.size();
      if (c.index >= n) {
        throw InvalidConstraint(std::string("no ") +
                                (c.disjunctive ? "disjunction " : "constraint ") +
                                std::to_string(c.index));
      }
    }
  };

  m.def(
      "scenario_problem",
      [](const Problem& p, const std::vector<std::size_t>& scenario) {
        if (scenario.size() != p.disjunctions.size()) {
          throw InvalidConstraint("a scenario has one disjunct per disjunction: " +
                                  std::to_string(p.disjunctions.size()) + ", not " +
                                  std::to_string(scenario.size()));
        }
        for (std::size_t j = 0; j < scenario.size(); ++j) {
          if (scenario[j] >= p.disjunctions[j].disjuncts.size()) {
            throw InvalidConstraint("disjunction " + std::to_string(j) + " has no disjunct " +
                                    std::to_string(scenario[j]));
          }
        }
        return scenario_problem(p, scenario);
      },
      py::arg("problem"), py::arg("scenario"),
      "The network of one scenario as a problem of the convex kind: the convex constraints, "
      "then the chosen disjunct of each disjunction (with its source).");

  m.def(
      "hull",
      [](const Problem& p, SearchStats* stats) {
        std::vector<BoxRanges> h;
        {
          py::gil_scoped_release unlocked;
          require_consistent(p, true, "hull");
          h = hull(p, stats);
        }
        py::dict out;
        for (std::size_t o = 0; o < p.names.size(); ++o) {
          py::dict points;
          for (int a = 0; a < p.dimensions; ++a) {
            for (int s = 0; s < 2; ++s) points[py::str(point_key(a, s))] = h[o][a][s];
          }
          out[py::str(p.names[o])] = points;
        }
        return out;
      },
      py::arg("problem"), py::arg("stats") = nullptr,
      "The exact range of every point over all consistent scenarios, by object name "
      "(`{'x-': Range, 'x+': Range, ...}`); the searches' statistics are added to `stats` "
      "when given. Raises Error when no scenario is consistent.");

  m.def(
      "recovery_scenario",
      [](const Problem& p, std::size_t max_searches) {
        py::gil_scoped_release unlocked;
        return recovery_scenario(p, max_searches);
      },
      py::arg("problem"), py::arg("max_searches") = 4096,
      "The scenario recovery and pictures of an inconsistent problem are taken on, as a "
      "problem of the convex kind: the one `search` finds, else the one found without the "
      "`At`s of the first culprit set that has one, else the first disjunct of each.");

  m.def(
      "line_of",
      [check_refs](const Problem& p, const ConstraintRef& c) {
        check_refs(p, {c});
        return line_of(p, c);
      },
      py::arg("problem"), py::arg("constraint"),
      "The source line of a constraint (0 for one built in code).");

  m.def(
      "subproblem",
      [check_refs](const Problem& p, const std::vector<ConstraintRef>& keep) {
        check_refs(p, keep);
        return subproblem(p, keep);
      },
      py::arg("problem"), py::arg("keep"),
      "The problem with only the constraints `keep` (same objects, ids and fixed flags).");

  m.def(
      "irreducible_conflict",
      [](const Problem& p, SearchStats* stats) {
        py::gil_scoped_release unlocked;
        require_consistent(p, false, "irreducible_conflict");
        return irreducible_conflict(p, stats);
      },
      py::arg("problem"), py::arg("stats") = nullptr,
      "An irreducible set of constraints, convex and disjunctive, with no consistent "
      "scenario, in input order; the searches' statistics are added to `stats` when given. "
      "Raises Error when the problem is consistent.");
}

}  // namespace araplus::python
