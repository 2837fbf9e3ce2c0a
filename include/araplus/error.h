// SPDX-License-Identifier: MIT
// The library's errors: one root, so a caller can catch everything araplus throws.
#pragma once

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

/// One problem found in a text, at a place.
struct Diagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;

  /// `FILE:LINE:COLUMN: error: MESSAGE`.
  std::string to_string() const {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message;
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

}  // namespace araplus
