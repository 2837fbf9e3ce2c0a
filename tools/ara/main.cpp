// SPDX-License-Identifier: MIT
// `ara COMMAND [OPTIONS] FILE`: the command line of the format contract. Turns
// the library's exceptions into messages on standard error and exit status 2.
#include <cstring>
#include <iostream>
#include <map>

#include "araplus/error.h"
#include "commands.h"

namespace {

using Command = int (*)(const ara::Options&, std::ostream&);

const std::map<std::string, Command> kCommands = {
    {"check", ara::check},     {"solve", ara::solve},   {"describe", ara::describe},
    {"recover", ara::recover}, {"render", ara::render},
};

constexpr const char* kUsage =
    "usage: ara COMMAND [OPTIONS] FILE   (FILE may be - for standard input)\n"
    "commands:\n"
    "  check FILE [--json]   is the network consistent; the admissible bounds of every point\n"
    "  solve FILE [--method centered|lower|upper] [--json]\n"
    "                          one placement of every object that satisfies every constraint\n"
    "  describe FILE [--json]\n"
    "                          the atomic relation between each pair of exactly placed objects\n"
    "  recover FILE [--rigidity pairwise|reference] [--grid G] [--json]\n"
    "                          which observed objects to move (culprit At constraints), each\n"
    "                          candidate's rigidity, and where to put them; --grid G reads\n"
    "                          strict x < y as x + G <= y\n"
    "  render FILE -o OUT.svg [--solve|--recover] [--png]\n"
    "                          a picture: objects, admissible regions, the centred placement\n"
    "                          (--solve) or the recovery (--recover); --png also writes OUT.png\n"
    "exit status: 0 yes (consistent, solved, recovered), 1 no, 2 bad input or usage\n";

int usage(const std::string& why) {
  std::cerr << "ara: " << why << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ara::Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string& into) {
      if (i + 1 >= argc) return false;
      into = argv[++i];
      return true;
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--json") {
      o.json = true;
    } else if (arg == "--png") {
      o.png = true;
    } else if (arg == "--solve") {
      o.solve = true;
    } else if (arg == "--recover") {
      o.recover = true;
    } else if (arg == "--method" || arg == "--rigidity" || arg == "--grid" || arg == "-o") {
      std::string& into = arg == "--method"     ? o.method
                          : arg == "--rigidity" ? o.rigidity
                          : arg == "--grid"     ? o.grid
                                                : o.output;
      if (!value(into)) return usage("option " + arg + " needs a value");
    } else if (arg.size() > 1 && arg[0] == '-') {
      return usage("unknown option " + arg);
    } else if (o.command.empty()) {
      o.command = arg;
    } else if (o.file.empty()) {
      o.file = arg;
    } else {
      return usage("unexpected argument " + arg);
    }
  }
  if (o.command.empty()) return usage("no command given");
  auto command = kCommands.find(o.command);
  if (command == kCommands.end()) return usage("unknown command " + o.command);
  if (o.file.empty()) return usage("no file given");
  try {
    return command->second(o, std::cout);
  } catch (const araplus::ParseError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ara: " << e.what() << "\n";
    return 2;
  }
}
