// SPDX-License-Identifier: MIT
// Python bindings of araplus/problem.h: a problem as written (objects, fixed
// flags, constraints and disjunctions in order), built in code or read, and a
// network from it.
#include "araplus/problem.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

ObjectId to_object(const Problem& p, py::handle o) {
  if (py::isinstance<py::str>(o)) {
    const std::string name = o.cast<std::string>();
    const auto id = p.find(name);
    if (!id) throw InvalidConstraint("no object " + name);
    return *id;
  }
  if (!py::isinstance<ObjectId>(o)) throw py::type_error("an object is an ObjectId or a name");
  const ObjectId id = o.cast<ObjectId>();
  if (!(id.family() == p.family) || id.index() >= p.names.size()) {
    throw InvalidConstraint("object " + std::to_string(id.index()) +
                            " is not an object of this problem");
  }
  return id;
}

void check_objects(const Problem& p, const Constraint& c) {
  std::visit(
      [&](const auto& w) {
        using T = std::decay_t<decltype(w)>;
        if constexpr (std::is_same_v<T, BoxRelation>) {
          to_object(p, py::cast(w.a));
          to_object(p, py::cast(w.b));
        } else {
          to_object(p, py::cast(w.object));
        }
      },
      c.what);
}

void check_objects(const Problem& p, const Disjunction& d) {
  to_object(p, py::cast(d.a));
  to_object(p, py::cast(d.b));
}

