// SPDX-License-Identifier: MIT
// The `ara` commands: each reads a problem, answers on `out`, and returns the exit
// status of the format contract (0 yes, 1 no, 2 bad input or usage). Errors are
// thrown as araplus exceptions and turned into messages by main.
#pragma once

#include <iosfwd>
#include <string>

#include "araplus/recover.h"

namespace ara {

/// Every option of every command; each command reads the ones it takes.
struct Options {
  std::string command;
  std::string file;
  bool json = false;
  std::string method = "centered";    // solve: centered | lower | upper
  std::string rigidity = "pairwise";  // recover: pairwise | reference
  std::string grid;                   // recover: strict x < y read as x + G <= y
  std::string output;                 // render: -o OUT.svg
  bool png = false;                   // render
  bool solve = false;                 // render --solve
  bool recover = false;               // render --recover
};

int check(const Options& o, std::ostream& out);
/// `ara solve FILE [--method centered|lower|upper] [--json]` (tools/ara/solve.cpp).
int solve(const Options& o, std::ostream& out);
/// `ara describe FILE [--json]` (tools/ara/solve.cpp).
int describe(const Options& o, std::ostream& out);
/// `ara recover FILE [--json] [--rigidity pairwise|reference] [--grid G]`: the culprit
/// `At`s to drop, every candidate set's rigidity, and where to put each culprit
/// (tools/ara/recover.cpp). 0 when recovered or already consistent, 1 when no
/// recovery exists.
int recover(const Options& o, std::ostream& out);
/// The search options of `recover` and `render --recover` (--rigidity, --grid).
araplus::RecoverOptions recover_options(const Options& o);
/// `ara render FILE -o OUT.svg [--solve|--recover] [--png]` (tools/ara/render.cpp):
/// 0 when consistent or recovered, 1 otherwise.
int render(const Options& o, std::ostream& out);

}  // namespace ara
