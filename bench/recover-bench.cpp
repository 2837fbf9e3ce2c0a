// SPDX-License-Identifier: MIT
// The culprit search against the plain reference enumeration, on random scenes of
// 10 to 40 observed objects where exactly 2 or 3 must move.
#include <benchmark/benchmark.h>

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "../tests/recover-scenes.h"
#include "araplus/reader.h"
#include "araplus/recover.h"

namespace {

using namespace araplus;

// The first scene, from a fixed seed on, whose least culprit set has exactly
// `must_move` objects (every neighbour linked, so each displaced object breaks a gap).
const Problem& scene(int objects, int must_move) {
  static std::map<std::pair<int, int>, Problem> cache;
  auto it = cache.find({objects, must_move});
  if (it != cache.end()) return it->second;
  for (std::uint32_t seed = 1000; seed < 2000; ++seed) {
    Problem p = read_problem(scenes::random_scene(objects, must_move, seed, true), "bench.ara");
    const Culprits c = find_culprits(p);
    if (c.outcome == Culprits::Outcome::recovered &&
        c.culprits().size() == static_cast<std::size_t>(must_move)) {
      return cache.emplace(std::make_pair(objects, must_move), std::move(p)).first->second;
    }
  }
  throw std::runtime_error("no scene found");
}

void run(benchmark::State& state, bool reference) {
  const Problem& p = scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::size_t candidates = 0;
  for (auto _ : state) {
    const Culprits c = reference ? find_culprits_reference(p) : find_culprits(p);
    candidates = c.candidates.size();
    benchmark::DoNotOptimize(c.candidates.data());
  }
  state.counters["objects"] = static_cast<double>(state.range(0));
  state.counters["must_move"] = static_cast<double>(state.range(1));
  state.counters["candidates"] = static_cast<double>(candidates);
}

void BM_Search(benchmark::State& state) { run(state, false); }
void BM_Reference(benchmark::State& state) { run(state, true); }

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {10, 20, 30, 40}) {
    for (int k : {2, 3}) b->Args({n, k});
  }
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_Search)->Apply(sizes);
BENCHMARK(BM_Reference)->Apply(sizes);

BENCHMARK_MAIN();
