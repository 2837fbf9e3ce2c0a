// SPDX-License-Identifier: MIT
// Random scenes for the culprit search's tests and benchmark: a row of observed
// objects on a fixed table, rules between neighbours, some objects displaced.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace araplus::scenes {

// The short name of the Allen atom between [a1,a2] and [b1,b2] (a1<a2, b1<b2).
inline const char* allen(int a1, int a2, int b1, int b2) {
  if (a2 < b1) return "b";
  if (b2 < a1) return "bi";
  if (a2 == b1) return "m";
  if (b2 == a1) return "mi";
  if (a1 == b1 && a2 == b2) return "eq";
  if (a1 == b1) return a2 < b2 ? "s" : "si";
  if (a2 == b2) return a1 > b1 ? "f" : "fi";
  if (a1 > b1 && a2 < b2) return "d";
  if (a1 < b1 && a2 > b2) return "di";
  return a1 < b1 ? "o" : "oi";
}

/// A 2-D `.ara` scene: `objects` movable observed objects `o0`, `o1`, ... in a row
/// along x on a fixed `table`, each with a `Size` rule and inside the table;
/// neighbours linked (most of the time) by `b[lo,hi]` gaps on x around the true
/// gap, sometimes by their true atom on y. `displaced` of them, chosen at random,
/// are observed shifted: on x by 4 to 9 (always beyond every gap's slack), or on
/// y. Deterministic in `seed`.
inline std::string random_scene(int objects, int displaced, std::uint32_t seed,
                                bool always_link = false) {
  std::mt19937 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  struct Box {
    int x1, y1, x2, y2;
  };
  std::vector<Box> boxes;
  std::vector<int> gaps;
  int x = 10;
  for (int i = 0; i < objects; ++i) {
    const int w = uniform(3, 6), y = uniform(8, 20), h = uniform(3, 8), g = uniform(3, 7);
    boxes.push_back({x, y, x + w, y + h});
    gaps.push_back(g);
    x += w + g;
  }
  const int width = x + 20, height = 40;
  std::string s = std::string("table At[0,0][0,0][") + std::to_string(width) + "," +
                  std::to_string(width) + "][" + std::to_string(height) + "," +
                  std::to_string(height) + "]\ntable fixed\n";
  auto name = [](int i) { return std::string("o").append(std::to_string(i)); };
  for (int i = 0; i < objects; ++i) {
    const Box& b = boxes[i];
    s += name(i) + " <d, d> table\n";
    s += name(i) + " Size[" + std::to_string(b.x2 - b.x1 - 1) + "," +
         std::to_string(b.x2 - b.x1 + 1) + "][" + std::to_string(b.y2 - b.y1 - 1) + "," +
         std::to_string(b.y2 - b.y1 + 1) + "]\n";
    if (i + 1 == objects) break;
    if (always_link || uniform(0, 9) < 8) {
      const int lo = gaps[i] - uniform(0, 2), hi = gaps[i] + uniform(0, 3);
      s += name(i) + " <b[" + std::to_string(lo) + "," + std::to_string(hi) + "], *> " +
           name(i + 1) + "\n";
    }
    if (uniform(0, 9) < 3) {
      const Box& c = boxes[i + 1];
      s += name(i) + " <*, " + allen(b.y1, b.y2, c.y1, c.y2) + "> " + name(i + 1) + "\n";
    }
  }
  std::vector<int> order(objects);
  for (int i = 0; i < objects; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min(displaced, objects));
  for (int i = 0; i < objects; ++i) {
    Box b = boxes[i];
    if (std::find(order.begin(), order.end(), i) != order.end()) {
      if (uniform(0, 9) < 7) {
        const int dx = uniform(4, 9) * (uniform(0, 1) ? 1 : -1);
        b.x1 += dx;
        b.x2 += dx;
      } else {
        const int dy = uniform(2, 6) * (uniform(0, 1) ? 1 : -1);
        b.y1 += dy;
        b.y2 += dy;
      }
    }
    s += name(i) + " At[" + std::to_string(b.x1) + "," + std::to_string(b.x1) + "][" +
         std::to_string(b.y1) + "," + std::to_string(b.y1) + "][" + std::to_string(b.x2) + "," +
         std::to_string(b.x2) + "][" + std::to_string(b.y2) + "," + std::to_string(b.y2) + "]\n";
  }
  return s;
}

}  // namespace araplus::scenes
