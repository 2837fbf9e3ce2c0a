// SPDX-License-Identifier: MIT
// Python bindings of araplus/bound.h: coordinates in the user's units (never the
// internal millionths) and Range, the value type of every bound.
#include "araplus/bound.h"

#include <pybind11/operators.h>

#include <cmath>
#include <string_view>

#include "common.h"

namespace araplus::python {

namespace {

py::object fraction_type() {
  static py::handle type = py::object(py::module_::import("fractions").attr("Fraction")).release();
  return py::reinterpret_borrow<py::object>(type);
}

std::int64_t to_int64(py::handle i) {
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow) throw RangeError("coordinate out of range: at most 1e9 in magnitude");
  if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
  return v;
}

bool is_infinity(py::handle v, bool positive) {
  if (!PyFloat_Check(v.ptr())) return false;
  const double d = PyFloat_AsDouble(v.ptr());
  return std::isinf(d) && (d > 0) == positive;
}

bool is_infinity_text(std::string_view t, bool positive) {
  if (positive) return t == "inf" || t == "+inf";
  return t == "-inf";
}

Limit limit(py::handle v, bool open, bool upper) {
  if (is_infinity(v, upper)) return Limit::unbounded();
  if (py::isinstance<py::str>(v) && is_infinity_text(v.cast<std::string>(), upper)) {
    return Limit::unbounded();
  }
  const Fixed f = to_fixed(v);
  return open ? Limit::opened(f) : Limit::closed(f);
}

Range make_range(py::handle lo, py::handle hi, bool lo_open, bool hi_open) {
  const Range r{limit(lo, lo_open, false), limit(hi, hi_open, true)};
  if (r.empty()) throw InvalidConstraint("empty range " + r.to_string());
  return r;
}

// `[5,20]`, `(0,inf)`, `[-inf,3)`: the format's notation of a range.
Range parse_range(std::string_view t) {
  const auto bad = [&] { return InvalidConstraint("not a range: " + std::string(t)); };
  if (t.size() < 5 || (t.front() != '[' && t.front() != '(') ||
      (t.back() != ']' && t.back() != ')')) {
    throw bad();
  }
  const std::size_t comma = t.find(',');
  if (comma == std::string_view::npos) throw bad();
  auto trim = [](std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
  };
  const std::string_view lo = trim(t.substr(1, comma - 1));
  const std::string_view hi = trim(t.substr(comma + 1, t.size() - comma - 2));
  const Limit l = is_infinity_text(lo, false) ? Limit::unbounded()
                  : t.front() == '('          ? Limit::opened(Fixed(lo))
                                              : Limit::closed(Fixed(lo));
  const Limit h = is_infinity_text(hi, true) ? Limit::unbounded()
                  : t.back() == ')'          ? Limit::opened(Fixed(hi))
                                             : Limit::closed(Fixed(hi));
  const Range r{l, h};
  if (r.empty()) throw InvalidConstraint("empty range " + std::string(t));
  return r;
}

py::object end_value(const Limit& l, bool upper) {
  if (l.infinite) return py::float_(upper ? INFINITY : -INFINITY);
  return to_python(l.value);
}

}  // namespace

Fixed to_fixed(py::handle v) {
  if (PyBool_Check(v.ptr())) throw py::type_error("a truth value is no coordinate");
  if (PyLong_Check(v.ptr())) return Fixed(to_int64(v));
  if (PyFloat_Check(v.ptr())) return Fixed(PyFloat_AsDouble(v.ptr()));
  if (py::isinstance<py::str>(v)) return Fixed(v.cast<std::string>());
  if (py::hasattr(v, "numerator") && py::hasattr(v, "denominator")) {
    const py::object n = v.attr("numerator"), d = v.attr("denominator");
    if (PyLong_Check(n.ptr()) && PyLong_Check(d.ptr())) {
      return Fixed::ratio(to_int64(n), to_int64(d));
    }
  }
  if (py::hasattr(v, "as_tuple")) return Fixed(py::str(v).cast<std::string>());  // Decimal
  throw py::type_error("a coordinate is an int, a float, a Fraction or a decimal string, not " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
}

py::object to_python(Fixed f) {
  const Fixed::Fraction q = f.fraction();
  return fraction_type()(q.numerator, q.denominator);
}

Range to_range(py::handle v) {
  if (py::isinstance<Range>(v)) return v.cast<Range>();
  if (py::isinstance<py::str>(v)) return parse_range(v.cast<std::string>());
  if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    if (s.size() != 2) throw InvalidConstraint("a range is a pair (lo, hi)");
    return make_range(s[0], s[1], false, false);
  }
  return Range::point(to_fixed(v));
}

int to_axis(py::handle v) {
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s == "x") return 0;
    if (s == "y") return 1;
    if (s == "z") return 2;
    throw InvalidConstraint("no axis " + s + ": expected x, y or z");
  }
  if (PyBool_Check(v.ptr()) || !PyLong_Check(v.ptr())) {
    throw py::type_error("an axis is an index or a name (x, y, z)");
  }
  const std::int64_t a = to_int64(v);
  if (a < 0 || a >= 3) throw InvalidConstraint("no axis " + std::to_string(a));
  return static_cast<int>(a);
}

Side to_side(py::handle v) {
  if (py::isinstance<Side>(v)) return v.cast<Side>();
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s == "start" || s == "-") return Side::start;
    if (s == "end" || s == "+") return Side::end;
  }
  throw InvalidConstraint("a side is start or end");
}

void bind_bound(py::module_& m) {
  py::enum_<Side>(m, "Side").value("start", Side::start).value("end", Side::end);

  py::class_<Range>(m, "Range",
                    "A set of reals between `lo` and `hi`, each end included unless open; an "
                    "infinite end (math.inf) is always open. Values are exact Fractions.")
      .def(py::init([](py::object lo, py::object hi, bool lo_open, bool hi_open) {
             return make_range(lo, hi, lo_open, hi_open);
           }),
           py::arg("lo") = -INFINITY, py::arg("hi") = INFINITY, py::arg("lo_open") = false,
           py::arg("hi_open") = false)
      .def_static(
          "parse", [](const std::string& t) { return parse_range(t); }, py::arg("text"),
          "The range written `[5,20]`, `(0,inf)`, as in the format.")
      .def_static(
          "point", [](py::object v) { return Range::point(to_fixed(v)); }, py::arg("value"))
      .def_static("all", &Range::all)
      .def_static("positive", &Range::positive, "(0,inf): the default of every bound slot.")
      .def_property_readonly("lo", [](const Range& r) { return end_value(r.lo, false); })
      .def_property_readonly("hi", [](const Range& r) { return end_value(r.hi, true); })
      .def_property_readonly("lo_open", [](const Range& r) { return r.lo.open; })
      .def_property_readonly("hi_open", [](const Range& r) { return r.hi.open; })
      .def_property_readonly("empty", &Range::empty)
      .def("__contains__", [](const Range& r, py::object x) { return r.contains(to_fixed(x)); })
      .def(py::self == py::self)
      .def("__hash__",
           [](const Range& r) {
             return py::hash(py::make_tuple(r.lo.value.millionths(), r.lo.open, r.lo.infinite,
                                            r.hi.value.millionths(), r.hi.open, r.hi.infinite));
           })
      .def("__str__", &Range::to_string)
      .def("__repr__", [](const Range& r) { return "Range('" + r.to_string() + "')"; });

  m.def(
      "exact", [](py::object v) { return to_python(to_fixed(v)); }, py::arg("value"),
      "The value as the library holds it (the nearest millionth for a float), as a Fraction.");
}

}  // namespace araplus::python
