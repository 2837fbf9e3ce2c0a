// SPDX-License-Identifier: MIT
// What every binding file shares: values in the user's units between Python and
// the library (int, float, fractions.Fraction, decimal strings in; Fraction out),
// ranges, axes and sides, and the boxes and regions that know their dimensions.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "araplus/bound.h"
#include "araplus/edges.h"
#include "araplus/rigidity.h"
#include "araplus/solve.h"

namespace araplus::python {

namespace py = pybind11;

/// A coordinate from Python: an int, a float (the nearest millionth), a
/// fractions.Fraction or any rational with integer numerator and denominator
/// (exactly), a decimal.Decimal or a decimal string (exactly). Throws RangeError
/// for NaN, infinities, out-of-range or inexact values, TypeError for anything else
/// (a bool included).
Fixed to_fixed(py::handle value);
/// The exact value as a fractions.Fraction.
py::object to_python(Fixed f);

/// A range from Python: a Range, a string in the format's notation (`[5,20]`,
/// `(0,inf)`), a pair `(lo, hi)` (closed; an infinite end is open), or one number
/// (that value only). Throws RangeError or TypeError like `to_fixed`.
Range to_range(py::handle value);

/// An axis from Python: its index or its name (`x`, `y`, `z`). Not checked against
/// a network's dimensions (the network does that).
int to_axis(py::handle value);
/// A side from Python: Side, or `start`/`end` (`-`/`+`).
Side to_side(py::handle value);

/// A box of `dims` dimensions: what Python sees of a Box.
struct DimBox {
  Box box;
  int dims = 2;
};
/// A region of `dims` dimensions.
struct DimRegion {
  Region region;
  int dims = 2;
};
/// A box from Python: a Box, or a sequence of one `(start, end)` pair per axis.
Box to_box(py::handle value, int dims);

/// A rigidity from Python: Rigidity, or its name (`pairwise`, `reference`).
Rigidity to_rigidity(py::handle r);

/// The binders, one per library header, called by module.cpp in layer order.
void bind_error(py::module_& m);
void bind_bound(py::module_& m);
void bind_relation(py::module_& m);
void bind_constraint(py::module_& m);
void bind_network(py::module_& m);
void bind_problem(py::module_& m);
void bind_search(py::module_& m);
void bind_reader(py::module_& m);
void bind_explain(py::module_& m);
void bind_solve(py::module_& m);
void bind_match(py::module_& m);
void bind_describe(py::module_& m);
void bind_rigidity(py::module_& m);
void bind_recover(py::module_& m);
void bind_render(py::module_& m);
void bind_cli(py::module_& m);

}  // namespace araplus::python
