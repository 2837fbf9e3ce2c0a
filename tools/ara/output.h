// SPDX-License-Identifier: MIT
// Checked writes for the command line: an answer that cannot be written in full
// (a full disk, a closed pipe) is an error, never a silent exit 0.
#pragma once

#include <string>
#include <string_view>

#include "araplus/error.h"

namespace ara {

/// A write that failed; the answer is lost, so there is no point in writing an
/// error about it to the same place.
class WriteError : public araplus::Error {
 public:
  using Error::Error;
};

/// Writes all of `text` to standard output. Throws WriteError("cannot write the
/// answer to standard output: REASON") when the system refuses any of it.
void write_stdout(std::string_view text);

/// Writes `text` to the file `path` through a temporary file in the same
/// directory, renamed over `path` once complete: `path` is either untouched or
/// holds all of `text`. An existing `path` that is not a regular file (a device,
/// a pipe) is written in place. Throws Error("cannot write PATH: REASON").
void write_file(const std::string& path, std::string_view text);

}  // namespace ara
