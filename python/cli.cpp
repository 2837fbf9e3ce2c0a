// SPDX-License-Identifier: MIT
// The command line's answers for a Problem in memory (tools/ara/commands.h), so
// that `to_dict()` is exactly `ara COMMAND --json` and pictures are `ara render`'s:
// the JSON and the SVG are written once, by the command line's code.
#include "commands.h"
#include "common.h"
#include "scenario.h"

namespace araplus::python {

namespace {

using Answer = std::pair<int, std::string>;

std::string grid_text(py::handle grid) {
  return grid.is_none() ? std::string() : to_fixed(grid).to_string();
}

std::string rigidity_text(py::handle r) { return std::string(to_string(to_rigidity(r))); }

}  // namespace

void bind_cli(py::module_& m) {
  m.def(
      "_check",
      [](const Problem& p, const std::string& file, bool json, bool hull) {
        Answer a;
        ara::Input in{file, json};
        in.hull = hull;
        py::gil_scoped_release unlocked;
        a.first = ara::check_answer(p, in, a.second);
        return a;
      },
      py::arg("problem"), py::arg("file") = "<input>", py::arg("json") = true,
      py::arg("hull") = false);
  m.def(
      "_solve",
      [](const Problem& p, const std::string& file, bool json, const std::string& method) {
        Answer a;
        py::gil_scoped_release unlocked;
        ara::SolveOptions o;  // member by member: GCC 12 warns on the nested braces
        o.in.file = file;
        o.in.json = json;
        o.method = method;
        a.first = ara::solve_answer(p, o, a.second);
        return a;
      },
      py::arg("problem"), py::arg("file") = "<input>", py::arg("json") = true,
      py::arg("method") = "centered");
  m.def(
      "_describe",
      [](const Problem& p, const std::string& file, bool json) {
        Answer a;
        py::gil_scoped_release unlocked;
        a.first = ara::describe_answer(p, ara::Input{file, json}, a.second);
        return a;
      },
      py::arg("problem"), py::arg("file") = "<input>", py::arg("json") = true);
  m.def(
      "_recover",
      [](const Problem& p, const std::string& file, bool json, py::handle rigidity,
         py::handle grid) {
        const ara::RecoverCommand o{{file, json}, {rigidity_text(rigidity), grid_text(grid)}};
        Answer a;
        py::gil_scoped_release unlocked;
        a.first = ara::recover_answer(p, o, a.second);
        return a;
      },
      py::arg("problem"), py::arg("file") = "<input>", py::arg("json") = true,
      py::arg("rigidity") = "pairwise", py::arg("grid") = py::none());
  m.def(
      "_chosen_disjuncts",
      [](const Problem& p, const Problem& scenario) { return ara::chosen_disjuncts(p, scenario); },
      py::arg("problem"), py::arg("scenario"));
  m.def(
      "_render",
      [](const Problem& p, const std::string& file, const std::string& output, bool solve,
         bool recover, py::handle rigidity, py::handle grid, bool png) {
        ara::RenderOptions o;
        o.file = file;
        o.output = output;
        o.solve = solve;
        o.recover = recover;
        o.png = png;
        o.search = {rigidity_text(rigidity), grid_text(grid)};
        Answer a;
        py::gil_scoped_release unlocked;
        a.first = ara::render_answer(p, o, a.second);
        return a;
      },
      py::arg("problem"), py::arg("file") = "<input>", py::arg("output") = "-",
      py::arg("solve") = false, py::arg("recover") = false, py::arg("rigidity") = "pairwise",
      py::arg("grid") = py::none(), py::arg("png") = false);
}

}  // namespace araplus::python
