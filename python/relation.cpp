// SPDX-License-Identifier: MIT
// Python bindings of araplus/relation.h: the 13 atoms and convex relations,
// written as in the format (`b`, `{b,m,o}`, `*`).
#include "araplus/relation.h"

#include <pybind11/operators.h>

#include <algorithm>

#include "common.h"

namespace araplus::python {

namespace {

Atom atom_of(const std::string& name) {
  const auto a = atom_named(name);
  if (!a) throw InvalidConstraint("unknown relation " + name);
  return *a;
}

// `b`, `before`, `{b,m,o}`, `*`.
Relation parse_relation(std::string t) {
  std::erase(t, ' ');
  if (t == "*") return Relation::all();
  if (t.size() >= 2 && t.front() == '{' && t.back() == '}') {
    Relation r;
    std::string body = t.substr(1, t.size() - 2);
    std::size_t from = 0;
    while (from <= body.size()) {
      const std::size_t comma = std::min(body.find(',', from), body.size());
      r = r | atom_of(body.substr(from, comma - from));
      from = comma + 1;
    }
    return r;
  }
  return atom_of(t);
}

}  // namespace

void bind_relation(py::module_& m) {
  py::enum_<Atom> atom(m, "Atom", "The 13 atomic relations of Allen's interval algebra.");
  for (int i = 0; i < kAtomCount; ++i) {
    const Atom a = static_cast<Atom>(i);
    atom.value(std::string(to_string(a)).c_str(), a);
  }
  atom.def_property_readonly("long_name", [](Atom a) { return std::string(info(a).long_name); })
      .def_property_readonly("inverse", [](Atom a) { return info(a).inverse; })
      .def_property_readonly("slot_count", [](Atom a) { return int(info(a).slot_count); })
      .def_static(
          "named", [](const std::string& n) { return atom_of(n); }, py::arg("name"),
          "The atom of a short or long name (`b`, `before`).");

  py::class_<Relation>(m, "Relation", "A set of atoms: a disjunction of atomic relations.")
      .def(py::init([](py::object what) {
             if (py::isinstance<Relation>(what)) return what.cast<Relation>();
             if (py::isinstance<Atom>(what)) return Relation(what.cast<Atom>());
             if (py::isinstance<py::str>(what)) return parse_relation(what.cast<std::string>());
             Relation r;
             for (py::handle a : what) {
               if (py::isinstance<py::str>(a)) {
                 r = r | atom_of(a.cast<std::string>());
               } else if (py::isinstance<Atom>(a)) {
                 r = r | a.cast<Atom>();
               } else {
                 throw py::type_error("a relation is made of atoms or their names");
               }
             }
             return r;
           }),
           py::arg("atoms"), "From `b`, `{b,m,o}`, `*`, an Atom or an iterable of atoms.")
      .def_static("all", &Relation::all)
      .def_static("none", &Relation::none)
      .def_property_readonly("atoms",
                             [](Relation r) {
                               std::vector<Atom> atoms;
                               for (int i = 0; i < kAtomCount; ++i) {
                                 if (r.contains(static_cast<Atom>(i)))
                                   atoms.push_back(static_cast<Atom>(i));
                               }
                               return atoms;
                             })
      .def("is_convex", &Relation::is_convex)
      .def("is_atomic", &Relation::is_atomic)
      .def("inverse", &Relation::inverse)
      .def("convex_closure", &Relation::convex_closure)
      .def("convex_cover", &Relation::convex_cover,
           "The fewest convex relations whose union is this one (`b`, `bi` for `{b,bi}`), "
           "by their least atom: the disjuncts a non-convex relation stands for.")
      .def("__contains__", &Relation::contains)
      .def("__len__", &Relation::size)
      .def(py::self | py::self)
      .def(py::self & py::self)
      .def(py::self == py::self)
      .def("__hash__", [](Relation r) { return r.bits(); })
      .def("__str__", &Relation::to_string)
      .def("__repr__", [](Relation r) { return "Relation('" + r.to_string() + "')"; });
  py::implicitly_convertible<Atom, Relation>();
}

}  // namespace araplus::python
