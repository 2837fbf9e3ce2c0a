// SPDX-License-Identifier: MIT
// Python bindings of araplus/solve.h: the three placements, regions, windows and
// action instantiation, as value objects that know their dimensions and names.
#include "araplus/solve.h"

#include "common.h"
#include "objects.h"
#include "solution.h"

namespace araplus::python {

namespace {

Method to_method(py::handle m) {
  if (py::isinstance<Method>(m)) return m.cast<Method>();
  const std::string s = py::str(m);
  if (s == "centered" || s == "centred") return Method::centered;
  if (s == "lower") return Method::lower;
  if (s == "upper") return Method::upper;
  throw Error("unknown method " + s + ": expected centered, lower or upper");
}

const char* kAxes = "xyz";

struct DimPlacement {
  Placement p;
  int dims = 2;
};

std::string box_repr(const DimBox& b) {
  std::string s = "Box(";
  for (int a = 0; a < b.dims; ++a) {
    s += (a ? ", " : "") + std::string(1, kAxes[a]) + "=[" + b.box.start[a].to_string() + "," +
         b.box.end[a].to_string() + "]";
  }
  return s + ")";
}

py::tuple coords(const std::array<Fixed, kMaxDimensions>& c, int dims) {
  py::tuple t(dims);
  for (int a = 0; a < dims; ++a) t[a] = to_python(c[a]);
  return t;
}

template <class T>
py::tuple firsts(const std::array<T, kMaxDimensions>& c, int dims) {
  py::tuple t(dims);
  for (int a = 0; a < dims; ++a) t[a] = py::cast(c[a]);
  return t;
}

}  // namespace

Box to_box(py::handle v, int dims) {
  if (py::isinstance<DimBox>(v)) return v.cast<DimBox>().box;
  const py::sequence axes = v.cast<py::sequence>();
  if (static_cast<int>(axes.size()) != dims) {
    throw InvalidConstraint("a box needs one (start, end) pair per axis: " + std::to_string(dims));
  }
  Box b;
  for (int a = 0; a < dims; ++a) {
    const py::sequence pair = axes[a].cast<py::sequence>();
    if (pair.size() != 2) throw InvalidConstraint("an axis of a box is (start, end)");
    b.start[a] = to_fixed(pair[0]);
    b.end[a] = to_fixed(pair[1]);
  }
  return b;
}

NamedSolution::NamedSolution(Solution s, const Network& net)
    : solution(std::move(s)), dims(net.dimensions()) {
  for (std::size_t i = 0; i < net.object_count(); ++i) names.push_back(net.name(net.object(i)));
}

DimBox NamedSolution::at(py::handle o) const {
  std::size_t i = 0;
  if (py::isinstance<py::str>(o)) {
    const std::string n = o.cast<std::string>();
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) throw py::key_error(n);
    i = static_cast<std::size_t>(it - names.begin());
  } else {
    if (!py::isinstance<ObjectId>(o)) throw py::type_error("an object is an ObjectId or a name");
    i = o.cast<ObjectId>().index();
  }
  if (i >= solution.boxes.size()) throw py::key_error(py::str(o));
  return {solution.boxes[i], dims};
}

