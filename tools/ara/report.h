// SPDX-License-Identifier: MIT
// What every `ara` command says the same way: an inconsistency as source lines
// with their words (text or JSON), the notes of a placement as codes, plurals.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "araplus/network.h"
#include "araplus/problem.h"
#include "values.h"

namespace ara {

/// A set of input constraints that cannot hold together, and the axis of the
/// contradiction.
struct Conflict {
  std::vector<std::size_t> constraints;  // indices into Problem::constraints, in input order
  int axis = -1;
};

/// The most memory the dense closed matrices of one command may take: 1 GiB.
inline constexpr std::size_t kDenseBytes = std::size_t{1} << 30;

/// Throws Error, before any matrix is allocated, when `command` (recover,
/// render --recover, any command on disjunctions, solve on an axis whose matrix
/// is cheaper than its edges: they need the dense closure, two matrices of
/// (2n + 1)^2 words per axis while closing) would take more than kDenseBytes on
/// `p`: "FILE: solve needs 12.8 GB of distance matrices for 10000 objects (at
/// most 1 GiB, 2895 objects in 2-D); ara check answers scenes of any size".
void require_dense(const araplus::Problem& p, const std::string& file, std::string_view command);

/// The conflict named by a rejected AddResult (from `Network::add_all(p.constraints)`).
Conflict conflict_of(const araplus::Problem& p, const araplus::AddResult& r);

/// `"N thing"` or `"1 thing"` (`things` is the plural: "objects").
std::string count(std::size_t n, std::string_view thing, std::string_view things);

/// The name of the axis (`"x"`), for text and JSON.
std::string axis_text(int axis);

/// Adds `"conflict": [{"line", "column", "text", "words"}, ...]` and
/// `"conflict_axis": "x"` to an object.
void add_conflict(Json& j, const araplus::Problem& p, const Conflict& c);

/// "These N constraints cannot all hold at once (...x axis):", then each line and
/// its words; "This constraint cannot hold (...)" for one.
std::string conflict_text(const araplus::Problem& p, const Conflict& c);

/// What `check`, `solve` and `describe` answer for an inconsistent problem:
/// `{"consistent": false, "dimensions", "conflict", "conflict_axis"}` as JSON,
/// or "FILE: inconsistent." and the conflict as text.
std::string inconsistent(const std::string& file, bool json, const araplus::Problem& p,
                         const Conflict& c);

/// The notes of a placement as codes with parameters, each with its prose:
/// `{"code": "unattainable", "point": "Cup.y-", ..., "text": "..."}` (the codes and
/// their parameters are in docs/ara-format.md; `other` carries the text only).
Json note_codes(const std::vector<std::string>& notes);

}  // namespace ara
