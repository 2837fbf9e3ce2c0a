// SPDX-License-Identifier: MIT
// The RMS rigidity of a closed network (the paper's Section VI): how little slack
// its points have, in [0, 1]. Recovery prefers the culprit set that leaves the
// least rigid network.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>

#include "araplus/network.h"
#include "araplus/stn.h"

namespace araplus {

/// Which definition of rigidity to compute. Both are means over the axes of a
/// per-axis value, and both read widths in the user's unit (a width of 1e-6 is
/// one millionth of a unit), so they depend on the unit, as the paper's does.
///
/// `pairwise`, the definition the paper prints (after Hunsberger's RMS rigidity):
/// on an axis with n objects, over all P = 2n(2n-1)/2 unordered pairs of distinct
/// endpoints (p, q) (the `x-` and `x+` of every object; the origin is not an
/// endpoint of an object and is left out, which is what the paper's normaliser
/// 2/(2V(2V-1)) counts),
///
///     Rig(S_x) = sqrt(1/P * sum (1 / (1 + dmax(p,q) - dmin(p,q)))^2),
///
/// with dmax = the closure's bound on x_q - x_p and dmin = minus its bound on
/// x_p - x_q. A pair whose distance is unbounded either way counts 0. Strictness is
/// ignored: a strict bound counts as its value (the supremum). O(n^2) per axis.
///
/// `reference`, what the authors' implementation computes (meta-csp's
/// `APSPSolver.getRMSRigidity`), which is where the paper's printed numbers come
/// from: per point against the origin only, r_i = 1 / (1 + ub_i - lb_i), over the
/// 2n endpoints plus the origin and the solver's horizon point, both counted as
/// rigid (r = 1), so N = 2n + 2 and
///
///     Rig(S_x) = sqrt(2 / (N (N + 1)) * (2 + sum over endpoints r_i^2)).
///
/// The authors' solver bounds every point by its horizon; here an unbounded
/// point counts 0 instead (the limit of a far horizon). O(n) per axis.
/// It exists to reproduce the paper's Section VII, not because it is better: it
/// ignores how points constrain each other, and the normaliser 2/(N(N+1)) is the
/// pair count's and not the point count's, so even a fully rigid network scores
/// sqrt(2/(N+1)) < 1.
enum class Rigidity { pairwise, reference };

/// `pairwise` or `reference` from its name; throws Error naming the valid ones.
Rigidity parse_rigidity(std::string_view name);
/// The name `parse_rigidity` reads.
std::string_view to_string(Rigidity kind);

/// The relative rigidity 1 / (1 + dmax - dmin) of two points p, q given the
/// closure's bounds `up` on x_q - x_p (dmax) and `down` on x_p - x_q (-dmin), or 0
/// when either is infinite. Inline: the rigidity of a network calls it once a
/// pair of points, which a culprit search does for every culprit set.
inline double pair_rigidity(Bound up, Bound down) {
  if (up.is_infinite() || down.is_infinite()) return 0.0;
  const std::int64_t width = (up.value() + down.value()).millionths();  // dmax - dmin
  return 1.0 / (1.0 + static_cast<double>(width) / static_cast<double>(kScale));
}

/// The same for two points of a closed Stn. 1 for a point with itself.
double pair_rigidity(const Stn& axis, PointId p, PointId q);

/// Rig(S_x) of one axis of a network: an Stn whose point 0 is the origin and
/// whose points 2k+1, 2k+2 are object k's endpoints (so `size()` is odd).
/// An axis without objects has rigidity 0 under `pairwise` (no pairs).
double axis_rigidity(const Stn& axis, Rigidity kind);

/// `axis_rigidity` of an axis known only through its closed distances: `points`
/// points laid out as above, `distance(i, j)` the tightest bound (a Bound) on
/// x_j - x_i for point indices i, j. Same arithmetic in the same order as
/// `axis_rigidity`, so the same distances give the same double bit for bit. For
/// closures kept outside an Stn (an AnchoredStn, the culprit search's nodes).
template <class Distance>
double axis_rigidity_of(std::size_t points, Rigidity kind, const Distance& distance) {
  const std::size_t endpoints = points - 1;
  if (kind == Rigidity::reference) {
    double sum = 2.0;  // the origin and the horizon, both rigid
    for (std::size_t i = 1; i <= endpoints; ++i) {
      const double r = pair_rigidity(distance(0, i), distance(i, 0));
      sum += r * r;
    }
    const double n = static_cast<double>(endpoints + 2);
    return std::sqrt(2.0 / (n * (n + 1.0)) * sum);
  }
  if (endpoints < 2) return 0.0;
  // Pairs in tiles, so that the reads of distance(j, i), a column of a
  // row-major matrix, stay in cache.
  constexpr std::size_t kTile = 32;
  double sum = 0.0;
  for (std::size_t ti = 1; ti <= endpoints; ti += kTile) {
    for (std::size_t tj = ti; tj <= endpoints; tj += kTile) {
      for (std::size_t i = ti; i < ti + kTile && i <= endpoints; ++i) {
        for (std::size_t j = std::max(tj, i + 1); j < tj + kTile && j <= endpoints; ++j) {
          const double r = pair_rigidity(distance(i, j), distance(j, i));
          sum += r * r;
        }
      }
    }
  }
  const double pairs = static_cast<double>(endpoints) * static_cast<double>(endpoints - 1) / 2.0;
  return std::sqrt(sum / pairs);
}

/// The mean of `axis_rigidity` over the axes given (one per dimension).
/// Precondition: `axes` is not empty.
double rigidity(std::span<const Stn> axes, Rigidity kind);

/// The rigidity of a network: the mean over its axes.
double rigidity(const Network& net, Rigidity kind = Rigidity::pairwise);

}  // namespace araplus
