// SPDX-License-Identifier: MIT
// Python bindings of araplus/render.h: a picture of a problem as an SVG string.
// (The command line's pictures, with placements and recoveries, are `render` in
// python/cli.cpp.)
#include "araplus/render.h"

#include "common.h"
#include "objects.h"

namespace araplus::python {

void bind_render(py::module_& m) {
  m.def(
      "render_drawing",
      [](const Problem& p, const Network* net, std::string title, std::vector<std::string> legend,
         std::vector<std::size_t> conflict) {
        if (net && (!(net->family() == p.family) || net->object_count() != p.names.size())) {
          throw InvalidConstraint("the network is not the problem's");
        }
        for (std::size_t i : conflict) {
          if (i >= p.constraints.size())
            throw InvalidConstraint("no constraint " + std::to_string(i));
        }
        Drawing d;
        d.problem = &p;
        d.network = net;
        d.title = std::move(title);
        d.legend = std::move(legend);
        d.conflict = std::move(conflict);
        py::gil_scoped_release unlocked;
        return render_svg(d);
      },
      py::arg("problem"), py::arg("network") = nullptr, py::arg("title") = "",
      py::arg("legend") = std::vector<std::string>{},
      py::arg("conflict") = std::vector<std::size_t>{},
      "The SVG of a problem, with the bounds of its network (the problem's own) and "
      "the constraints `conflict` (indices) listed.");
}

}  // namespace araplus::python
