// SPDX-License-Identifier: MIT
// The reader of the `.ara` problem format (docs/ara-format.md): text in, a
// Problem out, or every error found with its file, line and column.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "araplus/problem.h"

namespace araplus {

/// What a read takes in at most (docs/ara-format.md, "Limits"). Each bounds the
/// time or the memory of a read whatever the input; the first line that passes
/// one is refused with an error there, and nothing after it is read.
struct ReadLimits {
  std::uint64_t file_bytes = std::uint64_t{1} << 32;  ///< the whole input
  std::size_t line_bytes = std::size_t{1} << 20;      ///< one line, without its newline
  std::size_t objects = 1'000'000;
  std::size_t constraints = 4'000'000;
  std::size_t errors = 100;    ///< errors reported before the read stops
  std::size_t warnings = 100;  ///< warnings reported; one more says how many are left out
};

struct ReadOptions {
  /// Warnings (a name used once, names that differ only in case) are errors.
  bool strict = false;
  ReadLimits limits{};
};

/// Reads a whole problem. `file` names the text in diagnostics. Never half-reads:
/// throws ParseError with every error found, one Diagnostic each, in order.
/// Every constraint keeps its SourceLocation (file, line, column, the line's text);
/// the warnings are in `Problem::warnings` (with `strict`, they are errors).
Problem read_problem(std::string_view text, std::string_view file = "<input>",
                     const ReadOptions& options = {});

/// Reads the file at `path` (`-`: standard input, named `<stdin>`) a line at a
/// time, so memory stays bounded by the limits whatever the input. Throws Error
/// with the reason when it cannot be read (the system's words, as for a missing
/// file, a directory or a closed standard input), ParseError when it is malformed.
Problem read_problem_file(const std::string& path, const ReadOptions& options = {});

}  // namespace araplus
