// SPDX-License-Identifier: MIT
// `ara render FILE -o OUT.svg|- [--solve|--recover] [--png]`.
#include "araplus/render.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <optional>

#include "araplus/reader.h"
#include "araplus/recover.h"
#include "araplus/solve.h"
#include "commands.h"
#include "output.h"
#include "report.h"

extern char** environ;

namespace ara {
namespace {

using namespace araplus;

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
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("rsvg-convert failed on " + svg_path);
  }
  return png;
}

}  // namespace

int render(const RenderOptions& o, std::string& out) {
  if (o.output.empty()) throw Error("render needs -o OUT.svg");
  if (o.solve && o.recover) throw Error("render takes --solve or --recover, not both");
  const bool to_stdout = o.output == "-";
  if (to_stdout && o.png) throw Error("render --png needs -o OUT.svg, a file, not -");
  return render_answer(read_input(o.file, o.strict), o, out);
}

int render_answer(const Problem& p, const RenderOptions& o, std::string& out) {
  if (o.output.empty()) throw Error("render needs -o OUT.svg");
  if (o.solve && o.recover) throw Error("render takes --solve or --recover, not both");
  const bool to_stdout = o.output == "-";
  if (to_stdout && o.png) throw Error("render --png needs -o OUT.svg, a file, not -");
  Drawing d;
  d.problem = &p;
  int status = 0;
  Network net = p.network();
  Solution placement;
  std::optional<Recovery> recovery;
  const AddResult r = net.add_all(p.constraints);
  if (r) {
    d.network = &net;
    d.title = o.file + ": consistent";
    if (o.solve || o.recover) {
      placement = solve(net, Method::centered);
      d.placement = &placement;
      d.title += o.recover ? ", nothing to recover; centred placement" : ", centred placement";
    }
  } else if (o.recover) {
    recovery = recommend_recovery(p, recover_options(o.search));
    const Culprits& c = recovery->search;
    if (c.outcome == Culprits::Outcome::recovered) {
      d.network = &recovery->repaired;
      d.placement = &recovery->solution;
      std::string names, rigidities;
      for (ObjectId id : c.culprits()) names += (names.empty() ? "" : ", ") + p.names[id.index()];
      for (const Candidate& k : c.candidates) {
        std::string set;
        for (ObjectId id : k.remove) set += (set.empty() ? "" : "+") + p.names[id.index()];
        rigidities += fmt::format("{}{} {:.6f}", rigidities.empty() ? "" : ", ", set, k.rigidity);
      }
      d.title = o.file + ": inconsistent; recovered by moving " + names;
      d.legend.push_back(fmt::format("Culprits: {} (least rigidity {:.6f})", names,
                                     c.candidates[c.chosen].rigidity));
      d.legend.push_back("Candidate sets and the rigidity of the network without them: " +
                         rigidities);
      for (const Move& m : recovery->moves) d.moves.push_back({m.object, m.from, m.to});
    } else {
      status = 1;
      d.title = o.file + ": inconsistent, and no recovery exists";
      d.conflict = c.conflict;
    }
  } else {
    status = 1;
    d.title = o.file + ": inconsistent";
    d.conflict = conflict_of(p, r).constraints;
  }
  if (to_stdout) {
    out = render_svg(d);
    return status;
  }
  write_file(o.output, render_svg(d));
  out = "wrote " + o.output + "\n";
  if (o.png) out += "wrote " + write_png(o.output) + "\n";
  return status;
}

}  // namespace ara
