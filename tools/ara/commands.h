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
  bool hull = false;        // check --hull: the range of every point over all scenarios
};

/// Reads the problem of `file` (`-`: standard input), printing the reader's
/// warnings on standard error (`FILE:LINE:COLUMN: warning: ...`); with `strict`
/// they are errors instead (thrown as ParseError).
araplus::Problem read_input(const std::string& file, bool strict);

/// `ara check FILE [--json]`: consistency, the admissible range of every point,
/// or the conflict (tools/ara/check.cpp).
int check(const Input& in, std::string& out);
/// The same answer for a problem already read (`in.file` names it in the text;
/// `in.strict` is not used). Also what the Python bindings' `to_dict` runs.
int check_answer(araplus::Problem p, const Input& in, std::string& out);

/// `check` on a problem with disjunctions: decided by search (search.h); the
/// scenario found, by line, and the ranges within it; or a conflict among
/// constraints of both kinds.
int disjunctive_check(const araplus::Problem& p, const Input& in, std::string& out);

/// `ara solve FILE [--method centered|lower|upper] [--json]` (tools/ara/solve.cpp).
struct SolveOptions {
  Input in;
  std::string method = "centered";
};
int solve(const SolveOptions& o, std::string& out);
/// The same for a problem already read (`o.in.file` names it).
int solve_answer(const araplus::Problem& p, const SolveOptions& o, std::string& out);

/// `ara describe FILE [--json]` (tools/ara/solve.cpp).
int describe(const Input& in, std::string& out);
/// The same for a problem already read (`in.file` names it).
int describe_answer(const araplus::Problem& p, const Input& in, std::string& out);

/// The search options of `recover` and `render --recover`, as given.
struct SearchOptions {
  std::string rigidity = "pairwise";
  std::string grid;                     // strict x < y read as x + G <= y; empty: exact
  std::string place = "nearest";        // recover --place nearest|centred
  std::string max_candidates = "1000";  // list at most N culprit sets (0: no limit)
  std::string timeout = "60";           // seconds of search (0: none)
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
/// The same for a problem already read (`o.in.file` names it).
int recover_answer(const araplus::Problem& p, const RecoverCommand& o, std::string& out);

/// `ara render FILE -o OUT.svg|- [--solve|--recover [--rigidity R] [--grid G]]
/// [--png] [--size WxH] [--objects NAMES] [--crop x0,y0,x1,y1] [--slice z=LO,HI]
/// [--labels all|none|auto]` (tools/ara/render.cpp): 0 when consistent or recovered, 1 otherwise.
/// With `-o -` the SVG itself is the answer.
struct RenderOptions {
  std::string file;
  bool strict = false;
  std::string output;
  bool solve = false;
  bool recover = false;
  bool png = false;
  SearchOptions search;
  // What part, how big, which labels (docs/render.md), as given; empty: the default.
  std::string objects;          // NAME,NAME,...
  std::string crop;             // x0,y0,x1,y1 (1-D: t0,t1)
  std::string size;             // WxH
  std::string slice;            // z=LO,HI
  std::string labels = "auto";  // all | none | auto
};
int render(const RenderOptions& o, std::string& out);
/// The same for a problem already read (`o.file` names it in the title).
int render_answer(const araplus::Problem& p, const RenderOptions& o, std::string& out);

}  // namespace ara
