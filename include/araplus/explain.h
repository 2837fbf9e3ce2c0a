// SPDX-License-Identifier: MIT
// Constraints in words, for people reading a conflict: "Fork is left of Cup on x,
// with a gap in [10,15]" rather than a list of difference edges.
#pragma once

#include <span>
#include <string>

#include "araplus/constraint.h"

namespace araplus {

/// The name of axis `a` (`x`, `y`, `z`).
char axis_name(int a);

/// One sentence that says what `c` requires, naming objects by `names[id]`.
std::string explain(const Constraint& c, std::span<const std::string> names, int dimensions);

}  // namespace araplus
