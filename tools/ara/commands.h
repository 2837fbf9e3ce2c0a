// SPDX-License-Identifier: MIT
// The `ara` commands: each reads a problem, answers, and returns the exit status
// of the format contract (0 yes, 1 no, 2 bad input or usage).
#pragma once

#include <iosfwd>
#include <string>

namespace ara {

struct Options {
  std::string command;
  std::string file;
  bool json = false;
};

int check(const Options& o, std::ostream& out);

}  // namespace ara