namespace {

// A box relation with a set that is not convex on some axis, as the format reads
// it (`A <{b,bi}, *> B`): the disjunction of every choice of one relation of each
// axis's convex cover, the first axis slowest. Nothing for a convex one.
std::optional<Disjunction> as_disjunction(const Constraint& c) {
  const auto* r = std::get_if<BoxRelation>(&c.what);
  if (!r) return std::nullopt;
  bool convex = true;
  for (const AxisRelation& a : r->axes) {
    if (a.relation.empty()) return std::nullopt;  // refused by the network, in its words
    convex = convex && a.relation.is_convex();
  }
  if (convex) return std::nullopt;
  std::vector<Disjunct> out{Disjunct{}};
  for (int axis = 0; axis < kMaxDimensions; ++axis) {
    const AxisRelation& a = r->axes[axis];
    const std::vector<Relation> cover =
        a.relation.is_convex() ? std::vector<Relation>{a.relation} : a.relation.convex_cover();
    std::vector<Disjunct> next;
    for (const Disjunct& d : out) {
      for (Relation part : cover) {
        Disjunct more = d;
        more[axis] = a.relation.is_convex() ? a : AxisRelation::of(part);
        next.push_back(more);
      }
    }
    out = std::move(next);
  }
  return Disjunction{r->a, r->b, std::move(out), c.source};
}

// A constraint or a disjunction from Python, checked against `p`, appended.
void add_any(Problem& p, py::handle c) {
  if (py::isinstance<Disjunction>(c)) {
    const Disjunction d = c.cast<Disjunction>();
    check_objects(p, d);
    p.disjunctions.push_back(d);
    return;
  }
  std::optional<Constraint> one;
  try {
    one = c.cast<Constraint>();
  } catch (const py::cast_error&) {
    throw py::type_error(
        "a constraint is a BoxRelation, SizeConstraint, AtConstraint or Disjunction");
  }
  check_objects(p, *one);
  if (auto d = as_disjunction(*one)) {
    p.disjunctions.push_back(std::move(*d));
  } else {
    p.constraints.push_back(std::move(*one));
  }
}

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<Problem>(m, "Problem",
                      "A problem as written: objects by name, the fixed ones, and the "
                      "constraints in order; `network()` builds a Network with the same ids.")
      .def(py::init([](int dimensions) {
             if (dimensions < 1 || dimensions > kMaxDimensions) {
               throw InvalidConstraint("a problem has 1, 2 or 3 dimensions");
             }
             Problem p;
             p.dimensions = dimensions;
             return p;
           }),
           py::arg("dimensions") = 2)
      .def_readonly("dimensions", &Problem::dimensions)
      .def_property_readonly("axis_names",
                             [](const Problem& p) {
                               return std::vector<std::string>(p.axis_names.begin(),
                                                               p.axis_names.begin() + p.dimensions);
                             })
      .def_property_readonly("names", [](const Problem& p) { return p.names; })
      .def_property_readonly("fixed",
                             [](const Problem& p) {
                               std::vector<std::string> f;
                               for (std::size_t i = 0; i < p.names.size(); ++i)
                                 if (p.fixed[i]) f.push_back(p.names[i]);
                               return f;
                             })
      .def_property_readonly("constraints", [](const Problem& p) { return p.constraints; })
      .def_property(
          "disjunctions", [](const Problem& p) { return p.disjunctions; },
          [](Problem& p, py::iterable ds) {
            std::vector<Disjunction> all;
            for (py::handle h : ds) {
              if (!py::isinstance<Disjunction>(h)) throw py::type_error("expected a Disjunction");
              all.push_back(h.cast<Disjunction>());
              check_objects(p, all.back());
            }
            p.disjunctions = std::move(all);
          },
          "The constraints that are not convex, in order (each decided by search).")
      .def_property_readonly("warnings", [](const Problem& p) { return p.warnings; })
      .def(
          "object", [](Problem& p, const std::string& name) { return p.object(name); },
          py::arg("name"), "The object of that name, declared now if new.")
      .def(
          "find", [](const Problem& p, const std::string& name) { return p.find(name); },
          py::arg("name"))
      .def("id", &Problem::id, py::arg("index"))
      .def(
          "name", [](const Problem& p, py::handle o) { return p.names[to_object(p, o).index()]; },
          py::arg("object"))
      .def("objects",
           [](const Problem& p) {
             std::vector<ObjectId> ids;
             for (std::size_t i = 0; i < p.names.size(); ++i) ids.push_back(p.id(i));
             return ids;
           })
      .def("__len__", [](const Problem& p) { return p.names.size(); })
      .def("__iter__",
           [](const Problem& p) {
             py::list ids;
             for (std::size_t i = 0; i < p.names.size(); ++i) ids.append(p.id(i));
             return py::iter(ids);
           })
      .def(
          "set_fixed",
          [](Problem& p, py::handle o, bool fixed) { p.fixed[to_object(p, o).index()] = fixed; },
          py::arg("object"), py::arg("fixed") = true,
          "An immovable object: its At constraints are never culprits.")
      .def(
          "is_fixed",
          [](const Problem& p, py::handle o) { return bool(p.fixed[to_object(p, o).index()]); },
          py::arg("object"))
      .def(
          "add", [](Problem& p, py::handle c) { add_any(p, c); }, py::arg("constraint"),
          "Appends a constraint (checked when a network is built); a Disjunction, or a "
          "BoxRelation with a set that is not convex (as the format reads `A <{b,bi}, *> B`), "
          "to `disjunctions`.")
      .def(
          "extend",
          [](Problem& p, py::iterable cs) {
            Problem next = p;  // all or none
            for (py::handle c : cs) add_any(next, c);
            p.constraints = std::move(next.constraints);
            p.disjunctions = std::move(next.disjunctions);
          },
          py::arg("constraints"))
      .def(
          "network", [](const Problem& p, py::object grid) { return p.network(to_fixed(grid)); },
          py::arg("grid") = 0, "A network with the problem's objects and no constraints yet.")
      .def("copy", [](const Problem& p) { return Problem(p); })
      .def("__copy__", [](const Problem& p) { return Problem(p); })
      .def("__deepcopy__", [](const Problem& p, py::dict) { return Problem(p); })
      .def("__repr__", [](const Problem& p) {
        return "Problem(" + std::to_string(p.dimensions) + "-D, " + std::to_string(p.names.size()) +
               " objects, " + std::to_string(p.constraints.size()) + " constraints" +
               (p.disjunctions.empty()
                    ? std::string()
                    : ", " + std::to_string(p.disjunctions.size()) + " disjunctions") +
               ")";
      });

  m.def(
      "problem_of",
      [](const Network& net, py::iterable more) {
        const std::vector<Constraint> cs = to_constraints(more);
        return problem_of(net, cs);
      },
      py::arg("network"), py::arg("more") = py::list(),
      "The problem a network says, followed by `more` (e.g. the constraints it refused).");
}

}  // namespace araplus::python
