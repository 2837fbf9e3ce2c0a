// SPDX-License-Identifier: MIT
// Writes a scene of the random family of bench/generator.h as a `.ara` file, for
// running `ara check` on large scenes (the sparse path):
//   write-scene N [SEED] > scene.ara
#include <cstdlib>
#include <iostream>
#include <string>

#include "generator.h"

int main(int argc, char** argv) {
  using namespace araplus;
  if (argc < 2) {
    std::cerr << "usage: write-scene N [SEED]\n";
    return 2;
  }
  const auto n = static_cast<std::size_t>(std::strtoull(argv[1], nullptr, 10));
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const bench::RandomScene scene = bench::random_scene(n, seed);
  const Problem& p = scene.problem;
  auto axis = [](const AxisRelation& r) {
    std::string s = r.relation.to_string();
    if (!r.bounded) return s;
    for (int k = 0; k < info(r.relation.atom()).slot_count; ++k) s += r.slots[k].to_string();
    return s;
  };
  for (const Constraint& c : p.constraints) {
    if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
      std::cout << p.names[r->a.index()] << " <" << axis(r->axes[0]) << ", " << axis(r->axes[1])
                << "> " << p.names[r->b.index()] << "\n";
    } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
      std::cout << p.names[s->object.index()] << " Size" << s->length[0].to_string()
                << s->length[1].to_string() << "\n";
    } else {
      const auto& at = std::get<AtConstraint>(c.what);
      std::cout << p.names[at.object.index()] << " At" << at.start[0].to_string()
                << at.start[1].to_string() << at.end[0].to_string() << at.end[1].to_string()
                << "\n";
    }
  }
}
