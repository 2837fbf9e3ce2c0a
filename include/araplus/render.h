// SPDX-License-Identifier: MIT
// Pictures of scenes as SVG: objects, admissible regions, placements, conflicts
// and recoveries, in the network's frame (y up), one view per pair of axes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "araplus/problem.h"
#include "araplus/solve.h"

namespace araplus {

/// What to draw. Every pointer may be null; what is there is drawn.
struct Drawing {
  const Problem* problem = nullptr;
  /// The consistent network of the scene (bounds and exact boxes come from it).
  const Network* network = nullptr;
  /// Placements to draw for the objects that are not exactly known (`--solve`).
  const Solution* placement = nullptr;

  /// A recovery: each culprit object where it is and where it goes.
  struct Move {
    ObjectId object;
    Box from;
    Box to;
  };
  std::vector<Move> moves;
  /// Constraints that cannot hold together (indices into `problem->constraints`),
  /// listed in the legend; their objects are highlighted.
  std::vector<std::size_t> conflict;
  /// Extra lines for the legend (the chosen culprit set and its rigidity, ...).
  std::vector<std::string> legend;
  std::string title;
};

/// The picture as an SVG document. A 1-D scene is drawn as bars on one axis, a
/// 2-D one as the x-y plane, a 3-D one as three orthogonal views side by side.
/// Elements carry classes, `data-object` attributes and the view transform
/// (docs/render.md).
std::string render_svg(const Drawing& d);

}  // namespace araplus
