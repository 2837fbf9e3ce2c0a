// SPDX-License-Identifier: MIT
#include "araplus/rigidity.h"

#include <cmath>
#include <string>

namespace araplus {

Rigidity parse_rigidity(std::string_view name) {
  if (name == "pairwise") return Rigidity::pairwise;
  if (name == "reference") return Rigidity::reference;
  throw Error("unknown rigidity '" + std::string(name) + "': expected pairwise or reference");
}

std::string_view to_string(Rigidity kind) {
  return kind == Rigidity::pairwise ? "pairwise" : "reference";
}

double pair_rigidity(const Stn& axis, PointId p, PointId q) {
  return pair_rigidity(axis.distance(p, q), axis.distance(q, p));
}

double axis_rigidity(const Stn& axis, Rigidity kind) {
  return axis_rigidity_of(axis.size(), kind, [&](std::size_t i, std::size_t j) {
    return axis.distance(axis.point(i), axis.point(j));
  });
}

double rigidity(std::span<const Stn> axes, Rigidity kind) {
  double sum = 0.0;
  for (const Stn& axis : axes) sum += axis_rigidity(axis, kind);
  return sum / static_cast<double>(axes.size());
}

double rigidity(const Network& net, Rigidity kind) {
  double sum = 0.0;
  for (int a = 0; a < net.dimensions(); ++a) sum += axis_rigidity(net.axis(a), kind);
  return sum / net.dimensions();
}

}  // namespace araplus
