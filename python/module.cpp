// SPDX-License-Identifier: MIT
// The extension module `araplus._araplus`: one binder per library header, in the
// order of the layers (docs/design.md); python/araplus/__init__.py re-exports it.
#include "common.h"

PYBIND11_MODULE(_araplus, m) {
  using namespace araplus::python;
  m.doc() = "ARA+ spatial reasoning (the C++ library araplus); see docs/python.md.";
  bind_error(m);
  bind_bound(m);
  bind_relation(m);
  bind_constraint(m);
  bind_network(m);
  bind_problem(m);
  bind_search(m);
  bind_reader(m);
  bind_explain(m);
  bind_solve(m);
  bind_match(m);
  bind_describe(m);
  bind_rigidity(m);
  bind_recover(m);
  bind_render(m);
  bind_cli(m);
}
