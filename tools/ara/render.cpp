// SPDX-License-Identifier: MIT
// `ara render FILE -o OUT.svg|- [--solve|--recover] [--png]` and the options
// that choose the part shown, the size and the labels.
#include "araplus/render.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "araplus/reader.h"
#include "araplus/recover.h"
#include "araplus/search.h"
#include "araplus/solve.h"
#include "commands.h"
#include "output.h"
#include "report.h"
#include "scenario.h"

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

// The numbers of "a,b,c", exactly `count` of them, else an Error in the words of `what`.
std::vector<double> numbers(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) break;
    out.push_back(v);
  }
  if (out.size() != count || (!text.empty() && text.back() == ',')) {
    throw Error("render " + what + ": expected " + std::to_string(count) +
                " numbers separated by commas, got '" + text + "'");
  }
  return out;
}

// The part, the size and the labels of `o`, checked, into `d`.
void choose_view(const RenderOptions& o, const Problem& p, Drawing& d) {
  if (o.labels == "auto") {
    d.labels = Drawing::Labels::automatic;
  } else if (o.labels == "all") {
    d.labels = Drawing::Labels::all;
  } else if (o.labels == "none") {
    d.labels = Drawing::Labels::none;
  } else {
    throw Error("render --labels: expected all, none or auto, got '" + o.labels + "'");
  }
  if (!o.size.empty()) {
    const auto x = o.size.find('x');
    int w = 0, h = 0;
    char* end = nullptr;
    if (x != std::string::npos) {
      w = static_cast<int>(std::strtol(o.size.c_str(), &end, 10));
      if (end != o.size.c_str() + x) w = 0;
      h = static_cast<int>(std::strtol(o.size.c_str() + x + 1, &end, 10));
      if (*end != '\0') h = 0;
    }
    if (w <= 0 || h <= 0 || w > 20000 || h > 20000) {
      throw Error("render --size: expected WxH in pixels (1 to 20000), got '" + o.size + "'");
    }
    d.width = w, d.height = h;
  }
  if (!o.objects.empty()) {
    std::stringstream in(o.objects);
    std::string name;
    while (std::getline(in, name, ',')) {
      const auto id = p.find(name);
      if (!id) throw Error("render --objects: no object named '" + name + "'");
      d.objects.push_back(*id);
    }
  }
  if (!o.crop.empty()) {
    if (p.dimensions == 1) {
      const auto v = numbers(o.crop, 2, "--crop");
      d.crop = std::array<double, 4>{v[0], 0, v[1], 0};
    } else {
      const auto v = numbers(o.crop, 4, "--crop");
      d.crop = std::array<double, 4>{v[0], v[1], v[2], v[3]};
    }
    const auto& c = *d.crop;
    if (!(c[0] < c[2]) || (p.dimensions > 1 && !(c[1] < c[3]))) {
      throw Error("render --crop: expected x0 < x1 and y0 < y1, got '" + o.crop + "'");
    }
  }
  if (!o.slice.empty()) {
    if (p.dimensions != 3) throw Error("render --slice: the scene is not 3-D");
    if (!o.slice.starts_with("z=")) {
      throw Error("render --slice: expected z=LO,HI, got '" + o.slice + "'");
    }
    const auto v = numbers(o.slice.substr(2), 2, "--slice");
    if (!(v[0] <= v[1])) throw Error("render --slice: expected LO <= HI, got '" + o.slice + "'");
    d.slice = std::array<double, 2>{v[0], v[1]};
  }
}

// The options that go together, refused before the file is read.
void check_options(const RenderOptions& o) {
  if (o.output.empty()) throw Error("render needs -o OUT.svg");
  if (o.solve && o.recover) throw Error("render takes --solve or --recover, not both");
  if (o.output == "-" && o.png) throw Error("render --png needs -o OUT.svg, a file, not -");
}

// What a picture of a problem with disjunctions adds to its scenario's: which
// scenario it is, by line, and, inconsistent, the problem's own conflict (the
// one `check` names, constraints of both kinds) in place of the scenario's.
struct ScenarioDrawn {
  std::vector<std::string> legend;
  std::vector<std::size_t> conflict;
};

// The legend of the scenario drawn: a line per disjunctive constraint, at most
// kMaxScenarioLines of them (`check --json` lists them all).
constexpr std::size_t kMaxScenarioLines = 12;