void bind_solve(py::module_& m) {
  py::enum_<Method>(m, "Method")
      .value("lower", Method::lower)
      .value("upper", Method::upper)
      .value("centered", Method::centered);

  py::class_<DimBox>(m, "Box", "A placement: the start (lower corner) and end of each axis.")
      .def(py::init([](py::sequence axes) {
             DimBox b{{}, static_cast<int>(axes.size())};
             if (b.dims < 1 || b.dims > kMaxDimensions)
               throw InvalidConstraint("a box has 1, 2 or 3 axes");
             b.box = to_box(axes, b.dims);
             return b;
           }),
           py::arg("axes"), "From one (start, end) pair per axis.")
      .def_readonly("dimensions", &DimBox::dims)
      .def_property_readonly("start", [](const DimBox& b) { return coords(b.box.start, b.dims); })
      .def_property_readonly("end", [](const DimBox& b) { return coords(b.box.end, b.dims); })
      .def("__eq__",
           [](const DimBox& x, const DimBox& y) {
             if (x.dims != y.dims) return false;
             for (int a = 0; a < x.dims; ++a) {
               if (x.box.start[a] != y.box.start[a] || x.box.end[a] != y.box.end[a]) return false;
             }
             return true;
           })
      .def("__repr__", &box_repr);

  py::class_<DimRegion>(m, "Region",
                        "The admissible region of an object: the ranges of its lower corner "
                        "and of its upper corner on each axis.")
      .def_property_readonly("lower",
                             [](const DimRegion& r) { return firsts(r.region.lower, r.dims); })
      .def_property_readonly("upper",
                             [](const DimRegion& r) { return firsts(r.region.upper, r.dims); })
      .def("__repr__", [](const DimRegion& r) {
        std::string lo, hi;
        for (int a = 0; a < r.dims; ++a) {
          if (a) lo += ", ", hi += ", ";  // appended apart: GCC 12 warns on `", " + string`
          lo += r.region.lower[a].to_string();
          hi += r.region.upper[a].to_string();
        }
        return "Region(lower=(" + lo + "), upper=(" + hi + "))";
      });

  py::class_<Window>(m, "Window", "The admissible (start, end) placements of one interval.")
      .def_readonly("start", &Window::start)
      .def_readonly("end", &Window::end)
      .def_readonly("length", &Window::length)
      .def("bounded", &Window::bounded)
      .def("polygon",
           [](const Window& w) {
             py::list l;
             for (const Vertex& v : polygon(w))
               l.append(py::make_tuple(to_python(v.start), to_python(v.end)));
             return l;
           })
      .def("__repr__", [](const Window& w) {
        return "Window(start=" + w.start.to_string() + ", end=" + w.end.to_string() +
               ", length=" + w.length.to_string() + ")";
      });

  py::class_<NamedSolution>(m, "Solution",
                            "A placement of every object: a mapping from object names to "
                            "boxes (also indexed by ObjectId).")
      .def_property_readonly("method", [](const NamedSolution& s) { return s.solution.method; })
      .def_property_readonly("exact", [](const NamedSolution& s) { return s.solution.exact; })
      .def_property_readonly("notes", [](const NamedSolution& s) { return s.solution.notes; })
      .def_property_readonly("order", [](const NamedSolution& s) { return s.solution.order; })
      .def_property_readonly("boxes",
                             [](const NamedSolution& s) {
                               py::list l;
                               for (const Box& b : s.solution.boxes) l.append(DimBox{b, s.dims});
                               return l;
                             })
      .def("__getitem__", &NamedSolution::at)
      .def("__len__", [](const NamedSolution& s) { return s.solution.boxes.size(); })
      .def("__iter__", [](const NamedSolution& s) { return py::iter(py::cast(s.names)); })
      .def("keys", [](const NamedSolution& s) { return s.names; })
      .def("items",
           [](const NamedSolution& s) {
             py::list l;
             for (std::size_t i = 0; i < s.solution.boxes.size(); ++i)
               l.append(py::make_tuple(s.names[i], DimBox{s.solution.boxes[i], s.dims}));
             return l;
           })
      .def("__repr__", [](const NamedSolution& s) {
        std::string r = "Solution(" + to_string(s.solution.method) + ", {";
        for (std::size_t i = 0; i < s.solution.boxes.size(); ++i) {
          r += (i ? ", " : "") + s.names[i] + ": " + box_repr({s.solution.boxes[i], s.dims});
        }
        return r + "}" + (s.solution.exact ? "" : ", NOT exact") + ")";
      });

  py::class_<DimPlacement>(m, "Placement",
                           "What an executive needs to place one object: where its corners "
                           "may go, the window of each axis, the centred box inside.")
      .def_property_readonly("region",
                             [](const DimPlacement& p) {
                               return DimRegion{p.p.region, p.dims};
                             })
      .def_property_readonly("windows",
                             [](const DimPlacement& p) { return firsts(p.p.windows, p.dims); })
      .def_property_readonly("centered",
                             [](const DimPlacement& p) {
                               return DimBox{p.p.centered, p.dims};
                             })
      .def_property_readonly("exact", [](const DimPlacement& p) { return p.p.exact; })
      .def_property_readonly("notes", [](const DimPlacement& p) { return p.p.notes; })
      .def("__repr__", [](const DimPlacement& p) {
        return "Placement(centered=" + box_repr({p.p.centered, p.dims}) +
               ", region=" + py::repr(py::cast(DimRegion{p.p.region, p.dims})).cast<std::string>() +
               ")";
      });

  m.def(
      "solve",
      [](const Network& net, py::handle method) {
        const Method how = to_method(method);
        Solution s;
        {
          py::gil_scoped_release unlocked;
          s = solve(net, how);
        }
        return NamedSolution(std::move(s), net);
      },
      py::arg("network"), py::arg("method") = "centered",
      "One placement of every object: centered (Section V), lower or upper.");
  m.def(
      "solves_on_edges",
      [](const Network& net, py::handle axis) { return solves_on_edges(net, to_axis(axis)); },
      py::arg("network"), py::arg("axis"),
      "Whether solve works on the axis's edges (no matrix built) rather than its closed matrix.");
  m.def("centering_order", &centering_order, py::arg("network"));
  m.def(
      "region",
      [](const Network& net, py::handle o) {
        return DimRegion{region(net, to_object(net, o)), net.dimensions()};
      },
      py::arg("network"), py::arg("object"));
  m.def(
      "window",
      [](const Network& net, py::handle o, py::handle axis) {
        const int a = to_axis(axis);
        if (a >= net.dimensions()) throw InvalidConstraint("no axis " + std::to_string(a));
        return window(net, to_object(net, o), a);
      },
      py::arg("network"), py::arg("object"), py::arg("axis"));
  m.def(
      "instantiate",
      [](const Network& net, py::handle o) {
        const ObjectId id = to_object(net, o);
        py::gil_scoped_release unlocked;
        return DimPlacement{instantiate(net, id), net.dimensions()};
      },
      py::arg("network"), py::arg("object"),
      "The placement of one object for an action that puts it in the scene (process 2).");
}

}  // namespace araplus::python
