// SPDX-License-Identifier: MIT
// Python bindings of araplus/rigidity.h: both rigidities of a closed network.
#include "araplus/rigidity.h"

#include "common.h"

namespace araplus::python {

Rigidity to_rigidity(py::handle r) {
  if (py::isinstance<Rigidity>(r)) return r.cast<Rigidity>();
  return parse_rigidity(py::str(r).cast<std::string>());
}

void bind_rigidity(py::module_& m) {
  py::enum_<Rigidity>(m, "Rigidity",
                      "pairwise (the paper's formula) or reference (the authors' code).")
      .value("pairwise", Rigidity::pairwise)
      .value("reference", Rigidity::reference);
  m.def(
      "rigidity",
      [](const Network& net, py::handle kind) { return rigidity(net, to_rigidity(kind)); },
      py::arg("network"), py::arg("kind") = "pairwise",
      "The RMS rigidity of the network, in [0, 1] (the mean over its axes).");
}

}  // namespace araplus::python
