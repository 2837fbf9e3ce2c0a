// SPDX-License-Identifier: MIT
#include "araplus/closure.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../bench/generator.h"
#include "araplus/network.h"
#include "araplus/stn.h"

namespace araplus {
namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max();

struct Matrix {
  std::size_t n = 0, stride = 0;
  std::vector<std::int64_t> data;
};

// A random matrix of raw bounds: `density` of the off-diagonal entries finite.
// Consistent ones come from potentials (w_ij >= p_j - p_i, strict only with
// slack); `break_it` adds one entry that closes a negative (or zero strict) cycle
// with high probability.
Matrix random_matrix(bench::Rng& rng, std::size_t n, int density_percent, bool break_it,
                     std::int64_t scale) {
  Matrix m;
  m.n = n;
  m.stride = n + static_cast<std::size_t>(rng.uniform(0, 9));
  m.data.assign(n * m.stride, kInf);
  std::vector<std::int64_t> p(n);
  for (auto& x : p) x = rng.uniform(-scale, scale);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      std::int64_t& e = m.data[i * m.stride + j];
      if (i == j) {
        e = 1;
      } else if (rng.uniform(0, 99) < density_percent) {
        const std::int64_t slack = rng.uniform(0, 3) == 0 ? 0 : rng.uniform(0, scale / 4 + 1);
        const bool strict = slack > 0 && rng.uniform(0, 1) == 0;
        e = 2 * (p[j] - p[i] + slack) + (strict ? 0 : 1);
      }
    }
  }
  if (break_it && n >= 2) {
    const std::size_t i =
        static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 1));
    std::size_t j = static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 2));
    if (j >= i) ++j;
    m.data[i * m.stride + j] = 2 * (p[j] - p[i] - rng.uniform(0, 2));  // strict, at or below
  }
  return m;
}

std::vector<std::string> levels() {
  std::vector<std::string> out;
  for (const char* isa : {"baseline", "x86-64-v3", "x86-64-v4"}) {
    if (set_closure_isa(isa)) out.push_back(isa);
  }
  EXPECT_FALSE(out.empty());
  set_closure_isa(out.back().c_str());
  return out;
}

void expect_same_closure(const Matrix& input, const std::string& what) {
  Matrix plain = input;
  const bool ok = close_matrix_plain(plain.data.data(), plain.n, plain.stride);
  for (const std::string& isa : levels()) {
    ASSERT_TRUE(set_closure_isa(isa.c_str()));
    for (unsigned threads : {1u, 2u, 3u}) {
      Matrix fast = input;
      const bool fast_ok =
          close_matrix(fast.data.data(), fast.n, fast.stride, ClosureOptions{threads});
      ASSERT_EQ(fast_ok, ok) << what << " at " << isa << " with " << threads << " threads";
      if (!ok) continue;
      for (std::size_t i = 0; i < input.n; ++i) {
        for (std::size_t j = 0; j < input.n; ++j) {
          ASSERT_EQ(fast.data[i * fast.stride + j], plain.data[i * plain.stride + j])
              << what << " at " << isa << " with " << threads << " threads, entry " << i << ","
              << j;
        }
      }
    }
  }
  levels();  // back to the best level
}

