// SPDX-License-Identifier: MIT
// Helpers shared by the `ara` commands: reading a problem into a network, and
// reporting an inconsistency as source lines (text or JSON) the same way everywhere.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "araplus/network.h"
#include "araplus/problem.h"
#include "json.h"

namespace ara {

/// `-` and `+`, the sides of an interval as the format names them.
inline constexpr const char* kSide[2] = {"-", "+"};

/// The indices in `p.constraints` of the constraints named by a rejected
/// AddResult (from `Network::add_all(p.constraints)`), in input order.
std::vector<std::size_t> conflict_indices(const araplus::Problem& p, const araplus::AddResult& r);

/// The constraints of the problem named by a rejected AddResult (from
/// `Network::add_all(p.constraints)`), in input order.
std::vector<const araplus::Constraint*> conflicting(const araplus::Problem& p,
                                                    const araplus::AddResult& r);

/// `"conflict": [{"line": 7, "text": "..."}, ...]` into an open object.
void write_conflict_json(JsonWriter& j, const std::vector<const araplus::Constraint*>& cs);

/// "These N constraints cannot all hold at once ...", one line and explanation each.
void write_conflict_text(std::ostream& out, const araplus::Problem& p, const araplus::AddResult& r);

}  // namespace ara