ScenarioDrawn scenario_drawn(const Problem& p, const Problem& taken, bool consistent) {
  ScenarioDrawn s;
  const std::vector<std::size_t> chosen = chosen_disjuncts(p, taken);
  s.legend.push_back(consistent ? "Scenario drawn, the one found (the disjunct chosen for each "
                                  "disjunctive constraint):"
                                : "Scenario drawn, the one recovery is taken on (the disjunct "
                                  "chosen for each disjunctive constraint):");
  const std::size_t n = p.disjunctions.size();
  for (std::size_t j = 0; j < std::min(n, kMaxScenarioLines); ++j) {
    const Disjunction& d = p.disjunctions[j];
    s.legend.push_back(
        fmt::format("  line {}: {}, chosen {} of {}: {}", d.source ? d.source->line : 0,
                    d.source ? d.source->text : std::string("(built in code)"), chosen[j] + 1,
                    d.disjuncts.size(), disjunct_text(d.disjuncts[chosen[j]], p.dimensions)));
  }
  if (n > kMaxScenarioLines) {
    s.legend.push_back(
        fmt::format("  and {} more (ara check --json lists them)", n - kMaxScenarioLines));
  }
  return s;
}

int draw(const Problem& p, const RenderOptions& o, const ScenarioDrawn* scenario, std::string& out);

}  // namespace

int render(const RenderOptions& o, std::string& out) {
  check_options(o);
  return render_answer(read_input(o.file, o.strict), o, out);
}

int render_answer(const Problem& p, const RenderOptions& o, std::string& out) {
  check_options(o);  // before any search
  // The matrices bound what takes them: the search for a scenario, which
  // closes each axis, and the recovery's rigidity (a placement: in draw).
  if (o.recover || !p.disjunctions.empty()) require_dense(p, o.file, "render");
  if (p.disjunctions.empty()) return draw(p, o, nullptr, out);
  // The picture of the scenario found; of an inconsistent problem, of the
  // scenario its recovery is taken on (search.h), with the problem's conflict.
  const Problem taken = recovery_scenario(p);
  const bool found = consistent(taken);
  ScenarioDrawn s = scenario_drawn(p, taken, found);
  if (!found && !o.recover) s.conflict = scenario_conflict(p);
  return draw(taken, o, &s, out);
}

namespace {

int draw(const Problem& p, const RenderOptions& o, const ScenarioDrawn* scenario,
         std::string& out) {
  const bool to_stdout = o.output == "-";
  Drawing d;
  d.problem = &p;
  choose_view(o, p, d);
  int status = 0;
  Network net = p.network();
  Solution placement;
  std::optional<Recovery> recovery;
  const AddResult r = net.add_all(p.constraints);
  if (r) {
    d.network = &net;
    d.title = o.file + ": consistent";
    if (o.solve || o.recover) {
      // Large sparse axes are placed on their edges; only a matrix is bounded.
      for (int a = 0; a < net.dimensions(); ++a) {
        if (!solves_on_edges(net, a)) require_dense(p, o.file, "render");
      }
      placement = solve(net, Method::centered);
      d.placement = &placement;
      d.title += o.recover ? ", nothing to recover; centred placement" : ", centred placement";
    }
  } else if (o.recover) {
    // The check just made is the recovery's own, unless it reads another grid.
    const RecoverOptions ro = recover_options(o.search);
    recovery = ro.grid == Fixed() ? recommend_recovery(p, r, ro) : recommend_recovery(p, ro);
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
      if (c.candidates.empty()) {  // a product of independent groups, not listed
        d.legend.push_back(
            fmt::format("Culprits: {} (the least rigid set of each of {} "
                        "independent groups; {} sets in all)",
                        names, c.groups.size(), c.candidate_count()));
      } else {
        d.legend.push_back(fmt::format("Culprits: {} (least rigidity {:.6f})", names,
                                       c.candidates[c.chosen].rigidity));
        d.legend.push_back("Candidate sets and the rigidity of the network without them: " +
                           rigidities);
      }
      for (const Move& m : recovery->moves) d.moves.push_back({m.object, m.from, m.to});
    } else {
      status = 1;
      d.title = o.file + ": inconsistent, and no recovery exists";
      d.conflict = c.conflict;
    }
  } else {
    status = 1;
    d.title = o.file + ": inconsistent";
    d.conflict = scenario ? scenario->conflict : conflict_of(p, r).constraints;
  }
  if (scenario) d.legend.insert(d.legend.end(), scenario->legend.begin(), scenario->legend.end());
  if (to_stdout) {
    out = render_svg(d);
    return status;
  }
  write_file(o.output, render_svg(d));
  out = "wrote " + o.output + "\n";
  if (o.png) out += "wrote " + write_png(o.output) + "\n";
  return status;
}

}  // namespace

}  // namespace ara
