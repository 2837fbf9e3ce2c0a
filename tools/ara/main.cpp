// SPDX-License-Identifier: MIT
// `ara COMMAND [OPTIONS] FILE`: the command line of the format contract. Turns
// the library's exceptions into messages on standard error and exit status 2.
#include <cstring>
#include <iostream>

#include "araplus/error.h"
#include "commands.h"

namespace {

constexpr const char* kUsage =
    "usage: ara COMMAND [OPTIONS] FILE   (FILE may be - for standard input)\n"
    "commands:\n"
    "  check FILE [--json]   is the network consistent; the admissible bounds of every point\n";

int usage(const std::string& why) {
  std::cerr << "ara: " << why << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ara::Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--json") {
      o.json = true;
    } else if (arg.size() > 1 && arg[0] == '-' && arg != "-") {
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
  if (o.file.empty()) return usage("no file given");
  try {
    if (o.command == "check") return ara::check(o, std::cout);
    return usage("unknown command " + o.command);
  } catch (const araplus::ParseError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ara: " << e.what() << "\n";
    return 2;
  }
}
