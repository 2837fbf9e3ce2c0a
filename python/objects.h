// SPDX-License-Identifier: MIT
// Objects and constraints from Python for the binding files: an object by id or
// by name, checked against its network or problem before the library sees it.
#pragma once

#include <vector>

#include "araplus/network.h"
#include "araplus/problem.h"
#include "common.h"

namespace araplus::python {

/// `o` (an ObjectId or a name) as an object of `net`; InvalidConstraint otherwise.
ObjectId to_object(const Network& net, py::handle o);
/// The same for a problem.
ObjectId to_object(const Problem& p, py::handle o);
/// Every constraint of an iterable.
std::vector<Constraint> to_constraints(py::handle cs);
/// Throws InvalidConstraint unless every object `c` names is one of `p`'s.
void check_objects(const Problem& p, const Constraint& c);
void check_objects(const Problem& p, const Disjunction& d);

}  // namespace araplus::python