TEST(Closure, SameAsPlainLoopOnRandomMatrices) {
  bench::Rng rng(20240501);
  const std::size_t sizes[] = {1,  2,  3,  4,  5,  7,  8,  9,   15,  16,  17, 31,
                               32, 33, 40, 63, 64, 65, 96, 127, 150, 257, 300};
  int consistent = 0, inconsistent = 0;
  for (std::size_t n : sizes) {
    const int cases = n >= 200 ? 3 : 12;
    for (int c = 0; c < cases; ++c) {
      const int density =
          static_cast<int>(rng.uniform(0, 4) == 0 ? rng.uniform(0, 5) : rng.uniform(5, 100));
      const bool break_it = c % 3 == 2;
      const Matrix m = random_matrix(rng, n, density, break_it, 1000);
      Matrix probe = m;
      (close_matrix_plain(probe.data.data(), probe.n, probe.stride) ? consistent : inconsistent)++;
      expect_same_closure(m, "n=" + std::to_string(n) + " case " + std::to_string(c));
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(consistent, 50);
  EXPECT_GT(inconsistent, 10);
}

TEST(Closure, SameAsPlainLoopAtTheEdgeOfTheRange) {
  // Edge magnitudes summing to just under 2^60 (the Stn invariant): the stand-in
  // infinity of the blocked kernel must stay apart from every finite sum.
  bench::Rng rng(7);
  for (int c = 0; c < 9; ++c) {
    // Small ones (one padded block) first, then the tiled kernel's sizes.
    const std::size_t n =
        c < 3 ? 5 + static_cast<std::size_t>(c) * 19 : 100 + static_cast<std::size_t>(c) * 7;
    Matrix m;
    m.n = n;
    m.stride = n;
    m.data.assign(n * n, kInf);
    for (std::size_t i = 0; i < n; ++i) m.data[i * n + i] = 1;
    const std::int64_t step = (std::int64_t{1} << 60) / static_cast<std::int64_t>(2 * n);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const std::int64_t w = step - rng.uniform(0, 5);
      m.data[i * n + i + 1] = 2 * (w / 2) + 1;     // forward: about +2^60 / 2n
      m.data[(i + 1) * n + i] = -2 * (w / 2) + 1;  // back: the same, negated
    }
    expect_same_closure(m, "range case " + std::to_string(c));
  }
}

TEST(Closure, RelaxRowMatchesScalarLoop) {
  bench::Rng rng(99);
  for (const std::string& isa : levels()) {
    ASSERT_TRUE(set_closure_isa(isa.c_str()));
    for (int c = 0; c < 200; ++c) {
      const std::size_t n = static_cast<std::size_t>(rng.uniform(0, 70));
      std::vector<std::int64_t> row(n), through(n);
      for (std::size_t j = 0; j < n; ++j) {
        row[j] = rng.uniform(0, 4) == 0 ? kInf : rng.uniform(-1000, 1000);
        through[j] = rng.uniform(0, 3) == 0 ? kInf : rng.uniform(-1000, 1000);
      }
      const std::int64_t via = rng.uniform(-1000, 1000);
      std::vector<std::int64_t> expected = row;
      for (std::size_t j = 0; j < n; ++j) {
        if (through[j] == kInf) continue;
        const std::int64_t s = via + through[j] - ((via | through[j]) & 1);
        if (s < expected[j]) expected[j] = s;
      }
      relax_row(row.data(), through.data(), via, n);
      ASSERT_EQ(row, expected) << isa << " case " << c;
    }
  }
  levels();
}

// relax_row_log: the same row as relax_row, and the log lists exactly the
// entries lowered, in order, with their old values.
TEST(Closure, RelaxRowLogRecordsEveryChange) {
  bench::Rng rng(98);
  for (const std::string& isa : levels()) {
    ASSERT_TRUE(set_closure_isa(isa.c_str()));
    for (int c = 0; c < 300; ++c) {
      const std::size_t n = static_cast<std::size_t>(rng.uniform(0, 70));
      std::vector<std::int64_t> row(n), through(n);
      for (std::size_t j = 0; j < n; ++j) {
        row[j] = rng.uniform(0, 4) == 0 ? kInf : rng.uniform(-1000, 1000);
        through[j] = rng.uniform(0, 3) == 0 ? kInf : rng.uniform(-1000, 1000);
      }
      const std::int64_t via = rng.uniform(-1000, 1000);
      std::vector<std::int64_t> expected = row, logged = row;
      relax_row(expected.data(), through.data(), via, n);
      std::vector<std::uint32_t> columns(n + 1, 7777);
      std::vector<std::int64_t> old(n + 1, 7777);
      const std::size_t k =
          relax_row_log(logged.data(), through.data(), via, n, columns.data(), old.data());
      ASSERT_EQ(logged, expected) << isa << " case " << c;
      std::vector<std::uint32_t> want_columns;
      std::vector<std::int64_t> want_old;
      for (std::size_t j = 0; j < n; ++j) {
        if (expected[j] != row[j]) {
          want_columns.push_back(static_cast<std::uint32_t>(j));
          want_old.push_back(row[j]);
        }
      }
      ASSERT_EQ(std::vector<std::uint32_t>(columns.begin(), columns.begin() + k), want_columns);
      ASSERT_EQ(std::vector<std::int64_t>(old.begin(), old.begin() + k), want_old);
      ASSERT_EQ(columns[k], 7777u);
    }
  }
  levels();
}

// The out-of-place closure leaves its input alone and writes what the in-place
// one does.
TEST(Closure, OutOfPlaceEqualsInPlace) {
  bench::Rng rng(97);
  for (int c = 0; c < 40; ++c) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform(1, 150));
    const Matrix input =
        random_matrix(rng, n, static_cast<int>(rng.uniform(0, 100)), rng.uniform(0, 3) == 0, 1000);
    Matrix in_place = input;
    const bool ok = close_matrix(in_place.data.data(), n, in_place.stride);
    std::vector<std::int64_t> out(input.data.size(), 5);
    ASSERT_EQ(close_matrix(input.data.data(), out.data(), n, input.stride), ok);
    if (!ok) continue;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        ASSERT_EQ(out[i * input.stride + j], in_place.data[i * input.stride + j]);
      }
    }
  }
}

