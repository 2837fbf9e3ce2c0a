// SPDX-License-Identifier: MIT
// The suite of issue 5: every workload of the reference table on the random
// family of bench/generator.h (n = 10 ... 1000 objects), the closure kernel
// against a plain triple-loop Floyd-Warshall on the same matrices, and the
// paper's scene end to end. Run: build/bench/suite-bench (see bench/RESULTS.md).
#include <benchmark/benchmark.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "araplus/closure.h"
#include "araplus/reader.h"
#include "araplus/recover.h"
#include "araplus/rigidity.h"
#include "araplus/solve.h"
#include "generator.h"
#include "scene.h"

namespace {

using namespace araplus;

const bench::RandomScene& scene(std::size_t n) {
  static std::map<std::size_t, bench::RandomScene> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, bench::random_scene(n, 1)).first;
  return it->second;
}

// The network of the scene, closed (for the workloads that start from it).
const Network& closed(std::size_t n) {
  static std::map<std::size_t, Network> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    Network net = scene(n).problem.network();
    if (!net.add_all(scene(n).problem.constraints)) throw Error("the random scene is inconsistent");
    it = cache.emplace(n, std::move(net)).first;
  }
  return it->second;
}

void objects_args(benchmark::internal::Benchmark* b) {
  for (int n : {10, 50, 100, 200, 400, 1000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// --- The reference table's workloads ------------------------------------------

// Every endpoint's range on every axis (what `ara check` prints).
Fixed every_range(const Network& net) {
  Fixed sum;
  for (std::size_t i = 0; i < net.object_count(); ++i) {
    for (int a = 0; a < net.dimensions(); ++a) {
      for (Side s : {Side::start, Side::end}) {
        const Range r = net.range(net.object(i), a, s);
        if (!r.lo.infinite) sum += r.lo.value;
      }
    }
  }
  return sum;
}

// The process's minor page faults so far: pages the kernel maps afresh, as when
// the allocator grows its heap again after giving pages back (glibc trims the
// heap's top when a free leaves more than its threshold there).
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// The faults per iteration since `before` (the machine's cost of one: BM_FreshPages).
void count_faults(benchmark::State& state, long before) {
  state.counters["faults"] = benchmark::Counter(static_cast<double>(minor_faults() - before),
                                                benchmark::Counter::kAvgIterations);
}

// A network whose matrices are closed before the constraints come (and kept
// closed): the dense baseline of the lazy network, in the same binary.
Network network_of(const Problem& p, bool closed) {
  Network net = p.network();
  for (int a = 0; closed && a < net.dimensions(); ++a) (void)net.axis(a);
  return net;
}

// Build the network, add every constraint as one batch, check it and read every
// range. Arg 1: 1 for the dense baseline.
void BM_Batch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Problem& p = scene(n).problem;
  const long faults = minor_faults();
  for (auto _ : state) {
    Network net = network_of(p, state.range(1) != 0);
    const AddResult r = net.add_all(p.constraints);
    if (!r) state.SkipWithError("inconsistent");
    benchmark::DoNotOptimize(every_range(net));
  }
  count_faults(state, faults);
  state.counters["constraints"] = static_cast<double>(p.constraints.size());
}

// The same, each constraint added alone and propagated incrementally.
void BM_OneByOne(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Problem& p = scene(n).problem;
  const long faults = minor_faults();
  for (auto _ : state) {
    Network net = network_of(p, state.range(1) != 0);
    for (const Constraint& c : p.constraints) {
      if (!net.add(c)) state.SkipWithError("inconsistent");
    }
    benchmark::DoNotOptimize(every_range(net));
  }
  count_faults(state, faults);
}

void lazy_and_dense_args(benchmark::internal::Benchmark* b) {
  for (int n : {10, 50, 100, 200, 400, 1000}) {
    for (int dense : {0, 1}) b->Args({n, dense});
  }
  b->ArgNames({"n", "dense"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_Batch)->Apply(lazy_and_dense_args);
BENCHMARK(BM_OneByOne)->Apply(lazy_and_dense_args);

// The machine's cost of a fault: map fresh pages, write a byte in each, unmap.
// The baseline for the `faults` counters above (in a virtual machine a fault can
// cost as much as thousands of relaxations).
void BM_FreshPages(benchmark::State& state) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const std::size_t size = static_cast<std::size_t>(state.range(0)) * page;
  for (auto _ : state) {
    void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      break;
    }
    for (std::size_t k = 0; k < size; k += page) static_cast<volatile char*>(p)[k] = 1;
    munmap(p, size);
  }
  state.counters["pages"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_FreshPages)->Arg(64)->Unit(benchmark::kMicrosecond)->UseRealTime();

// A frame loop: the scene's knowledge kept in one network; each frame its
// observations (the `At`s, one object in ten) are added as one batch, every
// range is read, and the observations are taken back out. Arg 1: 0 takes them
// out with remove_all, 1 one `remove` at a time, 2 (the baseline with no
// removal) copies the knowledge's network afresh each frame instead.
void BM_FrameLoop(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Problem& p = scene(n).problem;
  std::vector<Constraint> knowledge, observed;
  for (const Constraint& c : p.constraints) {
    (std::holds_alternative<AtConstraint>(c.what) ? observed : knowledge).push_back(c);
  }
  Network base = p.network();
  if (!base.add_all(knowledge)) throw Error("inconsistent");
  (void)every_range(base);
  Network net = base;
  const long faults = minor_faults();
  for (auto _ : state) {
    if (state.range(1) == 2) net = base;
    const AddResult r = net.add_all(observed);
    if (!r) state.SkipWithError("inconsistent");
    benchmark::DoNotOptimize(every_range(net));
    if (state.range(1) == 0) net.remove_all(r.ids());
    if (state.range(1) == 1) {
      for (const ConstraintId id : r.ids()) net.remove(id);
    }
  }
  count_faults(state, faults);
  state.counters["observed"] = static_cast<double>(observed.size());
}
BENCHMARK(BM_FrameLoop)
    ->ArgsProduct({{100, 400, 2000}, {0, 1, 2}})
    ->ArgNames({"n", "removal"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The centring loop: the centred solution of the closed network (each object
// placed in turn, with propagation).
void BM_Centring(benchmark::State& state) {
  const Network& net = closed(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    Solution s = solve(net, Method::centered);
    benchmark::DoNotOptimize(s.boxes.data());
  }
}
BENCHMARK(BM_Centring)->Apply(objects_args);

// The centred solution of a network just checked (its matrices not built), as
// `ara solve` does: by the rule of `solve` (on the edges on large axes), against
// the same network with its matrices closed first (arg 1: the matrix path, the
// closure included).
void BM_SolveFresh(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Network checked = scene(n).problem.network();
  if (!checked.add_all(scene(n).problem.constraints)) throw Error("inconsistent");
  for (auto _ : state) {
    Network net = checked;
    for (int a = 0; state.range(1) != 0 && a < net.dimensions(); ++a) (void)net.axis(a);
    Solution s = solve(net, Method::centered);
    benchmark::DoNotOptimize(s.boxes.data());
    if (!s.exact) state.SkipWithError("placement not exact");
  }
  state.counters["points"] = static_cast<double>(checked.potentials(0).size());
  state.counters["edges"] = static_cast<double>(checked.edges(0).size());
}
BENCHMARK(BM_SolveFresh)
    ->ArgsProduct({{10, 25, 50, 100, 200, 400, 1000}, {0, 1}})
    ->ArgNames({"n", "matrix"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// RMS rigidity (the paper's pairwise definition) of the closed network.
void BM_Rigidity(benchmark::State& state) {
  const Network& net = closed(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rigidity(net, Rigidity::pairwise));
}
BENCHMARK(BM_Rigidity)->Apply(objects_args);

// --- The closure kernel against the plain loop -----------------------------------

// The matrix one batch closes: axis `a`'s edges on an open matrix.
std::vector<std::int64_t> open_matrix(const Stn& axis, std::size_t& size) {
  size = axis.size();
  std::vector<std::int64_t> m(size * size, std::numeric_limits<std::int64_t>::max());
  for (std::size_t i = 0; i < size; ++i) m[i * size + i] = Bound::zero().raw();
  for (const Edge& e : axis.edges()) {
    std::int64_t& d = m[e.from.index() * size + e.to.index()];
    d = std::min(d, e.bound.raw());
  }
  return m;
}

template <bool kFast>
void BM_Closure(benchmark::State& state) {
  const Network& net = closed(static_cast<std::size_t>(state.range(0)));
  const unsigned threads = static_cast<unsigned>(state.range(1));
  std::size_t size = 0;
  const std::vector<std::int64_t> input = open_matrix(net.axis(0), size);
  std::vector<std::int64_t> m;
  for (auto _ : state) {
    state.PauseTiming();
    m = input;
    state.ResumeTiming();
    const bool ok = kFast ? close_matrix(m.data(), size, size, ClosureOptions{threads})
                          : close_matrix_plain(m.data(), size, size);
    if (!ok) state.SkipWithError("inconsistent");
    benchmark::ClobberMemory();
  }
  const double relaxations =
      static_cast<double>(size) * static_cast<double>(size) * static_cast<double>(size);
  state.counters["N"] = static_cast<double>(size);
  state.counters["relax/s"] =
      benchmark::Counter(relaxations, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(kFast ? closure_isa() : "plain");
}
void closure_args(benchmark::internal::Benchmark* b, bool fast) {
  for (int n : {10, 50, 100, 200, 400, 1000}) {
    if (fast) {
      b->Args({n, 1});
      b->Args({n, 0});
    } else {
      b->Args({n, 1});
    }
  }
  b->ArgNames({"n", "threads"});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_Closure<false>)->Name("BM_ClosurePlain")->Apply([](auto* b) {
  closure_args(b, false);
});
BENCHMARK(BM_Closure<true>)->Name("BM_ClosureFast")->Apply([](auto* b) { closure_args(b, true); });

// Johnson's closure (johnson.h) of the same axis, from its edge list.
void BM_ClosureSparse(benchmark::State& state) {
  const Network& net = closed(static_cast<std::size_t>(state.range(0)));
  const unsigned threads = static_cast<unsigned>(state.range(1));
  const Stn& axis = net.axis(0);
  const std::size_t size = axis.size();
  std::vector<std::int64_t> m(size * size);
  for (auto _ : state) {
    if (!close_sparse(axis.edges(), {}, size, m.data(), size, ClosureOptions{threads})) {
      state.SkipWithError("inconsistent");
    }
    benchmark::ClobberMemory();
  }
  state.counters["N"] = static_cast<double>(size);
  state.counters["E"] = static_cast<double>(axis.edges().size());
  state.counters["sparse_rule"] = prefer_sparse_closure(size, axis.edges().size()) ? 1 : 0;
}
BENCHMARK(BM_ClosureSparse)->Apply([](auto* b) { closure_args(b, true); });

// A large scene checked with every endpoint's bounds, in-process (the problem
// already read): no matrix is built. Arg 1: the constraints kept, 0 for all
// (3n pairs, n sizes, n / 10 ats).
void BM_LargeCheck(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Problem p = scene(n).problem;
  const auto kept = static_cast<std::size_t>(state.range(1));
  if (kept > 0 && kept < p.constraints.size()) {
    p.constraints.erase(p.constraints.begin() + static_cast<std::ptrdiff_t>(kept),
                        p.constraints.end());
  }
  for (auto _ : state) {
    Network net = p.network();
    if (!net.add_all(p.constraints)) state.SkipWithError("inconsistent");
    benchmark::DoNotOptimize(every_range(net));
  }
  state.counters["constraints"] = static_cast<double>(p.constraints.size());
}
BENCHMARK(BM_LargeCheck)
    ->Args({1000, 0})
    ->Args({10000, 30000})
    ->Args({10000, 0})
    ->Args({100000, 0})
    ->ArgNames({"n", "kept"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// --- The paper's scene --------------------------------------------------------

// The reference's row: build, add all constraints, rigidity. The scene is
// inconsistent by design (the observed fork and knife leave no room for the cup),
// so the batch is rejected with its conflict; then every constraint is added in
// turn, keeping those that hold, and the rigidity of that network is taken.
void BM_SceneCheck(benchmark::State& state) {
  for (auto _ : state) {
    const Problem p = read_problem(kTableSettingScene, "table-setting.ara");
    Network net = p.network();
    if (net.add_all(p.constraints)) state.SkipWithError("the scene should be inconsistent");
    for (const Constraint& c : p.constraints) benchmark::DoNotOptimize(net.add(c));
    benchmark::DoNotOptimize(rigidity(net, Rigidity::pairwise));
  }
  state.SetLabel("read, check, add in turn, rigidity");
}
BENCHMARK(BM_SceneCheck)->Unit(benchmark::kMicrosecond)->UseRealTime();

// End to end: read, check, recover (the culprit search), centred placement.
void BM_SceneEndToEnd(benchmark::State& state) {
  for (auto _ : state) {
    const Problem p = read_problem(kTableSettingScene, "table-setting.ara");
    Network net = p.network();
    const AddResult checked = net.add_all(p.constraints);
    if (checked) state.SkipWithError("the scene should be inconsistent");
    Recovery r = recommend_recovery(p, checked);  // the check not made twice
    if (r.search.outcome != Culprits::Outcome::recovered) state.SkipWithError("not recovered");
    benchmark::DoNotOptimize(r.solution.boxes.data());
  }
  state.SetLabel("read, check, recover, centred placement");
}
BENCHMARK(BM_SceneEndToEnd)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
