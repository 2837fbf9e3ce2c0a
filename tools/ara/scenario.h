// SPDX-License-Identifier: MIT
// What the commands say about a problem with disjunctions (search.h): the
// scenario found, by line, and a conflict among constraints of both kinds.
#pragma once

#include <optional>
#include <string>

#include "araplus/problem.h"
#include "araplus/search.h"
#include "values.h"

namespace ara {

/// A problem with disjunctions, decided: the search's result and, when
/// consistent, the scenario as a problem of the convex kind.
struct Decided {
  araplus::SearchResult result;
  std::optional<araplus::Problem> scenario;
};
Decided decide(const araplus::Problem& p);

/// `<{b,m}, *>`: one disjunct in the format's notation.
std::string disjunct_text(const araplus::Disjunct& d, int dimensions);

/// `[{"line", "column", "text", "disjunct", "relation"}, ...]`: the disjunct
/// chosen for each disjunctive constraint, in input order.
Json scenario_json(const araplus::Problem& p, const araplus::SearchResult& r);
/// `{"nodes", "backtracks", "backjumps", "nogoods", "pruned", "forced"}`.
Json search_json(const araplus::SearchStats& s);
/// "Scenario found (...):" and a line per disjunctive constraint.
std::string scenario_text(const araplus::Problem& p, const araplus::SearchResult& r);

/// What check, solve and describe answer for a problem with disjunctions and no
/// consistent scenario: an irreducible conflict among its constraints of both
/// kinds (found by search), as `conflict` with `conflict_axis` null, or as text.
std::string disjunctive_inconsistent(const std::string& file, bool json, const araplus::Problem& p,
                                     bool with_search);

/// Inserts `"key": value` at the end of a one-line JSON object answer.
void append_key(std::string& answer, const std::string& key, const Json& value);

}  // namespace ara
