// SPDX-License-Identifier: MIT
// The disjunction search (search.h) against z3 and against plain chronological
// backtracking, on the same instances in the same run (issue 10):
//   qual  qualitative Allen networks, n nodes, average degree d, labels of 6.5
//         atoms on average (each atom in with probability 1/2);
//   pack  k boxes of random sizes pairwise `apart` in a square container
//         filled to 50-70% of its area;
//   tcsp  n unit intervals, r n constraints of two bounded disjuncts each
//         (`A <{b[l1,u1], bi[l2,u2]}> B` or both on one side).
// Every instance is written as `.ara` text and read, so the search sees what
// `ara check` sees. z3 gets the same metric translation (the difference edges
// of each disjunct, strict kept strict) as a disjunction of conjunctions.
//
//   disjunction-bench [FAMILY [SIZE...]] [--instances N] [--timeout S] [--ours-only]
//                     [--node-limit N] [--restart N]
// (--ours-only: the search alone, for profiling; the other columns stay 0;
// --node-limit: where the search gives up, 2e5 by default; --restart: the
// search's restart_nodes, 0 for none).
#include <z3++.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "araplus/edges.h"
#include "araplus/reader.h"
#include "araplus/search.h"

using namespace araplus;

namespace {

// splitmix64: the same instances on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  int between(int lo, int hi) { return lo + below(hi - lo + 1); }
  double unit() { return static_cast<double>(next() >> 11) / 9007199254740992.0; }

 private:
  std::uint64_t state_;
};

std::string name(int i) { return "v" + std::to_string(i); }

// Qualitative: n intervals, n d / 2 distinct pairs, each with a random
// non-empty label (each atom with probability 1/2; the universal one skipped).
std::string qualitative(Rng& rng, int n, double degree) {
  std::string out = "dimensions 1\n";
  const int edges = static_cast<int>(n * degree / 2 + 0.5);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) pairs.push_back({i, j});
  for (std::size_t i = pairs.size(); i > 1; --i)
    std::swap(pairs[i - 1], pairs[rng.below(static_cast<int>(i))]);
  static const char* kAtoms[] = {"b",  "m", "o", "fi", "di", "s", "eq",
                                 "si", "d", "f", "oi", "mi", "bi"};
  for (int e = 0; e < edges && e < static_cast<int>(pairs.size()); ++e) {
    std::string label;
    int count = 0;
    do {
      label.clear();
      count = 0;
      for (const char* a : kAtoms) {
        if (rng.below(2)) {
          label += (count++ ? "," : "");
          label += a;
        }
      }
    } while (count == 0 || count == 13);
    out += name(pairs[e].first) + " <{" + label + "}> " + name(pairs[e].second) + "\n";
  }
  return out;
}

// Packing: k boxes with sides 1..10, a square container filled to 50-70%.
std::string packing(Rng& rng, int k) {
  std::string out = "dimensions 2\n";
  double area = 0;
  std::vector<std::pair<int, int>> sides;
  for (int i = 0; i < k; ++i) {
    sides.push_back({rng.between(1, 10), rng.between(1, 10)});
    area += sides.back().first * sides.back().second;
  }
  const double fill = 0.5 + 0.2 * rng.unit();
  int side = static_cast<int>(std::ceil(std::sqrt(area / fill)));
  for (const auto& s : sides) side = std::max({side, s.first, s.second});
  const std::string w = std::to_string(side);
  out += "C At[0,0][0,0][" + w + "," + w + "][" + w + "," + w + "]\n";
  for (int i = 0; i < k; ++i) {
    out += name(i) + " Size[" + std::to_string(sides[i].first) + "," +
           std::to_string(sides[i].first) + "][" + std::to_string(sides[i].second) + "," +
           std::to_string(sides[i].second) + "]\n";
    out += name(i) + " <d[0,inf)[0,inf), d[0,inf)[0,inf)> C\n";
  }
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) out += name(i) + " apart " + name(j) + "\n";
  return out;
}

