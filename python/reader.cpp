// SPDX-License-Identifier: MIT
// Python bindings of araplus/reader.h: `.ara` text and files in, a Problem out,
// or ParseError with every diagnostic.
#include "araplus/reader.h"

#include "common.h"

namespace araplus::python {

void bind_reader(py::module_& m) {
  py::class_<ReadLimits>(m, "ReadLimits", "What a read takes in at most.")
      .def(py::init<>())
      .def_readwrite("file_bytes", &ReadLimits::file_bytes)
      .def_readwrite("line_bytes", &ReadLimits::line_bytes)
      .def_readwrite("objects", &ReadLimits::objects)
      .def_readwrite("constraints", &ReadLimits::constraints)
      .def_readwrite("errors", &ReadLimits::errors)
      .def_readwrite("warnings", &ReadLimits::warnings);
  py::class_<ReadOptions>(m, "ReadOptions")
      .def(py::init([](bool strict, std::optional<ReadLimits> limits) {
             return ReadOptions{strict, limits.value_or(ReadLimits{})};
           }),
           py::arg("strict") = false, py::arg("limits") = py::none())
      .def_readwrite("strict", &ReadOptions::strict)
      .def_readwrite("limits", &ReadOptions::limits);

  m.def(
      "read",
      [](const std::string& text, const std::string& file, bool strict,
         std::optional<ReadOptions> options) {
        ReadOptions o = options.value_or(ReadOptions{});
        o.strict = o.strict || strict;
        py::gil_scoped_release unlocked;
        return read_problem(text, file, o);
      },
      py::arg("text"), py::arg("file") = "<input>", py::arg("strict") = false,
      py::arg("options") = py::none(),
      "Reads a problem from `.ara` text; raises ParseError with every diagnostic.");
  m.def(
      "read_file",
      [](const std::string& path, bool strict, std::optional<ReadOptions> options) {
        ReadOptions o = options.value_or(ReadOptions{});
        o.strict = o.strict || strict;
        py::gil_scoped_release unlocked;
        return read_problem_file(path, o);
      },
      py::arg("path"), py::arg("strict") = false, py::arg("options") = py::none(),
      "Reads a `.ara` file (`-`: standard input).");
}

}  // namespace araplus::python
