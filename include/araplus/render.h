// SPDX-License-Identifier: MIT
// Pictures of scenes as SVG: objects, admissible regions, placements, conflicts
// and recoveries, in the network's frame (y up), one view per pair of axes.
#pragma once

#include <array>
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

  /// What part to show, how big, and which labels (docs/render.md).
  /// Only these objects are drawn and framed; empty: every object.
  std::vector<ObjectId> objects;
  /// The frame in network units, `{x0, y0, x1, y1}` (1-D: `{t0, 0, t1, 0}`);
  /// shapes are clipped to it. None: the frame of everything drawn, padded.
  std::optional<std::array<double, 4>> crop;
  /// 3-D: only the objects whose z extent meets `[lo, hi]`, in one x-y view.
  /// None: one x-y view per level (per distinct z start of the fixed objects).
  std::optional<std::array<double, 2>> slice;
  /// The canvas in pixels, exactly; 0 by 0: it grows with the number of objects.
  int width = 0, height = 0;
  /// `automatic` places labels beside their boxes without overlap (with a
  /// leader line when moved away) and lists those without room in the legend;
  /// `all` keeps every label, overlapping if it must; `none` draws none.
  enum class Labels { automatic, all, none } labels = Labels::automatic;
};

/// The picture as an SVG document. A 1-D scene is drawn as bars on one axis, a
/// 2-D one as the x-y plane, a 3-D one as x-y views per level and the x-z and
/// y-z views, side by side. Throws Error when `width` x `height` leaves no room
/// for the views.
/// Elements carry classes, `data-object` attributes and the view transform
/// (docs/render.md).
std::string render_svg(const Drawing& d);

}  // namespace araplus
