// SPDX-License-Identifier: MIT
// Python bindings of araplus/recover.h: the culprit search and the recovery
// recommendation, with every option of `ara recover` (rigidity, grid), on a
// problem or on a network and the constraints it refused. A problem with
// disjunctions is answered on its recovery scenario, as `ara recover` does.
#include "araplus/recover.h"

#include <chrono>

#include "araplus/search.h"
#include "common.h"
#include "objects.h"
#include "solution.h"

namespace araplus::python {

namespace {

RecoverOptions options(py::handle rigidity, py::handle grid, std::size_t max_candidates,
                       double timeout) {
  RecoverOptions o;
  o.rigidity = to_rigidity(rigidity);
  o.grid = to_fixed(grid);
  if (o.grid < Fixed()) throw InvalidConstraint("the grid is at least 0");
  if (!(timeout >= 0)) throw InvalidConstraint("the timeout is at least 0 seconds");
  o.max_candidates = max_candidates;
  o.timeout = std::chrono::milliseconds(static_cast<std::int64_t>(timeout * 1000));
  return o;
}

// A Recovery with the names and dimensions to show it.
struct NamedRecovery {
  Recovery r;
  std::vector<std::string> names;
  int dims;

  std::vector<std::string> named(std::span<const ObjectId> ids) const {
    std::vector<std::string> out;
    for (ObjectId o : ids) out.push_back(names[o.index()]);
    return out;
  }
};

NamedRecovery named(Recovery r, const Problem& p) { return {std::move(r), p.names, p.dimensions}; }

// The problem the culprit search runs on: `p` itself, or with disjunctions the
// scenario recovery is taken on (search.h), whose consistency tests are searches.
Problem convex(const Problem& p) { return p.disjunctions.empty() ? p : recovery_scenario(p); }

NamedRecovery named(Recovery r, const Network& net) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < net.object_count(); ++i) names.push_back(net.name(net.object(i)));
  return {std::move(r), std::move(names), net.dimensions()};
}

}  // namespace

