// SPDX-License-Identifier: MIT
// Python bindings of araplus/constraint.h: object and constraint ids, and the
// constraints as values (a relation per axis with bounds, Size, At, and the
// disjunctions of convex box relations), each with the place it was written
// when it came from text.
#include "araplus/constraint.h"

#include <pybind11/operators.h>

#include "common.h"

namespace araplus::python {

namespace {

std::string text(const AxisRelation& r) {
  std::string s = r.relation.to_string();
  if (r.bounded && r.relation.is_atomic()) {
    for (int i = 0; i < info(r.relation.atom()).slot_count; ++i) s += r.slots[i].to_string();
  }
  return s;
}

AxisRelation axis_relation(py::handle rel, const py::args& slots) {
  const Relation r = py::type::of<Relation>()(rel).cast<Relation>();
  if (slots.empty()) return AxisRelation::of(r);
  if (!r.is_atomic()) throw InvalidConstraint("bounds on a disjunction " + r.to_string());
  const int n = info(r.atom()).slot_count;
  if (static_cast<int>(slots.size()) > n) {
    throw InvalidConstraint(r.to_string() + " takes " + std::to_string(n) + " bound" +
                            (n == 1 ? "" : "s"));
  }
  std::array<Range, 3> ranges{Range::positive(), Range::positive(), Range::positive()};
  for (std::size_t i = 0; i < slots.size(); ++i) ranges[i] = to_range(slots[i]);
  return AxisRelation::atom(r.atom(), ranges);
}

AxisRelation to_axis_relation(py::handle h) {
  if (py::isinstance<AxisRelation>(h)) return h.cast<AxisRelation>();
  return axis_relation(h, py::args());
}

template <class T>
std::array<Range, kMaxDimensions> ranges(const T& seq) {
  std::array<Range, kMaxDimensions> out{};
  if (seq.size() > kMaxDimensions) throw InvalidConstraint("more than 3 axes");
  for (std::size_t i = 0; i < seq.size(); ++i) out[i] = to_range(seq[i]);
  return out;
}

py::tuple ranges_out(const std::array<Range, kMaxDimensions>& rs) {
  return py::make_tuple(rs[0], rs[1], rs[2]);
}

// One disjunct from Python: a sequence of one convex axis relation per axis.
Disjunct to_disjunct(py::handle h) {
  if (py::isinstance<py::str>(h))
    throw py::type_error("a disjunct is a sequence of axis relations");
  const py::sequence axes = py::reinterpret_borrow<py::sequence>(h);
  if (axes.size() > kMaxDimensions) throw InvalidConstraint("more than 3 axes");
  Disjunct d{};
  for (std::size_t i = 0; i < axes.size(); ++i) {
    d[i] = to_axis_relation(axes[i]);
    if (!d[i].relation.is_convex()) {
      throw InvalidConstraint("a disjunct is convex on every axis, " + d[i].relation.to_string() +
                              " is not (Relation.convex_cover gives its convex parts)");
    }
  }
  return d;
}

std::string disjunct_text(const Disjunct& d) {
  std::string s(1, '<');
  return s.append(text(d[0]))
      .append(", ")
      .append(text(d[1]))
      .append(", ")
      .append(text(d[2]))
      .append(">");
}

std::string id_text(ObjectId o) {
  std::string s(1, '#');  // appended, not `"#" + ...`: GCC 12 warns falsely on that
  return s.append(std::to_string(o.index()));
}

}  // namespace

void bind_constraint(py::module_& m) {
  py::class_<ObjectId>(m, "ObjectId",
                       "An object of a network or problem; refused by any other family.")
      .def_property_readonly("index", &ObjectId::index)
      .def(py::self == py::self)
      .def("__hash__",
           [](ObjectId o) { return py::hash(py::make_tuple(o.index(), o.family().value())); })
      .def("__repr__", [](ObjectId o) { return "ObjectId(" + std::to_string(o.index()) + ")"; });

  py::class_<ConstraintId>(m, "ConstraintId", "A constraint as a network numbered it.")
      .def_property_readonly("value", &ConstraintId::value)
      .def(py::self == py::self)
      .def(py::self < py::self)
      .def("__hash__", [](ConstraintId c) { return c.value(); })
      .def("__repr__",
           [](ConstraintId c) { return "ConstraintId(" + std::to_string(c.value()) + ")"; });

  py::class_<SourceLocation>(m, "SourceLocation", "Where a constraint was written.")
      .def_readonly("file", &SourceLocation::file)
      .def_readonly("line", &SourceLocation::line)
      .def_readonly("column", &SourceLocation::column)
      .def_readonly("text", &SourceLocation::text)
      .def("__repr__", [](const SourceLocation& s) {
        return "SourceLocation('" + s.file + ":" + std::to_string(s.line) + ":" +
               std::to_string(s.column) + "')";
      });

  py::class_<AxisRelation>(m, "AxisRelation",
                           "The relation on one axis: a convex set of atoms, or one atom with "
                           "a range per bound slot (`AxisRelation('b', '[10,15]')`).")
      .def(py::init([](py::object rel, py::args slots) { return axis_relation(rel, slots); }),
           py::arg("relation"))
      .def_readonly("relation", &AxisRelation::relation)
      .def_readonly("bounded", &AxisRelation::bounded)
      .def_property_readonly("slots",
                             [](const AxisRelation& r) {
                               py::list l;
                               if (r.bounded && r.relation.is_atomic()) {
                                 for (int i = 0; i < info(r.relation.atom()).slot_count; ++i)
                                   l.append(r.slots[i]);
                               }
                               return l;
                             })
      .def("__str__", &text)
      .def("__repr__", [](const AxisRelation& r) { return "AxisRelation('" + text(r) + "')"; });

  py::class_<BoxRelation>(m, "BoxRelation", "`a <rx, ry, ...> b`: one relation per axis.")
      .def(py::init([](ObjectId a, ObjectId b, py::args axes) {
             if (axes.size() > kMaxDimensions) throw InvalidConstraint("more than 3 axes");
             BoxRelation r{a, b, {}};
             for (std::size_t i = 0; i < axes.size(); ++i) r.axes[i] = to_axis_relation(axes[i]);
             return r;
           }),
           py::arg("a"), py::arg("b"))
      .def_readonly("a", &BoxRelation::a)
      .def_readonly("b", &BoxRelation::b)
      .def_property_readonly(
          "axes",
          [](const BoxRelation& r) { return py::make_tuple(r.axes[0], r.axes[1], r.axes[2]); })
      .def("__repr__", [](const BoxRelation& r) {
        return "BoxRelation(" + id_text(r.a) + " <" + text(r.axes[0]) + ", " + text(r.axes[1]) +
               ", " + text(r.axes[2]) + "> " + id_text(r.b) + ")";
      });

  py::class_<SizeConstraint>(m, "SizeConstraint",
                             "`object Size[...]`: the length of the object on each axis.")
      .def(py::init([](ObjectId o, py::args lengths) {
             return SizeConstraint{o, ranges(lengths)};
           }),
           py::arg("object"))
      .def_readonly("object", &SizeConstraint::object)
      .def_property_readonly("length", [](const SizeConstraint& s) { return ranges_out(s.length); })
      .def("__repr__", [](const SizeConstraint& s) {
        return "SizeConstraint(" + id_text(s.object) + " " + s.length[0].to_string() +
               s.length[1].to_string() + s.length[2].to_string() + ")";
      });

  py::class_<AtConstraint>(m, "AtConstraint",
                           "`object At[...]`: the ranges of the lower corner (`start`, one per "
                           "axis) and of the upper corner (`end`).")
      .def(py::init([](ObjectId o, py::sequence start, py::sequence end) {
             return AtConstraint{o, ranges(start), ranges(end)};
           }),
           py::arg("object"), py::arg("start"), py::arg("end"))
      .def_static(
          "box",
          [](ObjectId o, py::sequence axes) {
            AtConstraint at{o, {}, {}};
            if (axes.size() > kMaxDimensions) throw InvalidConstraint("more than 3 axes");
            for (std::size_t a = 0; a < axes.size(); ++a) {
              const py::sequence pair = axes[a].cast<py::sequence>();
              if (pair.size() != 2) throw InvalidConstraint("an axis of a box is (start, end)");
              at.start[a] = Range::point(to_fixed(pair[0]));
              at.end[a] = Range::point(to_fixed(pair[1]));
            }
            return at;
          },
          py::arg("object"), py::arg("axes"),
          "An exact observation: one `(start, end)` pair per axis.")
      .def_readonly("object", &AtConstraint::object)
      .def_property_readonly("start", [](const AtConstraint& a) { return ranges_out(a.start); })
      .def_property_readonly("end", [](const AtConstraint& a) { return ranges_out(a.end); })
      .def("__repr__", [](const AtConstraint& a) {
        std::string s = "AtConstraint(" + id_text(a.object) + " start ";
        for (const Range& r : a.start) s += r.to_string();
        s += " end ";
        for (const Range& r : a.end) s += r.to_string();
        return s + ")";
      });

  py::class_<Constraint>(m, "Constraint",
                         "A constraint (`what`: BoxRelation, SizeConstraint or AtConstraint) "
                         "and where it was written (None when built in code).")
      .def(py::init([](py::object what) {
             if (py::isinstance<BoxRelation>(what)) return Constraint{what.cast<BoxRelation>(), {}};
             if (py::isinstance<SizeConstraint>(what))
               return Constraint{what.cast<SizeConstraint>(), {}};
             if (py::isinstance<AtConstraint>(what))
               return Constraint{what.cast<AtConstraint>(), {}};
             throw py::type_error("a constraint is a BoxRelation, SizeConstraint or AtConstraint");
           }),
           py::arg("what"))
      .def_property_readonly("what",
                             [](const Constraint& c) {
                               return std::visit([](const auto& w) { return py::cast(w); }, c.what);
                             })
      .def_readonly("source", &Constraint::source)
      .def("__repr__", [](const Constraint& c) {
        std::string s =
            "Constraint(" +
            std::visit(
                [](const auto& w) { return py::repr(py::cast(w)).template cast<std::string>(); },
                c.what);
        if (c.source) s += ", line " + std::to_string(c.source->line);
        return s + ")";
      });
  py::class_<Disjunction>(m, "Disjunction",
                          "`a r b` where r is not convex: it holds when one of its disjuncts "
                          "holds, each a convex relation per axis (`Disjunction(a, b, [('b', "
                          "'*'), ('bi', '*')])` is `A <{b,bi}, *> B`).")
      .def(py::init([](ObjectId a, ObjectId b, py::iterable disjuncts) {
             Disjunction d{a, b, {}, std::nullopt};
             for (py::handle h : disjuncts) d.disjuncts.push_back(to_disjunct(h));
             if (d.disjuncts.empty()) throw InvalidConstraint("a disjunction has a disjunct");
             return d;
           }),
           py::arg("a"), py::arg("b"), py::arg("disjuncts"))
      .def_readonly("a", &Disjunction::a)
      .def_readonly("b", &Disjunction::b)
      .def_property_readonly("disjuncts",
                             [](const Disjunction& d) {
                               py::list l;
                               for (const Disjunct& x : d.disjuncts)
                                 l.append(py::make_tuple(x[0], x[1], x[2]));
                               return l;
                             })
      .def_readonly("source", &Disjunction::source)
      .def(
          "choose",
          [](const Disjunction& d, std::size_t k) {
            if (k >= d.disjuncts.size()) throw py::index_error("no disjunct " + std::to_string(k));
            return d.choose(k);
          },
          py::arg("k"), "The disjunct `k` as a convex constraint, with the disjunction's source.")
      .def("__len__", [](const Disjunction& d) { return d.disjuncts.size(); })
      .def("__repr__", [](const Disjunction& d) {
        // Appended piece by piece: GCC 12 warns falsely on chains of `+` here.
        std::string s("Disjunction(");
        s.append(id_text(d.a)).append(" {");
        for (std::size_t k = 0; k < d.disjuncts.size(); ++k) {
          if (k) s.append(", ");
          s.append(disjunct_text(d.disjuncts[k]));
        }
        s.append("} ").append(id_text(d.b));
        if (d.source) s.append(", line ").append(std::to_string(d.source->line));
        return s.append(")");
      });

  py::implicitly_convertible<BoxRelation, Constraint>();
  py::implicitly_convertible<SizeConstraint, Constraint>();
  py::implicitly_convertible<AtConstraint, Constraint>();
}

}  // namespace araplus::python
