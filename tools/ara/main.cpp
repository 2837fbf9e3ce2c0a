// SPDX-License-Identifier: MIT
// `ara COMMAND [OPTIONS] FILE`: the command line of the format contract. Each
// command takes only its own options (CLI11); a usage error prints the usage of
// the command and exits 2. The library's exceptions become messages on standard
// error (and, with --json, one JSON object on standard output) and exit status 2.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>

#include "araplus/error.h"
#include "commands.h"
#include "heap.h"
#include "output.h"
#include "values.h"

namespace {

constexpr const char* kExitStatus =
    "FILE may be - for standard input.\n"
    "Exit status: 0 yes (consistent, solved, recovered), 1 no, 2 bad input or usage, 3 a search "
    "limit (--max-candidates, --timeout) reached.";

constexpr const char* kSynopsis =
    "Each command takes only its own options (ara COMMAND --help):\n"
    "  ara check FILE [--conflicts K] [--hull] [--json]\n"
    "  ara solve FILE [--method centered|lower|upper] [--json]\n"
    "  ara describe FILE [--json]\n"
    "  ara recover FILE [--rigidity pairwise|reference] [--grid G] [--place nearest|centred] "
    "[--json]\n"
    "  ara render FILE -o OUT.svg|- [--solve | --recover [--rigidity R] [--grid G]] [--png]\n"
    "             [--size WxH] [--objects NAMES] [--crop x0,y0,x1,y1] [--slice z=LO,HI]\n"
    "             [--labels all|none|auto]\n";

// Everything the command line can be asked, one member per command.
struct Request {
  ara::Input check;
  ara::SolveOptions solve;
  ara::Input describe;
  ara::RecoverCommand recover;
  ara::RenderOptions render;
};

void add_input(CLI::App* command, ara::Input& in) {
  command->add_option("FILE", in.file, "the .ara problem (- for standard input)")->required();
  command->add_flag("--json", in.json, "answer as one line of JSON (docs/ara-format.md)");
  command->add_flag("--strict", in.strict, "treat the reader's warnings as errors");
}

void add_search(CLI::App* command, ara::SearchOptions& s) {
  command
      ->add_option("--rigidity", s.rigidity,
                   "pairwise (the paper's formula, default) or reference (its implementation)")
      ->option_text("R");
  command->add_option("--grid", s.grid, "read strict x < y as x + G <= y (G >= 0; default exact)")
      ->option_text("G");
  command
      ->add_option("--max-candidates", s.max_candidates,
                   "list at most N culprit sets; past it, independent groups are given as a "
                   "product (default 1000; 0: no limit)")
      ->option_text("N");
  command
      ->add_option("--timeout", s.timeout,
                   "stop the culprit search after S seconds, exit 3 (default 60; 0: none)")
      ->option_text("S");
}

// Help without CLI11's type names and option relations: `--grid G`, `FILE`.
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    return opt->get_option_text().empty() ? "" : " " + opt->get_option_text();
  }
};

void say(std::FILE* to, const std::string& text) { std::fputs(text.c_str(), to); }

// The help of `app`, a command or the whole program, with its full usage line.
std::string help(const CLI::App& app) { return app.get_parent() ? app.help("ara") : app.help(); }

// An error as the contract's JSON: `{"errors": [{"file", "line", "column", "message"}]}`
// (a usage error has no file: null).
void errors_json(const std::vector<araplus::Diagnostic>& ds, bool has_file = true) {
  ara::Json list = ara::Json::array();
  for (const auto& d : ds) {
    list.push_back({{"file", has_file ? ara::Json(d.file) : ara::Json(nullptr)},
                    {"line", d.line > 0 ? ara::Json(d.line) : ara::Json(nullptr)},
                    {"column", d.column > 0 ? ara::Json(d.column) : ara::Json(nullptr)},
                    {"message", d.message}});
  }
  try {
    ara::write_stdout(ara::dump({{"errors", std::move(list)}}) + "\n");
  } catch (const ara::WriteError&) {
    // The message is on standard error already.
  }
}