// The small kernel copies rows a vector at a time, the last vector of a row
// overlapping the one before: the columns from n to the stride, another
// caller's memory, must stay as they were, at every level and size.
TEST(Closure, LeavesTheColumnsPastTheMatrixAlone) {
  bench::Rng rng(41);
  constexpr std::int64_t kSentinel = -12345;
  for (const std::string& isa : levels()) {
    ASSERT_TRUE(set_closure_isa(isa.c_str()));
    for (std::size_t n = 1; n < 70; ++n) {
      Matrix m = random_matrix(rng, n, 60, false, 1000);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = n; j < m.stride; ++j) m.data[i * m.stride + j] = kSentinel;
      }
      Matrix plain = m;
      ASSERT_TRUE(close_matrix_plain(plain.data.data(), n, plain.stride));
      std::vector<std::int64_t> out(m.data.size(), kSentinel);
      ASSERT_TRUE(close_matrix(m.data.data(), out.data(), n, m.stride));
      ASSERT_TRUE(close_matrix(m.data.data(), n, m.stride));
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < m.stride; ++j) {
          const std::size_t k = i * m.stride + j;
          const std::int64_t want = j < n ? plain.data[k] : kSentinel;
          ASSERT_EQ(m.data[k], want) << isa << " n=" << n << " entry " << i << "," << j;
          ASSERT_EQ(out[k], want) << isa << " n=" << n << " entry " << i << "," << j;
        }
      }
    }
  }
  levels();  // back to the best level
}

TEST(Closure, BestLevelIsReported) {
  const std::string isa = closure_isa();
  EXPECT_TRUE(isa == "x86-64-v4" || isa == "x86-64-v3" || isa == "baseline") << isa;
  EXPECT_FALSE(set_closure_isa("native"));
  EXPECT_EQ(closure_isa(), isa);
}

// The Stn paths agree: one batch (full closure) and one edge at a time
// (incremental propagation) give the same matrix on the random scenes of the
// benchmarks, and both agree with Bellman-Ford on consistency.
TEST(Closure, BatchAndIncrementalAgreeOnRandomScenes) {
  for (std::size_t n : {10u, 40u, 70u}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const bench::RandomScene scene = bench::random_scene(n, seed);
      Network batch = scene.problem.network();
      Network single = scene.problem.network();
      ASSERT_TRUE(batch.add_all(scene.problem.constraints)) << n << " " << seed;
      for (const Constraint& c : scene.problem.constraints) ASSERT_TRUE(single.add(c));
      for (int a = 0; a < 2; ++a) {
        const Stn& x = batch.axis(a);
        const Stn& y = single.axis(a);
        ASSERT_EQ(x.size(), y.size());
        EXPECT_TRUE(negative_cycle(x.edges(), x.size()).empty());
        for (std::size_t i = 0; i < x.size(); ++i) {
          for (std::size_t j = 0; j < x.size(); ++j) {
            ASSERT_EQ(x.distance(x.point(i), x.point(j)), y.distance(y.point(i), y.point(j)))
                << "n=" << n << " seed=" << seed << " axis " << a << " " << i << "," << j;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace araplus
