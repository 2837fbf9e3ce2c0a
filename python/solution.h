// SPDX-License-Identifier: MIT
// A Solution with what Python needs to show it: the network's names and
// dimensions (shared by solve.cpp, recover.cpp and cli.cpp).
#pragma once

#include <string>
#include <vector>

#include "araplus/network.h"
#include "araplus/solve.h"
#include "common.h"

namespace araplus::python {

struct NamedSolution {
  Solution solution;
  std::vector<std::string> names;
  int dims = 2;

  NamedSolution(Solution s, const Network& net);
  /// The box of an object given by name or id; KeyError when there is none.
  DimBox at(py::handle o) const;
};

}  // namespace araplus::python
