// SPDX-License-Identifier: MIT
// Python bindings of araplus/describe.h: the atomic relation between each pair
// of exactly placed objects.
#include "araplus/describe.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

namespace {

// A PairRelation with the names and dimensions to show it.
struct NamedPair {
  PairRelation pair;
  std::string a, b;
  int dims;
  std::string text() const { return a + " " + to_string(pair, dims) + " " + b; }
};

}  // namespace

void bind_describe(py::module_& m) {
  py::class_<NamedPair>(m, "PairRelation", "`a <atoms...> b` between two exactly placed objects.")
      .def_property_readonly("a", [](const NamedPair& p) { return p.pair.a; })
      .def_property_readonly("b", [](const NamedPair& p) { return p.pair.b; })
      .def_readonly("a_name", &NamedPair::a)
      .def_readonly("b_name", &NamedPair::b)
      .def_property_readonly("atoms",
                             [](const NamedPair& p) {
                               return std::vector<Atom>(p.pair.atoms.begin(),
                                                        p.pair.atoms.begin() + p.dims);
                             })
      .def_property_readonly("relation",
                             [](const NamedPair& p) { return to_string(p.pair, p.dims); })
      .def("__str__", &NamedPair::text)
      .def("__repr__", [](const NamedPair& p) { return "PairRelation('" + p.text() + "')"; });

  m.def(
      "describe",
      [](const Network& net) {
        std::vector<NamedPair> out;
        for (const PairRelation& r : describe(net))
          out.push_back({r, net.name(r.a), net.name(r.b), net.dimensions()});
        return out;
      },
      py::arg("network"), "The relation between every pair of exactly placed objects.");
  m.def(
      "atom_between",
      [](py::handle a1, py::handle a2, py::handle b1, py::handle b2) {
        return atom_between(to_fixed(a1), to_fixed(a2), to_fixed(b1), to_fixed(b2));
      },
      py::arg("a1"), py::arg("a2"), py::arg("b1"), py::arg("b2"));
}

}  // namespace araplus::python
