// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../src/rect_index.h"

namespace araplus::detail {
namespace {

// Random rectangles (small, large, past the frame, empty, a few with a NaN)
// and random places: the index answers as every rectangle taken in turn does,
// its sums bit for bit.
TEST(RectIndex, AnswersAsEveryRectangleInTurn) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> at(-100, 700), size(0, 60), big(0, 900), share(0, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Px frame{0, 0, 600, 400};
  int stopped = 0, summed = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<Px> rects;
    const int n = static_cast<int>(rng() % 300);
    for (int k = 0; k < n; ++k) {
      const double x = at(rng), y = at(rng);
      const double w = k % 17 == 0 ? big(rng) : size(rng), h = k % 13 == 0 ? big(rng) : size(rng);
      rects.push_back({x, y, x + w, y + h});
      if (k % 97 == 5) rects.back().x1 = nan;
    }
    const RectIndex index(frame, rects);
    RectIndex grown(frame);  // the same, added one at a time
    for (const Px& r : rects) grown.add(r);
    for (int t = 0; t < 50; ++t) {
      const double x = at(rng), y = at(rng);
      const Px q{x, y, x + size(rng), y + size(rng) / 3};
      for (const double pad : {0.0, 1.0, 2.0}) {
        bool any = false;
        for (const Px& r : rects) any = any || q.meets(r, pad);
        EXPECT_EQ(index.meets_any(q, pad), any);
        EXPECT_EQ(grown.meets_any(q, pad), any);
      }
      double sum = 0;
      for (const Px& r : rects) sum += q.overlap(r);
      EXPECT_EQ(index.overlap_sum(q), sum);
      EXPECT_EQ(grown.overlap_sum(q), sum);
      // Stopped early only when the whole sum passes the bound.
      for (const double above : {sum * share(rng), sum, sum * (1 - 1e-9)}) {
        const double early = index.overlap_sum(q, above);
        if (early == HUGE_VAL) {
          EXPECT_GT(sum, above);
          ++stopped;
        } else {
          EXPECT_EQ(early, sum);
          ++summed;
        }
      }
    }
  }
  EXPECT_GT(stopped, 1000);
  EXPECT_GT(summed, 1000);
}

}  // namespace
}  // namespace araplus::detail
