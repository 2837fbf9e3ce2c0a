// SPDX-License-Identifier: MIT
// The library's errors: one root, so a caller can catch everything araplus throws.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace araplus {

/// The root of every exception the library throws. The library never prints.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A number or a sum outside the exact range (see `Fixed`).
class RangeError : public Error {
 public:
  using Error::Error;
};

/// A constraint that is malformed (a non-convex relation, bounds on a
/// disjunction, an empty range, an unknown object); raised before anything changes.
class InvalidConstraint : public Error {
 public:
  using Error::Error;
};

/// How bad a Diagnostic is: an error stops the read; a warning (a likely slip,
/// such as a misspelt name) does not, unless the read is strict.
enum class Severity { error, warning };

/// One problem found in a text, at a place. Lines and columns count from 1;
/// they are 64-bit so that no input can wrap them.
struct Diagnostic {
  std::string file;
  std::int64_t line = 0;
  std::int64_t column = 0;
  std::string message;
  Severity severity = Severity::error;

  /// `FILE:LINE:COLUMN: error: MESSAGE` (or `warning:`).
  std::string to_string() const {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) +
           (severity == Severity::warning ? ": warning: " : ": error: ") + message;
  }
};

/// A text that could not be read; carries every problem found, in order.
class ParseError : public Error {
 public:
  explicit ParseError(std::vector<Diagnostic> diagnostics)
      : Error(diagnostics.empty() ? "parse error" : diagnostics.front().to_string()),
        diagnostics_(std::move(diagnostics)) {}
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A RangeError raised by a constraint that was read from text: the message is
/// `FILE:LINE:COLUMN: error: ...`, and `diagnostic()` gives the parts, so a
/// command reports it like a ParseError.
class LocatedRangeError : public RangeError {
 public:
  explicit LocatedRangeError(Diagnostic d) : RangeError(d.to_string()), diagnostic_(std::move(d)) {}
  const Diagnostic& diagnostic() const { return diagnostic_; }

 private:
  Diagnostic diagnostic_;
};

/// A search that stopped at a limit its caller set (a culprit search past its
/// number of candidate sets or its time), rather than answer late or at
/// unbounded size. Nothing is answered; the message names the limit.
class SearchLimitError : public Error {
 public:
  using Error::Error;
};

}  // namespace araplus
