// SPDX-License-Identifier: MIT
#include "araplus/rigidity.h"

#include <cmath>
#include <string>

namespace araplus {
namespace {

// 1 / (1 + w) for a width w in millionths, or 0 for an infinite one.
double inverse_width(Bound up, Bound down) {
  if (up.is_infinite() || down.is_infinite()) return 0.0;
  const std::int64_t width = up.value() + down.value();  // dmax - dmin
  return 1.0 / (1.0 + static_cast<double>(width) / static_cast<double>(kScale));
}

}  // namespace

Rigidity parse_rigidity(std::string_view name) {
  if (name == "pairwise") return Rigidity::pairwise;
  if (name == "reference") return Rigidity::reference;
  throw Error("unknown rigidity '" + std::string(name) + "': expected pairwise or reference");
}

std::string_view to_string(Rigidity kind) {
  return kind == Rigidity::pairwise ? "pairwise" : "reference";
}

double pair_rigidity(const Stn& axis, PointId p, PointId q) {
  return inverse_width(axis.distance(p, q), axis.distance(q, p));
}

double axis_rigidity(const Stn& axis, Rigidity kind) {
  const std::size_t endpoints = axis.size() - 1;
  if (kind == Rigidity::reference) {
    double sum = 2.0;  // the origin and the horizon, both rigid
    for (std::size_t i = 1; i <= endpoints; ++i) {
      const double r = pair_rigidity(axis, axis.origin(), axis.point(i));
      sum += r * r;
    }
    const double n = static_cast<double>(endpoints + 2);
    return std::sqrt(2.0 / (n * (n + 1.0)) * sum);
  }
  if (endpoints < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 1; i <= endpoints; ++i) {
    for (std::size_t j = i + 1; j <= endpoints; ++j) {
      const double r = pair_rigidity(axis, axis.point(i), axis.point(j));
      sum += r * r;
    }
  }
  const double pairs = static_cast<double>(endpoints) * static_cast<double>(endpoints - 1) / 2.0;
  return std::sqrt(sum / pairs);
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
