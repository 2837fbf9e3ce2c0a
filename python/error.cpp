// SPDX-License-Identifier: MIT
// Python bindings of araplus/error.h: the library's exceptions as Python ones
// (Error, RangeError, InvalidConstraint, ParseError with every Diagnostic).
#include "araplus/error.h"

#include "common.h"

namespace araplus::python {

namespace {

// The exception types live as long as the interpreter: kept, never released.
PyObject* new_type(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string full = std::string("araplus.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

PyObject* error_type = nullptr;
PyObject* range_type = nullptr;
PyObject* invalid_type = nullptr;
PyObject* limit_type = nullptr;
PyObject* parse_type = nullptr;

}  // namespace

void bind_error(py::module_& m) {
  py::enum_<Severity>(m, "Severity")
      .value("error", Severity::error)
      .value("warning", Severity::warning);
  py::class_<Diagnostic>(m, "Diagnostic", "One problem found in a text, at a place.")
      .def(py::init([](std::string file, std::int64_t line, std::int64_t column,
                       std::string message, Severity severity) {
             return Diagnostic{std::move(file), line, column, std::move(message), severity};
           }),
           py::arg("file"), py::arg("line"), py::arg("column"), py::arg("message"),
           py::arg("severity") = Severity::error)
      .def_readonly("file", &Diagnostic::file)
      .def_readonly("line", &Diagnostic::line)
      .def_readonly("column", &Diagnostic::column)
      .def_readonly("message", &Diagnostic::message)
      .def_readonly("severity", &Diagnostic::severity)
      .def("__str__", &Diagnostic::to_string)
      .def("__repr__", [](const Diagnostic& d) { return "Diagnostic('" + d.to_string() + "')"; });

  error_type = new_type(m, "Error", PyExc_Exception, "The root of every error of araplus.");
  range_type = new_type(m, "RangeError", error_type,
                        "A number outside the exact range (or NaN, or an infinity where a "
                        "finite value is needed).");
  invalid_type = new_type(m, "InvalidConstraint", error_type,
                          "A malformed constraint or an object of another network; nothing "
                          "changed.");
  limit_type = new_type(m, "SearchLimitError", error_type,
                        "A search stopped at a limit its caller set (max_candidates, timeout).");
  parse_type = new_type(m, "ParseError", error_type,
                        "A text that could not be read: `diagnostics` holds every problem "
                        "found, in order.");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      py::object exc =
          py::reinterpret_steal<py::object>(PyObject_CallFunction(parse_type, "s", e.what()));
      if (!exc) return;  // the call set its own error
      exc.attr("diagnostics") = py::cast(e.diagnostics());
      PyErr_SetObject(parse_type, exc.ptr());
    } catch (const RangeError& e) {
      PyErr_SetString(range_type, e.what());
    } catch (const InvalidConstraint& e) {
      PyErr_SetString(invalid_type, e.what());
    } catch (const SearchLimitError& e) {
      PyErr_SetString(limit_type, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error_type, e.what());
    } catch (const py::cast_error& e) {
      // A value of the wrong type where the library needs an id or a sequence.
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
}

}  // namespace araplus::python
