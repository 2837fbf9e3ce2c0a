// SPDX-License-Identifier: MIT
// What the commands say about a problem with disjunctions (search.h): the
// scenario found, by line, and a conflict among constraints of both kinds.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "araplus/problem.h"
#include "araplus/search.h"
#include "report.h"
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
/// chosen for each disjunctive constraint (`scenario[j]` for
/// `p.disjunctions[j]`), in input order.
Json scenario_json(const araplus::Problem& p, std::span<const std::size_t> scenario);

/// The disjunct chosen for each of `p.disjunctions` in `scenario`, a problem
/// made by `scenario_problem(p, ...)` or `recovery_scenario(p)` (its constraints
/// past `p.constraints` are the chosen disjuncts, in order). Throws Error for
/// a problem of another layout.
std::vector<std::size_t> chosen_disjuncts(const araplus::Problem& p,
                                          const araplus::Problem& scenario);
/// Whether a problem of the convex kind (a scenario: no disjunctions) is
/// consistent.
bool consistent(const araplus::Problem& convex);
/// The convex constraints of `p` alone (no disjunctions) and their first
/// conflict, when they are inconsistent already: the answer is then the one
/// without disjunctions.
std::optional<std::pair<araplus::Problem, Conflict>> convex_conflict(const araplus::Problem& p);

/// The conflict `check` names for an inconsistent `p` (the convex one, else an
/// irreducible conflict by search), as indices of the constraints of `p`'s
/// scenarios (`scenario_problem`: the convex constraints, then one per
/// disjunction).
std::vector<std::size_t> scenario_conflict(const araplus::Problem& p);

/// `{"nodes", "backtracks", "backjumps", "nogoods", "pruned", "forced"}`.
Json search_json(const araplus::SearchStats& s);
/// "Scenario found (...):" and a line per disjunctive constraint.
std::string scenario_text(const araplus::Problem& p, const araplus::SearchResult& r);
/// The lines of `scenario_text` after its first: per disjunctive constraint,
/// its line and the disjunct chosen.
std::string scenario_lines(const araplus::Problem& p, std::span<const std::size_t> scenario);

/// What check, solve and describe answer for a problem with disjunctions and no
/// consistent scenario: an irreducible conflict among its constraints of both
/// kinds (found by search), as `conflict` with `conflict_axis` null, or as text.
std::string disjunctive_inconsistent(const std::string& file, bool json, const araplus::Problem& p,
                                     bool with_search);

/// Inserts `"key": value` at the end of a one-line JSON object answer.
void append_key(std::string& answer, const std::string& key, const Json& value);

}  // namespace ara
