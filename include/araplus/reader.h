// SPDX-License-Identifier: MIT
// The reader of the `.ara` problem format (docs/ara-format.md): text in, a
// Problem out, or every error found with its file, line and column.
#pragma once

#include <string>
#include <string_view>

#include "araplus/problem.h"

namespace araplus {

/// Reads a whole problem. `file` names the text in diagnostics. Never half-reads:
/// throws ParseError with every error found, one Diagnostic each, in order.
/// Every constraint keeps its SourceLocation (file, line, column, the line's text).
Problem read_problem(std::string_view text, std::string_view file = "<input>");

/// Reads the file at `path` (`-`: standard input). Throws Error when it cannot be
/// read, ParseError when it is malformed.
Problem read_problem_file(const std::string& path);

}  // namespace araplus