// TCSP: n unit intervals, r n constraints of two bounded disjuncts (a gap from
// [0, 10n] up to 20n wide, either side, each).
std::string tcsp(Rng& rng, int n, int ratio) {
  std::string out = "dimensions 1\n";
  for (int i = 0; i < n; ++i) out += name(i) + " Size[1,1]\n";
  for (int c = 0; c < ratio * n; ++c) {
    const int a = rng.below(n);
    int b = rng.below(n - 1);
    if (b >= a) ++b;
    auto disjunct = [&] {
      const int lo = rng.between(0, 10 * n), hi = lo + rng.between(0, 20 * n);
      return std::string(rng.below(2) ? "b" : "bi") + "[" + std::to_string(lo) + "," +
             std::to_string(hi) + "]";
    };
    out += name(a) + " <{" + disjunct() + ", " + disjunct() + "}> " + name(b) + "\n";
  }
  return out;
}

// z3 on the metric translation of a problem: sat, unsat or unknown (timeout).
z3::check_result z3_decide(const Problem& p, unsigned timeout_ms) {
  z3::context c;
  z3::solver s(c);
  z3::params params(c);
  params.set("timeout", timeout_ms);
  s.set(params);
  std::vector<std::vector<z3::expr>> x(static_cast<std::size_t>(p.dimensions));
  for (int a = 0; a < p.dimensions; ++a) {
    for (std::size_t i = 0; i < point_count(p.names.size()); ++i) {
      x[a].push_back(c.real_const(("p" + std::to_string(a) + "_" + std::to_string(i)).c_str()));
    }
    s.add(x[a][0] == 0);
    for (std::size_t o = 0; o < p.names.size(); ++o) {
      s.add(x[a][endpoint(p.id(o), Side::start).index()] <
            x[a][endpoint(p.id(o), Side::end).index()]);
    }
  }
  auto conj = [&](const Constraint& k) {
    std::array<std::vector<Edge>, kMaxDimensions> edges;
    translate(k, p.dimensions, Fixed(), 0, edges);
    z3::expr all = c.bool_val(true);
    for (int a = 0; a < p.dimensions; ++a) {
      for (const Edge& e : edges[a]) {
        const z3::expr diff = x[a][e.to.index()] - x[a][e.from.index()];
        const z3::expr bound =
            c.real_val(static_cast<int64_t>(e.bound.value().millionths()), 1000000);
        all = all && (e.bound.strict() ? diff < bound : diff <= bound);
      }
    }
    return all;
  };
  for (const Constraint& k : p.constraints) s.add(conj(k));
  for (const Disjunction& d : p.disjunctions) {
    z3::expr_vector any(c);
    for (std::size_t k = 0; k < d.disjuncts.size(); ++k) any.push_back(conj(d.choose(k)));
    s.add(z3::mk_or(any));
  }
  return s.check();
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Row {
  std::vector<double> ours, chrono, z3;
  int sat = 0, unsat = 0, ours_gave_up = 0, chrono_gave_up = 0, z3_gave_up = 0, disagree = 0;
  std::uint64_t nodes = 0, backjumps = 0, nogoods = 0;
};

struct Settings {
  int instances = 20;
  double timeout = 30;
  bool ours_only = false;
  SearchOptions ours{.node_limit = 200000};
};

void run(const std::string& family, const std::string& label, const Settings& settings,
         const std::function<std::string(Rng&)>& make) {
  const int instances = settings.instances;
  const double timeout = settings.timeout;
  const bool ours_only = settings.ours_only;
  Row row;
  Rng rng(0xbe11c4u + std::hash<std::string>()(label));
  for (int i = 0; i < instances; ++i) {
    const Problem p = read_problem(make(rng), family + ".ara");
    auto t = std::chrono::steady_clock::now();
    const SearchResult r = search(p, settings.ours);
    row.ours.push_back(r.decided ? seconds_since(t) : timeout);
    if (!r.decided) ++row.ours_gave_up;
    row.nodes += r.stats.nodes;
    row.backjumps += r.stats.backjumps;
    row.nogoods += r.stats.nogoods;
    if (r.decided) (r.consistent ? row.sat : row.unsat)++;
    if (ours_only) {
      // Per instance, for profiling.
      std::fprintf(stderr, "%s %s #%d: %s %.4f s, %llu nodes, %llu path-pruned\n", family.c_str(),
                   label.c_str(), i,
                   !r.decided     ? "gave up"
                   : r.consistent ? "sat"
                                  : "unsat",
                   row.ours.back(), static_cast<unsigned long long>(r.stats.nodes),
                   static_cast<unsigned long long>(r.stats.path_pruned));
      continue;
    }
    t = std::chrono::steady_clock::now();
    // Chronological: no forward checking, no learning, at most 2e5 nodes
    // (counted as the time limit when it gives up).
    const SearchResult plain = search(
        p, SearchOptions{.forward_checking = false, .learning = false, .node_limit = 200000});
    const double tc = seconds_since(t);
    row.chrono.push_back(plain.decided ? tc : timeout);
    if (!plain.decided) ++row.chrono_gave_up;
    if (r.decided && plain.decided && plain.consistent != r.consistent) ++row.disagree;
    t = std::chrono::steady_clock::now();
    const z3::check_result z = z3_decide(p, static_cast<unsigned>(timeout * 1000));
    const double tz = seconds_since(t);
    row.z3.push_back(z == z3::unknown ? timeout : tz);
    if (z == z3::unknown) ++row.z3_gave_up;
    if (r.decided && z != z3::unknown && (z == z3::sat) != r.consistent) ++row.disagree;
  }
  const double mo = median(row.ours), mc = median(row.chrono), mz = median(row.z3);
  auto mark = [](int n) { return n ? "*" + std::to_string(n) : std::string(); };
  const auto per = [&](std::uint64_t x) {
    return static_cast<unsigned long long>(x / static_cast<unsigned>(instances));
  };
  std::printf(
      "| %s | %s | %d | %d/%d | %.4f%s | %.4f%s | %.4f%s | %.1fx | %.1fx | %llu | %llu | %llu | %d "
      "|\n",
      family.c_str(), label.c_str(), instances, row.sat, row.unsat, mo,
      mark(row.ours_gave_up).c_str(), mc, mark(row.chrono_gave_up).c_str(), mz,
      mark(row.z3_gave_up).c_str(), mz / mo, mc / mo, per(row.nodes), per(row.backjumps),
      per(row.nogoods), row.disagree);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> words;
  Settings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--instances" && i + 1 < argc) {
      settings.instances = std::atoi(argv[++i]);
    } else if (a == "--timeout" && i + 1 < argc) {
      settings.timeout = std::atof(argv[++i]);
    } else if (a == "--node-limit" && i + 1 < argc) {
      settings.ours.node_limit = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--restart" && i + 1 < argc) {
      settings.ours.restart_nodes = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--ours-only") {
      settings.ours_only = true;
    } else {
      words.push_back(a);
    }
  }
  const std::string family = words.empty() ? "all" : words[0];
  std::vector<int> sizes;
  for (std::size_t i = 1; i < words.size(); ++i) sizes.push_back(std::atoi(words[i].c_str()));
  std::printf(
      "| family | size | instances | sat/unsat | ours median s | chronological median s | z3 "
      "median "
      "s | z3/ours | chrono/ours | nodes (mean) | backjumps | nogoods | disagree |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  auto sizes_or = [&](std::vector<int> d) { return sizes.empty() ? d : sizes; };
  if (family == "all" || family == "qual") {
    for (int n : sizes_or({20, 50, 100})) {
      for (double d : {8.0, 10.0}) {
        run("qual", "n=" + std::to_string(n) + " d=" + std::to_string(static_cast<int>(d)),
            settings, [n, d](Rng& r) { return qualitative(r, n, d); });
      }
    }
  }
  if (family == "all" || family == "pack") {
    for (int k : sizes_or({5, 10, 20, 30, 40})) {
      run("pack", "k=" + std::to_string(k), settings, [k](Rng& r) { return packing(r, k); });
    }
  }
  if (family == "all" || family == "tcsp") {
    for (int n : sizes_or({10, 20, 40})) {
      for (int ratio : {2, 6, 10}) {
        run("tcsp", "n=" + std::to_string(n) + " r=" + std::to_string(ratio), settings,
            [n, ratio](Rng& r) { return tcsp(r, n, ratio); });
      }
    }
  }
}
