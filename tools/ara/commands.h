// SPDX-License-Identifier: MIT
// The `ara` commands (docs/cli.md, docs/ara-format.md): each reads a problem,
// puts its answer in `out` (text, or one line of JSON), and returns the exit
// status of the contract (0 yes, 1 no). Errors are thrown as araplus exceptions
// and turned into messages and exit status 2 by main.
#pragma once

#include <string>

#include "araplus/recover.h"

namespace ara {

/// What every reading command takes: the file (`-` for standard input) and
/// whether to answer in JSON.
struct Input {
  std::string file;
  bool json = false;
  bool strict = false;      // --strict: warnings are errors
  std::string conflicts{};  // check --conflicts K: at most K conflicts (empty: all)
};

/// Reads the problem of `file` (`-`: standard input), printing the reader's
/// warnings on standard error (`FILE:LINE:COLUMN: warning: ...`); with `strict`
/// they are errors instead (thrown as ParseError).
araplus::Problem read_input(const std::string& file, bool strict);

/// `ara check FILE [--json]`: consistency, the admissible range of every point,
/// or the conflict (tools/ara/check.cpp).
int check(const Input& in, std::string& out);

/// `ara solve FILE [--method centered|lower|upper] [--json]` (tools/ara/solve.cpp).
struct SolveOptions {
  Input in;
  std::string method = "centered";
};
int solve(const SolveOptions& o, std::string& out);

/// `ara describe FILE [--json]` (tools/ara/solve.cpp).
int describe(const Input& in, std::string& out);

/// The search options of `recover` and `render --recover`, as given.
struct SearchOptions {
  std::string rigidity = "pairwise";
  std::string grid;               // strict x < y read as x + G <= y; empty: exact
  std::string place = "nearest";  // recover --place nearest|centred
};
/// The library's options; throws Error for an unknown rigidity or a bad grid.
araplus::RecoverOptions recover_options(const SearchOptions& o);

/// `ara recover FILE [--rigidity pairwise|reference] [--grid G] [--json]`: the
/// culprit `At`s to drop, every candidate set's rigidity, and where to put each
/// culprit (tools/ara/recover.cpp). 0 when recovered or already consistent, 1
/// when no recovery exists.
struct RecoverCommand {
  Input in;
  SearchOptions search;
};
int recover(const RecoverCommand& o, std::string& out);

/// `ara render FILE -o OUT.svg|- [--solve|--recover [--rigidity R] [--grid G]]
/// [--png]` (tools/ara/render.cpp): 0 when consistent or recovered, 1 otherwise.
/// With `-o -` the SVG itself is the answer.
struct RenderOptions {
  std::string file;
  bool strict = false;
  std::string output;
  bool solve = false;
  bool recover = false;
  bool png = false;
  SearchOptions search;
};
int render(const RenderOptions& o, std::string& out);

}  // namespace ara
