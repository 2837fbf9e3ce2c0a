// SPDX-License-Identifier: MIT
// Python bindings of araplus/explain.h: a constraint in words.
#include "araplus/explain.h"

#include "common.h"

namespace araplus::python {

void bind_explain(py::module_& m) {
  m.def(
      "explain",
      [](const Constraint& c, const std::vector<std::string>& names, int dimensions) {
        std::visit(
            [&](const auto& w) {
              using T = std::decay_t<decltype(w)>;
              auto need = [&](ObjectId o) {
                if (o.index() >= names.size())
                  throw InvalidConstraint("no name for object " + std::to_string(o.index()));
              };
              if constexpr (std::is_same_v<T, BoxRelation>) {
                need(w.a);
                need(w.b);
              } else {
                need(w.object);
              }
            },
            c.what);
        if (dimensions < 1 || dimensions > kMaxDimensions) {
          throw InvalidConstraint("a problem has 1, 2 or 3 dimensions");
        }
        return explain(c, names, dimensions);
      },
      py::arg("constraint"), py::arg("names"), py::arg("dimensions") = 2,
      "One sentence that says what the constraint requires (objects named by index).");
}

}  // namespace araplus::python
