// SPDX-License-Identifier: MIT
// Python bindings of araplus/network.h: a consistent network built in code, the
// transactional AddResult (the conflict as the constraints themselves), ranges.
#include "araplus/network.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

ObjectId to_object(const Network& net, py::handle o) {
  if (py::isinstance<py::str>(o)) {
    const std::string name = o.cast<std::string>();
    const auto id = net.find(name);
    if (!id) throw InvalidConstraint("no object " + name);
    return *id;
  }
  if (!py::isinstance<ObjectId>(o)) throw py::type_error("an object is an ObjectId or a name");
  const ObjectId id = o.cast<ObjectId>();
  net.check(id);
  return id;
}

std::vector<Constraint> to_constraints(py::handle cs) {
  std::vector<Constraint> out;
  for (py::handle c : cs) {
    try {
      out.push_back(c.cast<Constraint>());
    } catch (const py::cast_error&) {
      throw py::type_error("a constraint is a BoxRelation, SizeConstraint or AtConstraint");
    }
  }
  return out;
}

void bind_network(py::module_& m) {
  py::class_<ConstraintEntry>(m, "ConstraintEntry", "A constraint as a network numbered it.")
      .def_readonly("id", &ConstraintEntry::id)
      .def_readonly("constraint", &ConstraintEntry::constraint)
      .def("__repr__", [](const ConstraintEntry& e) {
        return "ConstraintEntry(" + std::to_string(e.id.value()) + ", " +
               py::repr(py::cast(e.constraint)).cast<std::string>() + ")";
      });

  py::class_<AddResult>(m, "AddResult",
                        "The outcome of an addition: true when accepted; otherwise the network "
                        "is unchanged and `conflicting` holds an irreducible set of "
                        "constraints that cannot hold together.")
      .def("__bool__", [](const AddResult& r) { return bool(r); })
      .def_property_readonly("ids",
                             [](const AddResult& r) {
                               return std::vector<ConstraintId>(r.ids().begin(), r.ids().end());
                             })
      .def_property_readonly("conflict", &AddResult::conflict)
      .def_property_readonly("conflict_axis", &AddResult::conflict_axis)
      .def_property_readonly("conflicting",
                             [](const AddResult& r) {
                               return std::vector<ConstraintEntry>(r.conflicting().begin(),
                                                                   r.conflicting().end());
                             })
      .def("__repr__", [](const AddResult& r) {
        if (r) return std::string("AddResult(accepted, ") + std::to_string(r.ids().size()) + ")";
        std::string lines;
        for (const ConstraintEntry& e : r.conflicting()) {
          lines += (lines.empty() ? "" : ", ") +
                   (e.constraint.source ? "line " + std::to_string(e.constraint.source->line)
                                        : "#" + std::to_string(e.id.value()));
        }
        return "AddResult(conflict on axis " + std::to_string(r.conflict_axis()) + ": " + lines +
               ")";
      });

  py::class_<Network>(m, "Network",
                      "A consistent ARA+ network of boxes in 1, 2 or 3 dimensions; an addition "
                      "that would make it inconsistent is refused and changes nothing.")
      .def(py::init(
               [](int dimensions, py::object grid) { return Network(dimensions, to_fixed(grid)); }),
           py::arg("dimensions") = 2, py::arg("grid") = 0)
      .def_property_readonly("dimensions", &Network::dimensions)
      .def_property_readonly("grid", [](const Network& n) { return to_python(n.grid()); })
      .def("reserve", &Network::reserve, py::arg("objects"))
      .def("add_object", &Network::add_object, py::arg("name"))
      .def("find", py::overload_cast<std::string_view>(&Network::find, py::const_), py::arg("name"))
      .def("object", &Network::object, py::arg("index"))
      .def(
          "name", [](const Network& n, py::handle o) { return n.name(to_object(n, o)); },
          py::arg("object"))
      .def("objects",
           [](const Network& n) {
             std::vector<ObjectId> ids;
             for (std::size_t i = 0; i < n.object_count(); ++i) ids.push_back(n.object(i));
             return ids;
           })
      .def("__len__", &Network::object_count)
      .def("__iter__",
           [](const Network& n) {
             py::list ids;
             for (std::size_t i = 0; i < n.object_count(); ++i) ids.append(n.object(i));
             return py::iter(ids);
           })
      .def("__getitem__",
           [](const Network& n, const std::string& name) {
             const auto id = n.find(name);
             if (!id) throw py::key_error(name);
             return *id;
           })
      .def(
          "set_fixed",
          [](Network& n, py::handle o, bool fixed) { n.set_fixed(to_object(n, o), fixed); },
          py::arg("object"), py::arg("fixed") = true)
      .def(
          "is_fixed", [](const Network& n, py::handle o) { return n.is_fixed(to_object(n, o)); },
          py::arg("object"))
      .def("add", &Network::add, py::arg("constraint"),
           "Adds one constraint: the result is true when accepted.")
      .def(
          "add_all", [](Network& n, py::iterable cs) { return n.add_all(to_constraints(cs)); },
          py::arg("constraints"), "Adds all the constraints or none.")
      .def("remove", &Network::remove, py::arg("id"))
      .def(
          "remove_all", [](Network& n, const std::vector<ConstraintId>& ids) { n.remove_all(ids); },
          py::arg("ids"), "Removes all the constraints or none (a frame's observations, say).")
      .def(
          "constraint", [](const Network& n, ConstraintId id) { return n.find(id); }, py::arg("id"))
      .def("constraints",
           [](const Network& n) {
             return std::vector<ConstraintEntry>(n.constraints().begin(), n.constraints().end());
           })
      .def(
          "range",
          [](const Network& n, py::handle o, py::handle axis, py::handle side) {
            return n.range(to_object(n, o), to_axis(axis), to_side(side));
          },
          py::arg("object"), py::arg("axis"), py::arg("side"),
          "The admissible values of one endpoint.")
      .def(
          "length",
          [](const Network& n, py::handle o, py::handle axis) {
            return n.length(to_object(n, o), to_axis(axis));
          },
          py::arg("object"), py::arg("axis"))
      .def(
          "is_exact", [](const Network& n, py::handle o) { return n.is_exact(to_object(n, o)); },
          py::arg("object"))
      .def("copy", [](const Network& n) { return Network(n); })
      .def("__copy__", [](const Network& n) { return Network(n); })
      .def("__deepcopy__", [](const Network& n, py::dict) { return Network(n); })
      .def("__repr__", [](const Network& n) {
        return "Network(" + std::to_string(n.dimensions()) + "-D, " +
               std::to_string(n.object_count()) + " objects, " +
               std::to_string(n.constraints().size()) + " constraints)";
      });
}

}  // namespace araplus::python
