// SPDX-License-Identifier: MIT
// Python bindings of araplus/match.h: does an observed scene adhere to the
// knowledge (the paper's process 1)?
#include "araplus/match.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

void bind_match(py::module_& m) {
  py::class_<Observation>(m, "Observation",
                          "One observed object: its name, its box, the knowledge object it is, "
                          "and whether it is immovable.")
      .def(py::init([](std::string name, py::object box, ObjectId knowledge, bool fixed) {
             const int dims = py::isinstance<DimBox>(box) ? box.cast<DimBox>().dims
                                                          : static_cast<int>(py::len(box));
             if (dims < 1 || dims > kMaxDimensions)
               throw InvalidConstraint("a box has 1, 2 or 3 axes");
             return Observation{std::move(name), to_box(box, dims), knowledge, fixed, std::nullopt};
           }),
           py::arg("name"), py::arg("box"), py::arg("knowledge"), py::arg("fixed") = false)
      .def_readonly("name", &Observation::name)
      .def_readonly("knowledge", &Observation::knowledge)
      .def_readonly("fixed", &Observation::fixed)
      .def("__repr__", [](const Observation& o) {
        return "Observation('" + o.name + "', knowledge=ObjectId(" +
               std::to_string(o.knowledge.index()) + "))";
      });

  py::class_<MatchResult>(m, "MatchResult",
                          "Whether the scene adheres; the network with one object per "
                          "observation; when not, the conflicting observations and rules.")
      .def_readonly("adheres", &MatchResult::adheres)
      .def("__bool__", [](const MatchResult& r) { return r.adheres; })
      .def_readonly("network", &MatchResult::network)
      .def_readonly("observed", &MatchResult::observed)
      .def_readonly("conflicting_observations", &MatchResult::conflicting_observations)
      .def_readonly("conflicting_rules", &MatchResult::conflicting_rules)
      .def_readonly("axis", &MatchResult::axis)
      .def("__repr__", [](const MatchResult& r) {
        return std::string("MatchResult(") + (r.adheres ? "adheres" : "does not adhere") + ")";
      });

  m.def(
      "match",
      [](const Network& knowledge, const std::vector<Observation>& observations) {
        for (const Observation& o : observations) knowledge.check(o.knowledge);
        py::gil_scoped_release unlocked;
        return match(knowledge, observations);
      },
      py::arg("knowledge"), py::arg("observations"),
      "Matches observations against the knowledge (which is not changed).");
}

}  // namespace araplus::python
