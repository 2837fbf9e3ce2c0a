// SPDX-License-Identifier: MIT
// The labeller's geometry (render.cpp): rectangles in pixels, and an index of
// them by the cells of a grid, so that a label's place is tested against the
// boxes near it, not against every box of a large scene.
#ifndef ARAPLUS_SRC_RECT_INDEX_H
#define ARAPLUS_SRC_RECT_INDEX_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace araplus::detail {

// A rectangle in pixels.
struct Px {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  bool meets(const Px& o, double pad = 0) const {
    return x0 < o.x1 + pad && o.x0 < x1 + pad && y0 < o.y1 + pad && o.y0 < y1 + pad;
  }
  double overlap(const Px& o) const {
    return std::max(0.0, std::min(x1, o.x1) - std::max(x0, o.x0)) *
           std::max(0.0, std::min(y1, o.y1) - std::max(y0, o.y0));
  }
  bool inside(const Px& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
  // The point of this rectangle nearest to (x, y).
  std::pair<double, double> nearest(double x, double y) const {
    return {std::clamp(x, x0, x1), std::clamp(y, y0, y1)};
  }
  double gap(const Px& o) const {
    const double dx = std::max({0.0, o.x0 - x1, x0 - o.x1});
    const double dy = std::max({0.0, o.y0 - y1, y0 - o.y1});
    return std::hypot(dx, dy);
  }
};

// Rectangles bucketed by the cells of a grid over a frame, so that the
// labeller asks about the few near a place, not every box of a large scene
// (which made labelling quadratic: 15 s for 10,000 objects). Rectangles
// past the frame fall in its border cells.
class RectIndex {
 public:
  explicit RectIndex(const Px& frame, const std::vector<Px>& rects = {})
      : frame_(frame), nx_(cells(frame.w())), ny_(cells(frame.h())), cells_(nx_ * ny_) {
    for (const Px& r : rects) add(r);
  }
  void add(const Px& r) {
    const auto k = static_cast<std::uint32_t>(rects_.size());
    rects_.push_back(r);
    seen_.push_back(0);
    if (const auto c = cells_of(r, 0)) {
      for (std::size_t j = c->j0; j <= c->j1; ++j) {
        for (std::size_t i = c->i0; i <= c->i1; ++i) cells_[j * nx_ + i].push_back(k);
      }
    } else {
      unplaced_.push_back(k);
    }
  }
  // Whether `q` meets a rectangle, with the padding of Px::meets.
  bool meets_any(const Px& q, double pad) const {
    bool any = false;
    visit(q, pad, [&](std::uint32_t k) { return !(any = q.meets(rects_[k], pad)); });
    return any;
  }
  // The area of `q` that the rectangles cover, counted with multiplicity and
  // summed in the order they were added (so the sum is the one over all,
  // bit for bit); or infinity as soon as the sum is sure to pass `above`
  // (a crowded place, refused whatever its exact sum).
  double overlap_sum(const Px& q, double above = HUGE_VAL) const {
    found_.clear();
    const std::uint64_t mark = ++mark_;
    // A sum in another order differs by far less than this part of it.
    const double sure = above * (1 + 1e-6);
    double partial = 0;
    visit(q, 0, [&](std::uint32_t k) {
      if (seen_[k] == mark) return true;
      seen_[k] = mark;
      const double o = q.overlap(rects_[k]);
      if (o > 0) found_.emplace_back(k, o);
      return (partial += o) <= sure;
    });
    if (partial > sure) return HUGE_VAL;
    std::sort(found_.begin(), found_.end());  // by index
    double sum = 0;
    for (const auto& [k, o] : found_) sum += o;
    return sum;
  }

 private:
  static constexpr double kCell = 32;  // pixels, about two labels' height
  static std::size_t cells(double extent) {
    if (!(extent > kCell)) return 1;  // a NaN too
    return static_cast<std::size_t>(std::min(std::ceil(extent / kCell), 512.0));
  }
  struct Cells {
    std::size_t i0, i1, j0, j1;
  };
  // The cells of `r` grown by `pad`, clamped to the grid; none for a
  // rectangle with a NaN (it meets nothing, but its overlap, by the min and
  // max of Px::overlap, need not be 0: such ones are visited by every query).
  std::optional<Cells> cells_of(const Px& r, double pad) const {
    if (std::isnan(r.x0) || std::isnan(r.x1) || std::isnan(r.y0) || std::isnan(r.y1)) return {};
    auto cell = [&](double v, double lo, std::size_t n) -> std::size_t {
      const double c = std::floor((v - lo) / kCell);
      if (!(c > 0)) return 0;  // a NaN too
      return c >= static_cast<double>(n - 1) ? n - 1 : static_cast<std::size_t>(c);
    };
    return Cells{cell(r.x0 - pad, frame_.x0, nx_), cell(r.x1 + pad, frame_.x0, nx_),
                 cell(r.y0 - pad, frame_.y0, ny_), cell(r.y1 + pad, frame_.y0, ny_)};
  }

  // `f(k)` for each rectangle `k` in the cells of `q` grown by `pad` (some
  // more than once), while it returns true.
  template <class F>
  void visit(const Px& q, double pad, F f) const {
    for (const std::uint32_t k : unplaced_) {
      if (!f(k)) return;
    }
    const auto c = cells_of(q, pad);
    if (!c) return;
    for (std::size_t j = c->j0; j <= c->j1; ++j) {
      for (std::size_t i = c->i0; i <= c->i1; ++i) {
        for (const std::uint32_t k : cells_[j * nx_ + i]) {
          if (!f(k)) return;
        }
      }
    }
  }

  Px frame_;
  std::size_t nx_, ny_;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::vector<Px> rects_;
  std::vector<std::uint32_t> unplaced_;  // the rectangles with a NaN
  // overlap_sum's scratch: the query that last saw each rectangle, and the
  // rectangles found with their overlaps.
  mutable std::vector<std::uint64_t> seen_;
  mutable std::uint64_t mark_ = 0;
  mutable std::vector<std::pair<std::uint32_t, double>> found_;
};

}  // namespace araplus::detail

#endif  // ARAPLUS_SRC_RECT_INDEX_H
