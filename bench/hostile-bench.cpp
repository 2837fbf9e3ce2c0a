// SPDX-License-Identifier: MIT
// The shapes of issue 14 that made the sparse path quadratic, against a plain
// FIFO label-correcting pass (the method the library used before) in the same
// binary: a chain of strict edges, a chain bounded both ways (one strongly
// connected component), and the deletion filter on a cycle of k constraints.
#include <benchmark/benchmark.h>

#include <vector>

#include "araplus/edges.h"
#include "araplus/johnson.h"

namespace {

using namespace araplus;

// `O_i <b[lo,hi]> O_i+1` on one axis, as edges: each interval's length, the gaps.
std::vector<Edge> chain(std::size_t objects, bool bounded, bool closed) {
  std::vector<Edge> es;
  auto start = [](std::size_t k) { return PointId::at(static_cast<std::uint32_t>(2 * k + 1)); };
  auto end = [](std::size_t k) { return PointId::at(static_cast<std::uint32_t>(2 * k + 2)); };
  for (std::size_t k = 0; k < objects; ++k)
    es.push_back(Edge{end(k), start(k), Bound::lt(Fixed()), kInternal});
  for (std::size_t k = 0; k + 1 < objects; ++k) {
    const auto tag = static_cast<std::uint32_t>(k);
    es.push_back(
        Edge{start(k + 1), end(k), bounded ? Bound::le(Fixed(-1)) : Bound::lt(Fixed()), tag});
    if (bounded) es.push_back(Edge{end(k), start(k + 1), Bound::le(Fixed(2)), tag});
  }
  if (closed) {
    es.push_back(
        Edge{start(0), end(objects - 1), Bound::lt(Fixed()), static_cast<std::uint32_t>(objects)});
  }
  return es;
}

// The baseline: FIFO label correcting from a virtual source, every point queued.
bool fifo_consistent(const std::vector<Edge>& es, std::size_t n) {
  std::vector<std::vector<std::pair<std::uint32_t, Wide>>> out(n);
  for (const Edge& e : es)
    out[e.from.index()].push_back({e.to.index(), PathWeight::of(e.bound).packed()});
  std::vector<Wide> h(n, 0);
  std::vector<std::uint32_t> length(n, 0), queue;
  std::vector<char> queued(n, 1);
  for (std::uint32_t i = 0; i < n; ++i) queue.push_back(i);
  for (std::size_t front = 0; front < queue.size(); ++front) {
    const std::uint32_t u = queue[front];
    queued[u] = 0;
    for (const auto& [v, w] : out[u]) {
      if (!(h[u] + w < h[v])) continue;
      h[v] = h[u] + w;
      if ((length[v] = length[u] + 1) >= n) return false;
      if (!queued[v]) {
        queued[v] = 1;
        queue.push_back(v);
      }
    }
  }
  return true;
}

void BM_ChainFifo(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const auto es = chain(n, st.range(1) != 0, false);
  for (auto _ : st) benchmark::DoNotOptimize(fifo_consistent(es, point_count(n)));
}
void BM_ChainOrdered(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const auto es = chain(n, st.range(1) != 0, false);
  for (auto _ : st) benchmark::DoNotOptimize(edges_consistent(es, point_count(n)));
}
// Objects, and whether the gaps are bounded both ways.
BENCHMARK(BM_ChainFifo)->ArgsProduct({{1000, 4000, 16000}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChainOrdered)
    ->ArgsProduct({{1000, 4000, 16000, 100000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// The negative cycle and its irreducible conflict (every constraint needed).
void BM_CycleExplained(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const std::vector<std::vector<Edge>> axes{chain(n, false, true)};
  for (auto _ : st) {
    int axis = 0;
    auto c = irreducible(negative_cycle(axes[0], point_count(n)), axes, point_count(n), axis);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CycleExplained)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
