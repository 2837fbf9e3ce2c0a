// SPDX-License-Identifier: MIT
// The centred solution's growth (the paper's Section V: n incremental
// propagations of O(N^2) each, Theta(n^3) at worst) on random consistent 2-D
// networks of n = 10 ... 400 objects. Run: build/bench/solve-bench.
#include <benchmark/benchmark.h>

#include <random>

#include "araplus/solve.h"

namespace {

using namespace araplus;

// n boxes drawn in a 1000 x 1000 square (sides 10 to 100); 3n random pairs
// constrained by their true atom on each axis with the true gaps widened by
// 0..3 on each side; a Size on every box (true side -2..+2); an At on every tenth
// (each corner coordinate within 1). Consistent, since the drawing satisfies all.
Network random_network(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  constexpr Fixed U = Fixed(1);
  Network net(2);
  std::vector<std::array<Fixed, 4>> boxes;  // x1, y1, x2, y2
  for (int i = 0; i < n; ++i) {
    net.add_object(std::string("o").append(std::to_string(i)));
    const std::int64_t x = uniform(0, 900), y = uniform(0, 900);
    boxes.push_back({x * U, y * U, (x + uniform(10, 100)) * U, (y + uniform(10, 100)) * U});
  }
  auto widen = [&](Fixed gap) {
    return Range::closed(std::max(Fixed(), gap - uniform(0, 3) * U), gap + uniform(0, 3) * U);
  };
  std::vector<Constraint> cs;
  for (int k = 0; k < 3 * n; ++k) {
    const int a = uniform(0, n - 1);
    int b = uniform(0, n - 2);
    b += b >= a ? 1 : 0;
    BoxRelation r{net.object(a), net.object(b), {}};
    for (int ax = 0; ax < 2; ++ax) {
      const Fixed v[4] = {boxes[a][ax], boxes[a][ax + 2], boxes[b][ax], boxes[b][ax + 2]};
      // The true atom, from the endpoints; the slots as the format's table orders them.
      Atom atom;
      if (v[1] < v[2])
        atom = Atom::b;
      else if (v[3] < v[0])
        atom = Atom::bi;
      else if (v[1] == v[2])
        atom = Atom::m;
      else if (v[3] == v[0])
        atom = Atom::mi;
      else if (v[0] == v[2] && v[1] == v[3])
        atom = Atom::eq;
      else if (v[0] == v[2])
        atom = v[1] < v[3] ? Atom::s : Atom::si;
      else if (v[1] == v[3])
        atom = v[0] < v[2] ? Atom::fi : Atom::f;
      else if (v[0] < v[2])
        atom = v[1] > v[3] ? Atom::di : Atom::o;
      else
        atom = v[1] < v[3] ? Atom::d : Atom::oi;
      const AtomInfo& info = araplus::info(atom);
      std::array<Range, 3> slots{};
      for (int s = 0; s < info.slot_count; ++s) {
        slots[s] =
            widen(v[static_cast<int>(info.slots[s].to)] - v[static_cast<int>(info.slots[s].from)]);
      }
      r.axes[ax] = AxisRelation::atom(atom, slots);
    }
    cs.push_back(Constraint{r, {}});
  }
  for (int i = 0; i < n; ++i) {
    SizeConstraint s{net.object(i), {}};
    for (int ax = 0; ax < 2; ++ax) {
      const Fixed side = boxes[i][ax + 2] - boxes[i][ax];
      s.length[ax] = Range::closed(std::max<Fixed>(U, side - 2 * U), side + 2 * U);
    }
    cs.push_back(Constraint{s, {}});
  }
  for (int i = 0; i < n; i += 10) {
    AtConstraint at{net.object(i), {}, {}};
    for (int ax = 0; ax < 2; ++ax) {
      at.start[ax] = Range::closed(boxes[i][ax] - U, boxes[i][ax] + U);
      at.end[ax] = Range::closed(boxes[i][ax + 2] - U, boxes[i][ax + 2] + U);
    }
    cs.push_back(Constraint{at, {}});
  }
  if (!net.add_all(std::move(cs))) throw Error("the random network is inconsistent");
  return net;
}

void BM_Centred(benchmark::State& state) {
  const Network net = random_network(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) {
    Solution s = solve(net, Method::centered);
    benchmark::DoNotOptimize(s.boxes.data());
    if (!s.exact) state.SkipWithError("placement not exact");
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Centred)
    ->Arg(10)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNCubed);

void BM_Lower(benchmark::State& state) {
  const Network net = random_network(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(solve(net, Method::lower).boxes.data());
}
BENCHMARK(BM_Lower)->Arg(10)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