// The usage error of `app` (the command that failed, or the whole program);
// with --json on the command line, also as the contract's JSON.
int usage_error(const CLI::App& app, const std::string& why, bool json) {
  say(stderr, fmt::format("ara: {}\n{}", why, help(app)));
  if (json) errors_json({araplus::Diagnostic{"", 0, 0, why}}, false);
  return 2;
}

// CLI11's complaint in the words of the format contract's usage errors.
std::string why(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    std::vector<std::string> extra = app.remaining();
    if (!extra.empty()) {
      const std::string& a = extra.front();
      return a.size() > 1 && a[0] == '-' ? "unknown option " + a : "unexpected argument " + a;
    }
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e) && std::string(e.what()).starts_with("FILE")) {
    return "no file given";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    const std::string what = e.what();
    return "option " + what.substr(0, what.find(':')) + " needs a value";
  }
  return e.what();
}

// The commands as CLI11 subcommands, each with only its own options, parsed into `q`.
struct Commands {
  CLI::App* check;
  CLI::App* solve;
  CLI::App* describe;
  CLI::App* recover;
  CLI::App* render;
};

Commands define(CLI::App& app, Request& q) {
  app.formatter(std::make_shared<Formatter>());
  app.footer(std::string(kSynopsis) + kExitStatus);
  app.require_subcommand(1);
  app.fallthrough(false);

  CLI::App* check = app.add_subcommand(
      "check", "is the network consistent; the admissible range of every point, or the conflict");
  add_input(check, q.check);
  check
      ->add_option("--conflicts", q.check.conflicts,
                   "list at most K disjoint conflicts of an inconsistent network (default all)")
      ->option_text("K");
  check->add_flag("--hull", q.check.hull,
                  "with disjunctions: the range of every point over all scenarios, not only the "
                  "one found");

  CLI::App* solve =
      app.add_subcommand("solve", "one placement of every object that satisfies every constraint");
  add_input(solve, q.solve.in);
  solve
      ->add_option("--method", q.solve.method,
                   "centered (the paper's Section V, default), lower or upper")
      ->option_text("M");

  CLI::App* describe = app.add_subcommand(
      "describe", "the atomic relation between each pair of exactly placed objects");
  add_input(describe, q.describe);

  CLI::App* recover = app.add_subcommand(
      "recover",
      "which observed objects to move (culprit At constraints), each candidate's rigidity, and "
      "where to put them");
  add_input(recover, q.recover.in);
  add_search(recover, q.recover.search);
  recover
      ->add_option("--place", q.recover.search.place,
                   "nearest (the least move, sizes kept; default) or centred (Section V)")
      ->option_text("P");

  CLI::App* render = app.add_subcommand(
      "render", "a picture: objects, admissible regions, the centred placement or the recovery");
  render->add_option("FILE", q.render.file, "the .ara problem (- for standard input)")->required();
  render->add_flag("--strict", q.render.strict, "treat the reader's warnings as errors");
  // -o and the choice of --solve or --recover are checked by the command, with
  // the contract's messages.
  render->add_option("-o", q.render.output, "the SVG to write (- for standard output; required)")
      ->option_text("OUT.svg");
  render->add_flag("--solve", q.render.solve, "draw the centred placement");
  CLI::Option* with_recover = render->add_flag(
      "--recover", q.render.recover, "draw the recovery of an inconsistent scene (or --solve)");
  add_search(render, q.render.search);
  for (const char* name : {"--rigidity", "--grid", "--max-candidates", "--timeout"}) {
    render->get_option(name)->needs(with_recover);
  }
  render->add_flag("--png", q.render.png, "also write OUT.png (rsvg-convert)");
  render
      ->add_option("--size", q.render.size, "the canvas in pixels (default: grows with the scene)")
      ->option_text("WxH");
  render->add_option("--objects", q.render.objects, "draw only these objects (comma-separated)")
      ->option_text("NAMES");
  render->add_option("--crop", q.render.crop, "show only this part of the plane (1-D: t0,t1)")
      ->option_text("x0,y0,x1,y1");
  render->add_option("--slice", q.render.slice, "3-D: only the objects meeting this z band")
      ->option_text("z=LO,HI");
  render->add_option("--labels", q.render.labels, "auto (default: no overlaps), all or none")
      ->option_text("L");

  for (CLI::App* command : app.get_subcommands({})) command->footer(kExitStatus);
  return {check, solve, describe, recover, render};
}

