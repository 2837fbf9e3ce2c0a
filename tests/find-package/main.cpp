// Reads a scene through the installed library and checks it: exit 0 when the
// answer is the expected one (the fork-only scene is consistent).
#include <araplus/reader.h>

#include <iostream>

int main() {
  const araplus::Problem p = araplus::read_problem(
      "Fork <b[10,15], di> Cup\nFork Size[4,8][18,24]\nCup Size[4,7][4,7]\n"
      "Fork At[31,31][11,11][37,37][30,30]\n",
      "consumer");
  araplus::Network net = p.network();
  if (!net.add_all(p.constraints)) return 1;
  const araplus::Range cup = net.range(*net.find("Cup"), 0, araplus::Side::start);
  std::cout << "Cup.x- in " << cup.to_string() << "\n";
  return cup.to_string() == "[47,52]" ? 0 : 1;
}
