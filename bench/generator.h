// SPDX-License-Identifier: MIT
// A deterministic generator of the random box networks of issue 5 (the family the
// reference implementation was measured on), shared by the benchmarks and the tests.
#pragma once

#include <cstdint>
#include <vector>

#include "araplus/problem.h"
#include "araplus/solve.h"

namespace araplus::bench {

/// A random scene and the layout it was drawn from.
struct RandomScene {
  Problem problem;         ///< objects `o0`, `o1`, ... and the constraints, in order
  std::vector<Box> truth;  ///< the ground-truth layout; it satisfies every constraint
};

/// The random family: `n` boxes with integer corners in a 1000 x 1000 square
/// (sides 10 to 100); `3n` random pairs of distinct objects, each constrained by
/// the true atomic relation on each axis, every bound slot given the true gap
/// minus 0..3 (never below 0) to plus 0..3; a `Size` on every object (true side
/// minus 0..3 to plus 0..3); an `At` on every tenth object (each corner
/// coordinate plus or minus 1). So `n` objects get `3n + n + ceil(n / 10)`
/// constraints (410 for n = 100), in that order: pairs, sizes, ats.
///
/// Deterministic: the same `(n, seed)` gives the same scene on every platform
/// (a fixed 64-bit generator, no standard distributions). Always consistent,
/// since the truth satisfies every constraint. Precondition: `n >= 2`.
RandomScene random_scene(std::size_t n, std::uint64_t seed = 1);

/// A small deterministic generator (splitmix64) for the tests' and benchmarks'
/// own random data.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in `[lo, hi]` (up to a negligible modulo bias). Precondition: `lo <= hi`.
  std::int64_t uniform(std::int64_t lo, std::int64_t hi);

 private:
  std::uint64_t state_;
};

}  // namespace araplus::bench
