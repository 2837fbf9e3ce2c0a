// SPDX-License-Identifier: MIT
// `ara render FILE -o OUT.svg [--solve|--recover] [--png]`.
#include "araplus/render.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <fstream>
#include <ostream>

#include "araplus/reader.h"
#include "araplus/solve.h"
#include "commands.h"

extern char** environ;

namespace ara {
namespace {

using namespace araplus;

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw Error("cannot write " + path);
}

// rsvg-convert (Debian's librsvg2-bin) turns the SVG into a PNG beside it.
std::string write_png(const std::string& svg_path) {
  std::string png = svg_path;
  if (png.size() > 4 && png.ends_with(".svg")) png.resize(png.size() - 4);
  png += ".png";
  const char* argv[] = {"rsvg-convert", "-o", png.c_str(), svg_path.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "rsvg-convert", nullptr, nullptr, const_cast<char**>(argv), environ) !=
      0) {
    throw Error("cannot run rsvg-convert (install librsvg2-bin) to write " + png);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("rsvg-convert failed on " + svg_path);
  return png;
}

}  // namespace

int render(const Options& o, std::ostream& out) {
  if (o.output.empty()) throw Error("render needs -o OUT.svg");
  if (o.solve && o.recover) throw Error("render takes --solve or --recover, not both");
  const Problem p = read_problem_file(o.file);
  Network net = p.network();
  const AddResult r = net.add_all(p.constraints);
  Drawing d;
  d.problem = &p;
  Solution placement;
  int status = r ? 0 : 1;
  if (r) {
    d.network = &net;
    d.title = o.file + ": consistent";
    if (o.solve) {
      placement = solve(net, Method::centered);
      d.placement = &placement;
      d.title += ", centred placement";
    }
  } else {
    d.title = o.file + ": inconsistent";
    for (std::size_t i = 0; i < p.constraints.size(); ++i) {
      if (std::binary_search(r.conflict().begin(), r.conflict().end(), r.ids()[i]))
        d.conflict.push_back(i);
    }
  }
  write_file(o.output, render_svg(d));
  out << "wrote " << o.output << "\n";
  if (o.png) out << "wrote " << write_png(o.output) << "\n";
  return status;
}

}  // namespace ara