// The FILE of the parsed command.
const std::string& input_file(const Commands& c, const Request& q) {
  if (c.check->parsed()) return q.check.file;
  if (c.solve->parsed()) return q.solve.in.file;
  if (c.describe->parsed()) return q.describe.file;
  if (c.recover->parsed()) return q.recover.in.file;
  return q.render.file;
}

// Runs the parsed command; its answer in `out`, its status returned. `in` gets
// the command's input (render: the file, never JSON) for error reports.
int answer(const Commands& c, const Request& q, std::string& out, ara::Input& in) {
  if (c.check->parsed()) {
    in = q.check;
    return ara::check(q.check, out);
  }
  if (c.solve->parsed()) {
    in = q.solve.in;
    return ara::solve(q.solve, out);
  }
  if (c.describe->parsed()) {
    in = q.describe;
    return ara::describe(q.describe, out);
  }
  if (c.recover->parsed()) {
    in = q.recover.in;
    return ara::recover(q.recover, out);
  }
  in = ara::Input{q.render.file, false};
  return ara::render(q.render, out);
}

}  // namespace

int main(int argc, char** argv) {
  // A closed pipe is a failed write (EPIPE), reported like any other.
  std::signal(SIGPIPE, SIG_IGN);

  Request q;
  CLI::App app("ara: spatial reasoning with ARA+ (docs/ara-format.md)", "ara");
  const Commands commands = define(app, q);

  const bool json_asked = std::any_of(
      argv + 1, argv + argc, [](const char* a) { return std::string_view(a) == "--json"; });
  if (argc < 2) return usage_error(app, "no command given", false);
  const std::string first = argv[1];
  const auto all = app.get_subcommands({});
  const bool known = std::any_of(all.begin(), all.end(),
                                 [&](const CLI::App* c) { return c->get_name() == first; });
  if (!first.starts_with("-") && !known) {
    return usage_error(app, "unknown command " + first, json_asked);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    const auto chosen = app.get_subcommands();
    say(stdout, help(chosen.empty() ? app : *chosen.front()));
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    say(stdout, app.help("", CLI::AppFormatMode::All));
    return 0;
  } catch (const CLI::ParseError& e) {
    const auto chosen = app.get_subcommands();
    const CLI::App& failed = chosen.empty() ? app : *chosen.front();
    return usage_error(failed, why(failed, e), json_asked);
  }

  std::string out;
  ara::Input in;
  try {
    ara::prepare_heap(input_file(commands, q));
    const int status = answer(commands, q, out, in);
    ara::write_stdout(out);
    return status;
  } catch (const ara::WriteError& e) {
    say(stderr, fmt::format("ara: {}\n", e.what()));
    return 2;
  } catch (const araplus::ParseError& e) {
    for (const auto& d : e.diagnostics()) say(stderr, d.to_string() + "\n");
    if (in.json) errors_json(e.diagnostics());
    return 2;
  } catch (const araplus::SearchLimitError& e) {
    const std::string what = std::string(e.what()) + " (see --max-candidates and --timeout)";
    say(stderr, fmt::format("ara: {}\n", what));
    if (in.json) errors_json({araplus::Diagnostic{in.file, 0, 0, what}});
    return 3;
  } catch (const araplus::LocatedRangeError& e) {
    say(stderr, e.diagnostic().to_string() + "\n");
    if (in.json) errors_json({e.diagnostic()});
    return 2;
  } catch (const std::exception& e) {
    say(stderr, fmt::format("ara: {}\n", e.what()));
    if (in.json) errors_json({araplus::Diagnostic{in.file, 0, 0, e.what()}});
    return 2;
  }
}