void bind_recover(py::module_& m) {
  py::class_<Candidate>(m, "Candidate",
                        "A culprit set that restores consistency, and the rigidity without it.")
      .def_readonly("remove", &Candidate::remove)
      .def_readonly("rigidity", &Candidate::rigidity)
      .def("__repr__", [](const Candidate& c) {
        return "Candidate(" + std::to_string(c.remove.size()) + " objects, rigidity " +
               std::to_string(c.rigidity) + ")";
      });

  py::class_<CulpritGroup>(m, "CulpritGroup",
                           "Candidates whose culprit sets are chosen independently of the "
                           "other groups'.")
      .def_readonly("objects", &CulpritGroup::objects)
      .def_readonly("candidates", &CulpritGroup::candidates)
      .def_readonly("chosen", &CulpritGroup::chosen)
      .def("__repr__", [](const CulpritGroup& g) {
        return "CulpritGroup(" + std::to_string(g.objects.size()) + " objects, " +
               std::to_string(g.candidates.size()) + " candidates)";
      });

  py::class_<Culprits>(m, "Culprits", "What a culprit search found.")
      .def_property_readonly("outcome",
                             [](const Culprits& c) { return std::string(to_string(c.outcome)); })
      .def_readonly("movable", &Culprits::movable)
      .def_readonly("conflict", &Culprits::conflict)
      .def_readonly("conflict_axis", &Culprits::conflict_axis)
      .def_readonly("candidates", &Culprits::candidates)
      .def_readonly("chosen", &Culprits::chosen)
      .def_readonly("groups", &Culprits::groups)
      .def_property_readonly(
          "candidate_count",
          [](const Culprits& c) { return py::int_(py::str(c.candidate_count())); })
      .def_property_readonly("culprits",
                             [](const Culprits& c) {
                               return std::vector<ObjectId>(c.culprits().begin(),
                                                            c.culprits().end());
                             })
      .def("__repr__", [](const Culprits& c) {
        return "Culprits(" + std::string(to_string(c.outcome)) + ", " +
               std::to_string(c.candidates.size()) + " candidates)";
      });

  py::class_<NamedRecovery>(m, "Recovery",
                            "The search, the repaired network, its centred solution, and where "
                            "to move each culprit.")
      .def_property_readonly("search", [](const NamedRecovery& n) { return n.r.search; })
      .def_property_readonly(
          "outcome",
          [](const NamedRecovery& n) { return std::string(to_string(n.r.search.outcome)); })
      .def_property_readonly("culprits",
                             [](const NamedRecovery& n) { return n.named(n.r.search.culprits()); })
      .def_property_readonly("candidates",
                             [](const NamedRecovery& n) {
                               py::list l;
                               for (const Candidate& c : n.r.search.candidates)
                                 l.append(py::make_tuple(n.named(c.remove), c.rigidity));
                               return l;
                             })
      .def_property_readonly("repaired", [](const NamedRecovery& n) { return n.r.repaired; })
      .def_property_readonly(
          "solution",
          [](const NamedRecovery& n) { return NamedSolution(n.r.solution, n.r.repaired); })
      .def_property_readonly("moves",
                             [](const NamedRecovery& n) {
                               py::list l;
                               for (const Move& mv : n.r.moves) {
                                 py::dict d;
                                 d["object"] = n.names[mv.object.index()];
                                 d["observed"] = DimBox{mv.from, n.dims};
                                 d["to"] = DimBox{mv.to, n.dims};
                                 d["region"] = DimRegion{mv.region, n.dims};
                                 l.append(d);
                               }
                               return l;
                             })
      .def("__repr__", [](const NamedRecovery& n) {
        std::string s = "Recovery(" + std::string(to_string(n.r.search.outcome));
        const auto c = n.named(n.r.search.culprits());
        if (!c.empty()) {
          s += ", move";
          for (const auto& name : c) s += " " + name;
        }
        return s + ")";
      });

  m.def(
      "find_culprits",
      [](const Problem& p, py::handle rigidity, py::handle grid, std::size_t max_candidates,
         double timeout) {
        const RecoverOptions o = options(rigidity, grid, max_candidates, timeout);
        py::gil_scoped_release unlocked;
        return find_culprits(convex(p), o);
      },
      py::arg("problem"), py::arg("rigidity") = "pairwise", py::arg("grid") = 0,
      py::arg("max_candidates") = 1000, py::arg("timeout") = 0.0);
  m.def(
      "find_culprits",
      [](const Network& net, py::iterable more, py::handle rigidity, py::handle grid,
         std::size_t max_candidates, double timeout) {
        const RecoverOptions o = options(rigidity, grid, max_candidates, timeout);
        const std::vector<Constraint> cs = to_constraints(more);
        py::gil_scoped_release unlocked;
        return find_culprits(net, cs, o);
      },
      py::arg("network"), py::arg("more") = py::list(), py::arg("rigidity") = "pairwise",
      py::arg("grid") = 0, py::arg("max_candidates") = 1000, py::arg("timeout") = 0.0);
  // Before the overload below, whose `rigidity` would take any second argument.
  m.def(
      "recommend_recovery",
      [](const Problem& p, const AddResult& checked, py::handle rigidity, py::handle grid,
         std::size_t max_candidates, double timeout) {
        if (!p.disjunctions.empty()) {
          throw InvalidConstraint(
              "a problem with disjunctions is recovered on its own scenario: give no check");
        }
        const RecoverOptions o = options(rigidity, grid, max_candidates, timeout);
        Recovery r;
        {
          py::gil_scoped_release unlocked;
          r = recommend_recovery(p, checked, o);
        }
        return named(std::move(r), p);
      },
      py::arg("problem"), py::arg("checked"), py::arg("rigidity") = "pairwise", py::arg("grid") = 0,
      py::arg("max_candidates") = 1000, py::arg("timeout") = 0.0,
      "The same with the problem's check already made, "
      "problem.network(grid).add_all(problem.constraints), so that it is not made twice.");
  m.def(
      "recommend_recovery",
      [](const Problem& p, py::handle rigidity, py::handle grid, std::size_t max_candidates,
         double timeout) {
        const RecoverOptions o = options(rigidity, grid, max_candidates, timeout);
        Recovery r;
        {
          py::gil_scoped_release unlocked;
          r = recommend_recovery(convex(p), o);
        }
        return named(std::move(r), p);
      },
      py::arg("problem"), py::arg("rigidity") = "pairwise", py::arg("grid") = 0,
      py::arg("max_candidates") = 1000, py::arg("timeout") = 0.0,
      "Which observed objects to move, and where (Section VI).");
  m.def(
      "recommend_recovery",
      [](const Network& net, py::iterable more, py::handle rigidity, py::handle grid,
         std::size_t max_candidates, double timeout) {
        const RecoverOptions o = options(rigidity, grid, max_candidates, timeout);
        const std::vector<Constraint> cs = to_constraints(more);
        Recovery r;
        {
          py::gil_scoped_release unlocked;
          r = recommend_recovery(net, cs, o);
        }
        return named(std::move(r), net);
      },
      py::arg("network"), py::arg("more") = py::list(), py::arg("rigidity") = "pairwise",
      py::arg("grid") = 0, py::arg("max_candidates") = 1000, py::arg("timeout") = 0.0,
      "The same for a network and the constraints it refused (e.g. AddResult's).");
}

}  // namespace araplus::python
