// SPDX-License-Identifier: MIT
#include "generator.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "araplus/relation.h"

namespace araplus::bench {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::int64_t Rng::uniform(std::int64_t lo, std::int64_t hi) {
  assert(lo <= hi);
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<std::int64_t>(next() % span);
}

namespace {

// The place of x among the endpoints [s, e] of the other interval, as in Ligozat's lattice.
std::uint8_t place(std::int64_t x, std::int64_t s, std::int64_t e) {
  if (x < s) return 0;
  if (x == s) return 1;
  if (x < e) return 2;
  if (x == e) return 3;
  return 4;
}

Atom true_atom(std::int64_t as, std::int64_t ae, std::int64_t bs, std::int64_t be) {
  const std::uint8_t ps = place(as, bs, be), pe = place(ae, bs, be);
  for (int k = 0; k < kAtomCount; ++k) {
    const AtomInfo& i = info(static_cast<Atom>(k));
    if (i.start_place == ps && i.end_place == pe) return static_cast<Atom>(k);
  }
  assert(false && "every pair of proper intervals has an atom");
  return Atom::eq;
}

// A range around `value` (in units): value - 0..d to value + 0..d, not below `floor`.
Range around(Rng& rng, std::int64_t value, std::int64_t d, std::int64_t floor) {
  const std::int64_t lo = std::max(floor, value - rng.uniform(0, d));
  const std::int64_t hi = value + rng.uniform(0, d);
  return Range::closed(fixed_from_int(lo), fixed_from_int(hi));
}

}  // namespace

RandomScene random_scene(std::size_t n, std::uint64_t seed) {
  assert(n >= 2);
  Rng rng(seed * 0x2545f4914f6cdd1dull + n);
  RandomScene scene;
  Problem& p = scene.problem;
  p.dimensions = 2;
  // Integer corners, in units: start in [0, 1000 - side], side in [10, 100].
  std::vector<std::array<std::int64_t, 4>> box(n);  // x-, x+, y-, y+
  for (std::size_t k = 0; k < n; ++k) {
    p.object(std::string("o").append(std::to_string(k)));
    for (int a = 0; a < 2; ++a) {
      const std::int64_t side = rng.uniform(10, 100);
      const std::int64_t start = rng.uniform(0, 1000 - side);
      box[k][2 * a] = start;
      box[k][2 * a + 1] = start + side;
    }
    Box b;
    for (int a = 0; a < 2; ++a) {
      b.start[a] = fixed_from_int(box[k][2 * a]);
      b.end[a] = fixed_from_int(box[k][2 * a + 1]);
    }
    scene.truth.push_back(b);
  }
  for (std::size_t c = 0; c < 3 * n; ++c) {
    const std::size_t i =
        static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 1));
    std::size_t j = static_cast<std::size_t>(rng.uniform(0, static_cast<std::int64_t>(n) - 2));
    if (j >= i) ++j;
    BoxRelation r{p.id(i), p.id(j), {}};
    for (int a = 0; a < 2; ++a) {
      // Endpoint values of A-, A+, B-, B+ (the order of araplus::Endpoint).
      const std::int64_t ends[4] = {box[i][2 * a], box[i][2 * a + 1], box[j][2 * a],
                                    box[j][2 * a + 1]};
      const Atom atom = true_atom(ends[0], ends[1], ends[2], ends[3]);
      const AtomInfo& ai = info(atom);
      std::array<Range, 3> slots{};
      for (int s = 0; s < ai.slot_count; ++s) {
        const std::int64_t gap =
            ends[static_cast<int>(ai.slots[s].to)] - ends[static_cast<int>(ai.slots[s].from)];
        slots[s] = around(rng, gap, 3, 0);
      }
      r.axes[a] = AxisRelation::atom(atom, slots);
    }
    p.constraints.push_back(Constraint{r, std::nullopt});
  }
  for (std::size_t k = 0; k < n; ++k) {
    SizeConstraint s{p.id(k), {}};
    for (int a = 0; a < 2; ++a) s.length[a] = around(rng, box[k][2 * a + 1] - box[k][2 * a], 3, 1);
    p.constraints.push_back(Constraint{s, std::nullopt});
  }
  for (std::size_t k = 0; k < n; k += 10) {
    AtConstraint at{p.id(k), {}, {}};
    for (int a = 0; a < 2; ++a) {
      const std::int64_t s = box[k][2 * a], e = box[k][2 * a + 1];
      at.start[a] = Range::closed(fixed_from_int(s - 1), fixed_from_int(s + 1));
      at.end[a] = Range::closed(fixed_from_int(e - 1), fixed_from_int(e + 1));
    }
    p.constraints.push_back(Constraint{at, std::nullopt});
  }
  return scene;
}

}  // namespace araplus::bench
