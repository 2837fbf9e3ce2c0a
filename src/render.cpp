// SPDX-License-Identifier: MIT
#include "araplus/render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "araplus/explain.h"
#include "rect_index.h"

namespace araplus {
namespace {

using detail::Px;
using detail::RectIndex;

constexpr double kPlot = 520;  // pixels of the longer side of a view
constexpr double kMarginLeft = 64, kMarginTop = 56, kMarginBottom = 56, kGap = 40;
constexpr double kLine = 18;  // legend line height
constexpr double kRow = 28;   // 1-D: height of one object's row

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// Full precision, for the transform readers recompute coordinates with.
std::string exact_num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The values that fall in a picture's frame, per axis.
struct Extent {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const Limit& l) {
    if (!l.infinite) add(to_double(l.value));
  }
  void finish() {
    if (lo > hi) lo = 0, hi = 100;
    if (hi - lo < 1e-9) lo -= 1, hi += 1;
    const double pad = 0.05 * (hi - lo);
    lo -= pad, hi += pad;
  }
  double clip(const Limit& l, bool upper) const {
    return l.infinite ? (upper ? hi : lo) : to_double(l.value);
  }
};

// A 1-2-5 tick step giving about `want` ticks over `span`.
double tick_step(double span, int want) {
  const double raw = span / want;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// A box in network values, every axis.
struct VBox {
  std::array<double, kMaxDimensions> lo{}, hi{};
};

constexpr double kFont = 12, kCharWidth = 7.2, kLabelHeight = 16;
constexpr double kBeside = 3;      // the gap between a box and a label beside it
constexpr double kMaxLeader = 56;  // how far a label may move away, on its leader line

// One view: axis `ax` across, axis `ay` up (ay < 0: the 1-D bars). `band`: the
// z range of the objects it shows (3-D levels).
struct View {
  int ax, ay;
  const Extent* ex;
  const Extent* ey;
  double left, top, scale, width, height;
  std::optional<std::array<double, 2>> band;
  std::string caption;
  double px(double x) const { return left + (x - ex->lo) * scale; }
  double py(double y) const { return top + height - (y - ey->lo) * scale; }
  Px frame() const { return {left, top, left + width, top + height}; }
};

class Svg {
 public:
  explicit Svg(const Drawing& d) : d_(d), p_(*d.problem), dims_(p_.dimensions) {
    shown_.assign(p_.names.size(), d.objects.empty());
    for (ObjectId o : d.objects) shown_.at(o.index()) = true;
    if (d.slice && dims_ != 3) throw Error("a slice needs a 3-D scene");
    if (d.crop) {
      const auto& c = *d.crop;
      if (!(c[0] < c[2]) || (dims_ > 1 && !(c[1] < c[3]))) {
        throw Error("a crop needs x0 < x1 and y0 < y1");
      }
    }
  }

  std::string render() {
    measure();
    layout(0);
    std::vector<std::string> bodies = place_all();
    if (!dropped_.empty()) {  // room for the line that names them, then place again
      layout(1);
      bodies = place_all();
    }
    std::string body;
    for (const std::string& b : bodies) body += b;
    body += legend();
    width_ = std::ceil(width_);  // whole pixels, so a PNG has the same size
    height_ = std::ceil(height_);
    std::string head = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_) +
                       "\" height=\"" + num(height_) + "\" viewBox=\"0 0 " + num(width_) + " " +
                       num(height_) + "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
    head +=
        "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"8\" "
        "markerHeight=\"8\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#b2182b\"/>"
        "</marker>"
        "<pattern id=\"hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
        "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#fee6ce\"/>"
        "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#e6550d\" stroke-width=\"1.5\"/>"
        "</pattern></defs>\n";
    head += "<rect class=\"background\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!d_.title.empty()) {
      head += "<text class=\"title\" x=\"" + num(kMarginLeft) + "\" y=\"26\" font-size=\"16\" " +
              "font-weight=\"bold\">" + escape(d_.title) + "</text>\n";
    }
    return head + body + "</svg>\n";
  }

 private:
  // Exactly known: by the network's closure, or, without a network (an
  // inconsistent scene), by an At constraint that fixes every coordinate.
  bool exact(ObjectId o) const {
    if (d_.network) return d_.network->is_exact(o);
    return observed(o) != nullptr;
  }
  const AtConstraint* observed(ObjectId o) const {
    for (const Constraint& c : p_.constraints) {
      const auto* at = std::get_if<AtConstraint>(&c.what);
      if (!at || at->object != o) continue;
      bool points = true;
      for (int a = 0; a < dims_; ++a) {
        for (const Range* r : {&at->start[a], &at->end[a]}) {
          points = points && !r->lo.infinite && !r->hi.infinite && r->lo.value == r->hi.value;
        }
      }
      if (points) return at;
    }
    return nullptr;
  }
  const Drawing::Move* move_of(ObjectId o) const {
    for (const Drawing::Move& m : d_.moves) {
      if (m.object == o) return &m;
    }
    return nullptr;
  }

  // Fixed objects (the table) and what the scene unifies with them (the
  // knowledge's Table, same box) are drawn as the background they are.
  bool background(ObjectId o) const {
    if (p_.fixed[o.index()]) return true;
    if (!exact(o)) return false;
    for (std::size_t k = 0; k < p_.names.size(); ++k) {
      const ObjectId f = p_.id(k);
      if (!p_.fixed[k] || !exact(f)) continue;
      bool same = true;
      for (int a = 0; a < dims_; ++a) {
        for (Side s : {Side::start, Side::end}) same = same && at(o, a, s) == at(f, a, s);
      }
      if (same) return true;
    }
    return false;
  }
  Range range(ObjectId o, int a, Side s) const {
    if (d_.network) return d_.network->range(o, a, s);
    const AtConstraint* at = observed(o);
    return s == Side::start ? at->start[a] : at->end[a];
  }
  double at(ObjectId o, int a, Side s) const { return to_double(range(o, a, s).lo.value); }
  // Whether object i has anything to draw (an exact box, or a region).
  bool drawable(std::size_t i) const { return exact(p_.id(i)) || d_.network; }

  VBox of(const Box& b) const {
    VBox v;
    for (int a = 0; a < dims_; ++a) v.lo[a] = to_double(b.start[a]), v.hi[a] = to_double(b.end[a]);
    return v;
  }
  // The box that stands for object i: where it goes, where it is, or its
  // admissible hull (unbounded ends at the frame).
  VBox main_box(std::size_t i) const {
    const ObjectId o = p_.id(i);
    if (const Drawing::Move* m = move_of(o)) return of(m->to);
    VBox v;
    if (exact(o)) {
      for (int a = 0; a < dims_; ++a)
        v.lo[a] = at(o, a, Side::start), v.hi[a] = at(o, a, Side::end);
      return v;
    }
    if (d_.placement) return of(d_.placement->boxes[i]);
    for (int a = 0; a < dims_; ++a) {
      v.lo[a] = extents_[a].clip(range(o, a, Side::start).lo, false);
      v.hi[a] = extents_[a].clip(range(o, a, Side::end).hi, true);
    }
    return v;
  }
  // Shown at all: chosen by --objects and meeting the slice.
  bool shown(std::size_t i) const {
    if (!shown_[i] || !drawable(i)) return false;
    if (!d_.slice) return true;
    const double lo = zlow(i), hi = zhigh(i);
    return lo <= (*d_.slice)[1] && hi >= (*d_.slice)[0];
  }
  // The z extent of object i as it stands, without frame clipping (for slices
  // and levels; an unbounded end is infinite).
  double zlow(std::size_t i) const {
    const ObjectId o = p_.id(i);
    if (const Drawing::Move* m = move_of(o)) return to_double(m->to.start[2]);
    if (exact(o)) return at(o, 2, Side::start);
    if (d_.placement) return to_double(d_.placement->boxes[i].start[2]);
    const Limit l = range(o, 2, Side::start).lo;
    return l.infinite ? -HUGE_VAL : to_double(l.value);
  }
  double zhigh(std::size_t i) const {
    const ObjectId o = p_.id(i);
    if (const Drawing::Move* m = move_of(o)) return to_double(m->to.end[2]);
    if (exact(o)) return at(o, 2, Side::end);
    if (d_.placement) return to_double(d_.placement->boxes[i].end[2]);
    const Limit l = range(o, 2, Side::end).hi;
    return l.infinite ? HUGE_VAL : to_double(l.value);
  }
  bool in_view(const View& v, std::size_t i) const {
    if (!shown(i)) return false;
    if (!v.band) return true;
    const double z = zlow(i);
    return z >= (*v.band)[0] && z < (*v.band)[1];
  }

  void measure() {
    extents_.resize(dims_);
    for (std::size_t i = 0; i < p_.names.size(); ++i) {
      if (!shown(i)) continue;
      const ObjectId o = p_.id(i);
      for (int a = 0; a < dims_; ++a) {
        for (Side s : {Side::start, Side::end}) {
          if (d_.network) {
            extents_[a].add(range(o, a, s).lo);
            extents_[a].add(range(o, a, s).hi);
          } else if (exact(o)) {
            extents_[a].add(at(o, a, s));
          }
        }
      }
      auto add_box = [&](const Box& b) {
        for (int a = 0; a < dims_; ++a) {
          extents_[a].add(to_double(b.start[a]));
          extents_[a].add(to_double(b.end[a]));
        }
      };
      if (d_.placement) add_box(d_.placement->boxes[i]);
      if (const Drawing::Move* m = move_of(o)) add_box(m->from), add_box(m->to);
    }
    for (Extent& e : extents_) e.finish();
    if (d_.crop) {  // exactly the frame asked, no padding
      const auto& c = *d_.crop;
      extents_[0].lo = c[0], extents_[0].hi = c[2];
      if (dims_ > 1) extents_[1].lo = c[1], extents_[1].hi = c[3];
    }
  }

  // 3-D levels: the distinct z starts of the fixed objects shown, each level
  // reaching up to the next (the lowest also takes what is below it).
  std::vector<std::array<double, 2>> levels() const {
    std::vector<double> starts;
    for (std::size_t i = 0; i < p_.names.size(); ++i) {
      if (p_.fixed[i] && shown(i) && exact(p_.id(i))) starts.push_back(zlow(i));
    }
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
    std::vector<std::array<double, 2>> out;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      out.push_back(
          {k == 0 ? -HUGE_VAL : starts[k], k + 1 < starts.size() ? starts[k + 1] : HUGE_VAL});
    }
    if (out.size() < 2) out = {{-HUGE_VAL, HUGE_VAL}};
    return out;
  }

  std::size_t rows() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p_.names.size(); ++i) n += shown(i);
    return std::max<std::size_t>(n, 1);
  }

  // Views side by side at `scale` pixels a unit; the canvas is sized round
  // them, or, with --size, the scale is what fills the canvas asked.
  void layout(int extra_lines) {
    struct Spec {
      int ax, ay;
      std::optional<std::array<double, 2>> band;
      std::string caption;
    };
    std::vector<Spec> specs;
    if (dims_ == 1) specs = {{0, -1, {}, ""}};
    if (dims_ == 2) specs = {{0, 1, {}, ""}};
    if (dims_ == 3) {
      if (d_.slice) {
        specs.push_back(
            {0, 1, {}, "x-y, z in [" + num((*d_.slice)[0]) + "," + num((*d_.slice)[1]) + "]"});
      } else {
        const auto ls = levels();
        for (std::size_t k = 0; k < ls.size(); ++k) {
          if (ls.size() == 1) {
            specs.push_back({0, 1, {}, "x-y, from above"});
          } else {
            const std::string lo = k == 0 ? "" : num(ls[k][0]);
            specs.push_back(
                {0, 1, ls[k],
                 "x-y, level " + std::to_string(k + 1) + ": " +
                     (k == 0               ? "z below " + num(ls[k][1])
                      : k + 1 == ls.size() ? "z from " + lo
                                           : "z from " + lo + " below " + num(ls[k][1]))});
          }
        }
      }
      specs.push_back({0, 2, {}, "x-z, from the front"});
      specs.push_back({1, 2, {}, "y-z, from the side"});
    }
    row_extent_ = {0, static_cast<double>(rows())};
    legend_extra_ = extra_lines;
    // 3-D: the views from above on one line, the front and side views under
    // them (x under x, as in a technical drawing).
    auto line_of = [&](const Spec& s) { return dims_ == 3 && s.ay == 2 ? 1 : 0; };
    const int lines = line_of(specs.back()) + 1;
    std::vector<double> sum_x(lines, 0), max_y(lines, 0), per_line(lines, 0);
    double max_x = 0;
    for (const Spec& s : specs) {
      const int l = line_of(s);
      sum_x[l] += extents_[s.ax].hi - extents_[s.ax].lo;
      per_line[l] += 1;
      max_x = std::max(max_x, extents_[s.ax].hi - extents_[s.ax].lo);
      if (s.ay >= 0) max_y[l] = std::max(max_y[l], extents_[s.ay].hi - extents_[s.ay].lo);
    }
    constexpr double kLineGap = kMarginBottom + 28;  // axis names, then the next captions
    // The canvas grows with the scene: about 40 pixels a side per object on a
    // 2-D plane, never under the old 520 nor over 1600 for the longer side.
    const double count = static_cast<double>(rows());
    const double plot = std::clamp(300 + 75 * std::sqrt(count), kPlot, 1600.0);
    double scale = plot / std::max(max_x, *std::max_element(max_y.begin(), max_y.end()));
    if (dims_ == 1) scale = plot / sum_x[0];
    row_ = kRow;
    if (d_.width > 0) {
      const double key_rows_h = kLine * key_rows(d_.width);
      const double fixed_h = kMarginTop + kMarginBottom + (lines - 1) * kLineGap + key_rows_h + 8 +
                             kLine * static_cast<double>(legend_lines().size() + legend_extra_) +
                             16;
      double by_w = HUGE_VAL, fixed_w = 0, tall = 0;
      for (int l = 0; l < lines; ++l) {
        const double w = (per_line[l] + 1) * kMarginLeft + (per_line[l] - 1) * kGap;
        fixed_w = std::max(fixed_w, w);
        by_w = std::min(by_w, (d_.width - w) / sum_x[l]);
        tall += max_y[l];
      }
      const double by_h = dims_ == 1 ? HUGE_VAL : (d_.height - fixed_h) / tall;
      scale = std::min(by_w, by_h);
      if (dims_ == 1) row_ = std::min(kRow, (d_.height - fixed_h) / count);
      if (!(scale > 0) || (dims_ == 1 && row_ < 6)) {
        throw Error(fmt_size() + " leaves no room for the picture: it needs " +
                    num(std::ceil(fixed_w + 40)) + " by " + num(std::ceil(fixed_h + 40)) +
                    " pixels at least");
      }
    }
    views_.clear();
    double left = kMarginLeft, top = kMarginTop, tallest = 0, widest = 0;
    int line = 0;
    for (const Spec& s : specs) {
      if (line_of(s) != line) {  // the next line of views
        line = line_of(s);
        widest = std::max(widest, left);
        left = kMarginLeft;
        top += tallest + kLineGap;
        tallest = 0;
      }
      const Extent& ex = extents_[s.ax];
      const Extent& ey = s.ay >= 0 ? extents_[s.ay] : row_extent_;
      View v{s.ax,
             s.ay,
             &ex,
             &ey,
             left,
             top,
             scale,
             (ex.hi - ex.lo) * scale,
             s.ay >= 0 ? (ey.hi - ey.lo) * scale : row_ * count,
             s.band,
             s.caption};
      views_.push_back(v);
      left += v.width + kMarginLeft + kGap;
      tallest = std::max(tallest, v.height);
    }
    widest = std::max(widest, left);
    // Wide enough for the title (bold, about 10 pixels a character) and the
    // legend (about 7.5).
    std::size_t text = 0;
    for (const std::string& line : legend_lines()) text = std::max(text, line.size());
    width_ = std::max({widest - kGap, 480.0, kMarginLeft + 7.5 * static_cast<double>(text),
                       kMarginLeft + 10.0 * static_cast<double>(d_.title.size()) + 16});
    if (d_.width > 0) width_ = d_.width;
    key_top_ = top + tallest + kMarginBottom;
    legend_top_ = key_top_ + kLine * key_rows(width_) + 8;
    const std::size_t said = legend_lines().size() + static_cast<std::size_t>(legend_extra_);
    height_ = said ? legend_top_ + kLine * static_cast<double>(said) + 8
                   : key_top_ + kLine * (key_rows(width_) - 1) + 16;
    if (d_.height > 0) height_ = d_.height;
  }
  std::string fmt_size() const {
    return "a canvas of " + std::to_string(d_.width) + "x" + std::to_string(d_.height);
  }

  std::vector<std::string> place_all() {
    dropped_.clear();
    std::vector<std::string> out;
    for (const View& v : views_) out.push_back(view(v));
    return out;
  }

  // The pixel rectangle of value rectangle [x0,x1] x [y0,y1] in view v (row
  // units in 1-D), clipped to the view's frame; none when wholly outside.
  std::optional<Px> pixels(const View& v, double x0, double x1, double y0, double y1) const {
    Px r;
    r.x0 = v.px(x0), r.x1 = v.px(x1);
    if (v.ay < 0) {
      r.y0 = v.top + y0 * row_ + 4;
      r.y1 = v.top + y1 * row_ - 4;
    } else {
      r.y0 = v.py(y1), r.y1 = v.py(y0);
    }
    const Px f = v.frame();
    if (r.x1 < f.x0 || r.x0 > f.x1 || r.y1 < f.y0 || r.y0 > f.y1) return std::nullopt;
    r.x0 = std::clamp(r.x0, f.x0, f.x1), r.x1 = std::clamp(r.x1, f.x0, f.x1);
    r.y0 = std::clamp(r.y0, f.y0, f.y1), r.y1 = std::clamp(r.y1, f.y0, f.y1);
    return r;
  }
  static std::string rect(const Px& r, const std::string& cls, const std::string& object,
                          const std::string& style) {
    return "<rect class=\"" + cls + "\" data-object=\"" + escape(object) + "\" x=\"" + num(r.x0) +
           "\" y=\"" + num(r.y0) + "\" width=\"" + num(std::max(r.w(), 0.5)) + "\" height=\"" +
           num(std::max(r.h(), 0.5)) + "\" " + style + "><title>" + escape(object) +
           "</title></rect>\n";
  }

  // A label waiting for its place: the objects it names and the box it names them at.
  struct Wanted {
    std::string text;
    std::vector<std::string> objects;
    Px anchor;
    bool conflict;
    bool background;  // a fixed object's: labelled last, where room is left
  };

  std::string view(const View& v) {
    // The view transform, for readers of the picture: pixel x = left + (x - x0) * scale,
    // pixel y = bottom - (y - y0) * scale.
    std::string axes_attr = p_.axis_names[v.ax];
    if (v.ay >= 0) axes_attr += p_.axis_names[v.ay];
    if (dims_ > 1) axes_attr = std::string(1, axis_name(v.ax)) + axis_name(v.ay);
    std::string s = "<g class=\"view\" data-axes=\"" + escape(axes_attr) + "\" data-scale=\"" +
                    exact_num(v.scale) + "\" data-left=\"" + exact_num(v.left) +
                    "\" data-bottom=\"" + exact_num(v.top + v.height) + "\" data-x0=\"" +
                    exact_num(v.ex->lo) + "\" data-y0=\"" + exact_num(v.ey->lo) + "\"";
    if (v.band) {
      s += " data-band=\"" + exact_num((*v.band)[0]) + "," + exact_num((*v.band)[1]) + "\"";
    }
    s += ">\n";
    s += "<rect class=\"frame\" x=\"" + num(v.left) + "\" y=\"" + num(v.top) + "\" width=\"" +
         num(v.width) + "\" height=\"" + num(v.height) + "\" fill=\"none\" stroke=\"#bdbdbd\"/>\n";
    if (!v.caption.empty()) {
      s += "<text class=\"view-caption\" x=\"" + num(v.left) + "\" y=\"" + num(v.top - 8) +
           "\" font-size=\"12\" fill=\"#525252\">" + escape(v.caption) + "</text>\n";
    }
    std::vector<bool> involved(p_.names.size(), false);
    for (std::size_t k : d_.conflict) {
      const Constraint& c = p_.constraints[k];
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, BoxRelation>) {
              involved[x.a.index()] = involved[x.b.index()] = true;
            } else {
              involved[x.object.index()] = true;
            }
          },
          c.what);
    }
    std::string fixed, regions, boxes, placements, moves, outlines;
    std::vector<std::pair<double, std::string>> fixed_at;  // by area: the largest drawn first
    // Labels of objects with the same box on every axis are merged ("fork = Fork");
    // objects that only look alike in this projection keep their own.
    std::map<std::vector<double>, std::size_t> label_of;
    std::vector<Wanted> wanted;
    std::vector<Px> obstacles;  // conflict outlines: no label covers them
    std::vector<Px> shapes;     // every object's box: labels avoid covering them
    auto label = [&](std::size_t i, const Px& anchor, const std::string& text) {
      const VBox b = main_box(i);
      std::vector<double> key(b.lo.begin(), b.lo.begin() + dims_);
      key.insert(key.end(), b.hi.begin(), b.hi.begin() + dims_);
      auto [it, fresh] = label_of.emplace(key, wanted.size());
      if (fresh) {
        wanted.push_back({text, {p_.names[i]}, anchor, involved[i], background(p_.id(i))});
      } else {
        wanted[it->second].text += " = " + text;
        wanted[it->second].objects.push_back(p_.names[i]);
        wanted[it->second].conflict = wanted[it->second].conflict || involved[i];
        wanted[it->second].background = wanted[it->second].background && background(p_.id(i));
      }
    };
    auto outline = [&](const Px& r, const std::string& name) {
      outlines +=
          rect(r, "conflict-outline", name, "fill=\"none\" stroke=\"#b2182b\" stroke-width=\"3\"");
      obstacles.push_back(r);
    };
    std::size_t row = 0;
    for (std::size_t i = 0; i < p_.names.size(); ++i) {
      if (!in_view(v, i)) continue;
      const ObjectId o = p_.id(i);
      const std::string& name = p_.names[i];
      const double r0 = static_cast<double>(row), r1 = r0 + 1;
      ++row;
      auto in = [&](const VBox& b) {
        return v.ay >= 0 ? pixels(v, b.lo[v.ax], b.hi[v.ax], b.lo[v.ay], b.hi[v.ay])
                         : pixels(v, b.lo[v.ax], b.hi[v.ax], r0, r1);
      };
      const Drawing::Move* m = move_of(o);
      if (exact(o)) {
        const auto r = m ? std::nullopt : in(main_box(i));
        if (r) {
          if (!background(o)) shapes.push_back(*r);  // labels may cover the background
          if (background(o)) {
            fixed_at.push_back({r->w() * r->h(),
                                rect(*r, "object fixed", name,
                                     "fill=\"#f0f0f0\" stroke=\"#969696\" stroke-width=\"1.5\"")});
            label(i, *r, name);
          } else {
            boxes += rect(*r, involved[i] ? "object exact conflict" : "object exact", name,
                          involved[i] ? "fill=\"#c6dbef\" stroke=\"#b2182b\" stroke-width=\"3\""
                                      : "fill=\"#c6dbef\" stroke=\"#08306b\" stroke-width=\"1.5\"");
            label(i, *r, name);
          }
          if (involved[i]) outline(*r, name);
        }
      } else if (d_.network) {
        // Admissible region: lower corner, upper corner, hull.
        VBox lower, upper, hull = main_box(i);
        for (int a = 0; a < dims_; ++a) {
          const Range st = range(o, a, Side::start), en = range(o, a, Side::end);
          lower.lo[a] = extents_[a].clip(st.lo, false), lower.hi[a] = extents_[a].clip(st.hi, true);
          upper.lo[a] = extents_[a].clip(en.lo, false), upper.hi[a] = extents_[a].clip(en.hi, true);
          hull.lo[a] = lower.lo[a], hull.hi[a] = upper.hi[a];
          if (v.ay >= 0 && a == v.ay) hull.lo[a] = std::min(lower.lo[a], upper.lo[a]);
          if (v.ay >= 0 && a == v.ay) hull.hi[a] = std::max(lower.hi[a], upper.hi[a]);
        }
        const auto h = in(hull);
        if (h) {
          regions += rect(
              *h, involved[i] ? "region hull conflict" : "region hull", name,
              "fill=\"none\" stroke=\"#e6550d\" stroke-width=\"1.5\" stroke-dasharray=\"6,3\"");
          if (involved[i]) outline(*h, name);
        }
        if (const auto r = in(lower)) {
          regions += rect(
              *r, "region lower", name,
              "fill=\"url(#hatch)\" fill-opacity=\"0.8\" stroke=\"#e6550d\" stroke-width=\"0.8\"");
        }
        if (const auto r = in(upper)) {
          regions += rect(*r, "region upper", name,
                          "fill=\"#fdae6b\" fill-opacity=\"0.55\" stroke=\"#a63603\" "
                          "stroke-width=\"0.8\" stroke-dasharray=\"2,2\"");
        }
        if (!m) {
          if (d_.placement) {
            if (const auto r = in(of(d_.placement->boxes[i]))) {
              placements += rect(*r, "placement", name,
                                 "fill=\"#a1d99b\" stroke=\"#00441b\" stroke-width=\"2\"");
              shapes.push_back(*r);
              label(i, *r, name);
            }
          } else if (h) {
            shapes.push_back(*h);
            label(i, *h, name);
          }
        }
      }
      if (m) {
        const auto from = in(of(m->from)), to = in(of(m->to));
        if (from) {
          moves += rect(*from, "culprit from", name,
                        "fill=\"none\" stroke=\"#b2182b\" stroke-width=\"2\" "
                        "stroke-dasharray=\"5,3\"");
          shapes.push_back(*from);
        }
        if (to) {
          moves += rect(*to, "culprit to", name,
                        "fill=\"#f4a582\" stroke=\"#b2182b\" stroke-width=\"2.5\"");
          shapes.push_back(*to);
          label(i, *to, name + " (moved)");
        }
        if (from && to) {
          moves += "<line class=\"move\" data-object=\"" + escape(name) + "\" x1=\"" +
                   num((from->x0 + from->x1) / 2) + "\" y1=\"" + num((from->y0 + from->y1) / 2) +
                   "\" x2=\"" + num((to->x0 + to->x1) / 2) + "\" y2=\"" +
                   num((to->y0 + to->y1) / 2) +
                   "\" stroke=\"#b2182b\" stroke-width=\"2\" marker-end=\"url(#arrow)\"/>\n";
        }
      }
    }
    std::stable_sort(fixed_at.begin(), fixed_at.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& f : fixed_at) fixed += f.second;
    const std::string labels = place_labels(v, wanted, obstacles, shapes);
    // Conflicts above everything, so nothing of another level or object hides them.
    s += fixed + boxes + regions + placements + moves + outlines + labels + axes(v) + "</g>\n";
    return s;
  }

  // Places each wanted label: inside its box when it fits, else beside it, else
  // up to kMaxLeader pixels away with a leader line, never over another label or
  // a conflict outline, inside the view's frame (so never over the title or the
  // legend), preferring places that hide the fewest other boxes. A label without
  // such a place is dropped (its name goes to the legend), or, with --labels
  // all, put above its box regardless.
  std::string place_labels(const View& v, std::vector<Wanted> wanted,
                           const std::vector<Px>& obstacles, const std::vector<Px>& shapes) {
    if (d_.labels == Drawing::Labels::none) return "";
    // Conflicts first, then the smallest boxes: they have the fewest good places.
    std::stable_sort(wanted.begin(), wanted.end(), [](const Wanted& a, const Wanted& b) {
      if (a.conflict != b.conflict) return a.conflict;
      if (a.background != b.background) return b.background;
      return a.anchor.w() * a.anchor.h() < b.anchor.w() * b.anchor.h();
    });
    const Px frame = v.frame();
    RectIndex taken(frame);
    const RectIndex conflicts(frame, obstacles), boxes(frame, shapes);
    std::string out;
    for (const Wanted& w : wanted) {
      const double lw = kCharWidth * static_cast<double>(w.text.size()) + 6, lh = kLabelHeight;
      const Px& a = w.anchor;
      const double cx = (a.x0 + a.x1) / 2, cy = (a.y0 + a.y1) / 2;
      auto at = [&](double x, double y) {
        return Px{x - lw / 2, y - lh / 2, x + lw / 2, y + lh / 2};
      };
      std::vector<std::pair<Px, double>> tries;  // place, distance moved
      if (a.w() >= lw + 2 && a.h() >= lh) {      // inside: a background's in its corner
        const Px corner{a.x0 + 2, a.y0 + 2, a.x0 + 2 + lw, a.y0 + 2 + lh};
        tries.push_back({w.background ? corner : at(cx, cy), 0});
        tries.push_back({w.background ? at(cx, cy) : corner, 0});
      }
      const double g = kBeside;
      for (const Px& p :
           {at(cx, a.y0 - g - lh / 2), at(cx, a.y1 + g + lh / 2), at(a.x1 + g + lw / 2, cy),
            at(a.x0 - g - lw / 2, cy), Px{a.x0, a.y0 - g - lh, a.x0 + lw, a.y0 - g},
            Px{a.x1 - lw, a.y0 - g - lh, a.x1, a.y0 - g},
            Px{a.x0, a.y1 + g, a.x0 + lw, a.y1 + g + lh},
            Px{a.x1 - lw, a.y1 + g, a.x1, a.y1 + g + lh}}) {
        tries.push_back({p, 0});
      }
      for (double d = 14; d <= kMaxLeader; d += 14) {
        for (int k = 0; k < 16; ++k) {
          const double t = k * M_PI / 8, ux = std::cos(t), uy = std::sin(t);
          // Out from the box's edge by d along direction t.
          const double ex = ux >= 0 ? a.x1 + lw / 2 : a.x0 - lw / 2;
          const double ey = uy >= 0 ? a.y1 + lh / 2 : a.y0 - lh / 2;
          const double bx = std::abs(ux) < 1e-9 ? cx : ex, by = std::abs(uy) < 1e-9 ? cy : ey;
          tries.push_back({at(bx + ux * d, by + uy * d), d});
        }
      }
      auto free = [&](const Px& p) {
        if (!p.inside(frame)) return false;
        return !taken.meets_any(p, 1) && !conflicts.meets_any(p, 2);
      };
      double best_cost = HUGE_VAL;
      std::optional<std::pair<Px, double>> best;
      for (const auto& [p, d] : tries) {
        if (!free(p)) continue;
        // Uncluttered: in auto, a label hides at most a third of its area of
        // other boxes (its own box does not count).
        const bool automatic = d_.labels == Drawing::Labels::automatic;
        const double own = p.overlap(a), most = lw * lh / 3;
        const double hidden = boxes.overlap_sum(p, automatic ? most + own : HUGE_VAL) - own;
        if (automatic && hidden > most) continue;
        const double cost = std::max(hidden, 0.0) + 12 * d;
        if (cost < best_cost) best_cost = cost, best = {p, d};
      }
      if (!best && d_.labels == Drawing::Labels::all) best = tries[tries.size() > 1 ? 1 : 0];
      if (!best) {
        for (const std::string& o : w.objects) dropped_.push_back(o);
        continue;
      }
      const Px& p = best->first;
      taken.add(p);
      std::string objects;
      for (const std::string& o : w.objects) objects += (objects.empty() ? "" : " ") + o;
      if (p.gap(a) > kBeside + 0.5) {
        const auto [qx, qy] = p.nearest(cx, cy);
        const auto [ax, ay] = a.nearest(qx, qy);
        out += "<line class=\"leader\" data-objects=\"" + escape(objects) + "\" x1=\"" + num(ax) +
               "\" y1=\"" + num(ay) + "\" x2=\"" + num(qx) + "\" y2=\"" + num(qy) +
               "\" stroke=\"#525252\" stroke-width=\"1\"/>\n";
      }
      out += "<rect class=\"label-box\" data-objects=\"" + escape(objects) + "\" x=\"" + num(p.x0) +
             "\" y=\"" + num(p.y0) + "\" width=\"" + num(p.w()) + "\" height=\"" + num(p.h()) +
             "\" fill=\"white\" fill-opacity=\"0.75\" rx=\"2\"/>\n";
      out += "<text class=\"label\" data-objects=\"" + escape(objects) + "\" x=\"" +
             num((p.x0 + p.x1) / 2) + "\" y=\"" + num(p.y1 - 4) + "\" font-size=\"" + num(kFont) +
             "\" text-anchor=\"middle\" fill=\"#111\">" + escape(w.text) + "</text>\n";
    }
    return out;
  }

  std::string axes(const View& v) const {
    std::string s;
    auto ticks = [&](const Extent& e, bool across) {
      const double step =
          tick_step(e.hi - e.lo, std::max(3, static_cast<int>((across ? v.width : v.height) / 70)));
      for (double t = std::ceil(e.lo / step) * step; t <= e.hi + 1e-9; t += step) {
        if (across) {
          const double x = v.px(t), y = v.top + v.height;
          s += "<line class=\"tick\" x1=\"" + num(x) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x) +
               "\" y2=\"" + num(y + 5) + "\" stroke=\"#525252\"/>";
          s += "<text class=\"tick-label\" x=\"" + num(x) + "\" y=\"" + num(y + 18) +
               "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#525252\">" + num(t) +
               "</text>\n";
        } else {
          const double y = v.py(t);
          s += "<line class=\"tick\" x1=\"" + num(v.left - 5) + "\" y1=\"" + num(y) + "\" x2=\"" +
               num(v.left) + "\" y2=\"" + num(y) + "\" stroke=\"#525252\"/>";
          s += "<text class=\"tick-label\" x=\"" + num(v.left - 8) + "\" y=\"" + num(y + 4) +
               "\" font-size=\"11\" text-anchor=\"end\" fill=\"#525252\">" + num(t) + "</text>\n";
        }
      }
    };
    ticks(*v.ex, true);
    const std::string across = dims_ == 1 ? p_.axis_names[0] : std::string(1, axis_name(v.ax));
    s += "<text class=\"axis-name\" x=\"" + num(v.left + v.width / 2) + "\" y=\"" +
         num(v.top + v.height + 38) + "\" font-size=\"13\" text-anchor=\"middle\">" +
         escape(across) + "</text>\n";
    if (v.ay >= 0) {
      ticks(*v.ey, false);
      s += "<text class=\"axis-name\" x=\"" + num(v.left - 44) + "\" y=\"" +
           num(v.top + v.height / 2) + "\" font-size=\"13\" text-anchor=\"middle\">" +
           std::string(1, axis_name(v.ay)) + "</text>\n";
    } else {
      std::size_t row = 0;
      for (std::size_t i = 0; i < p_.names.size(); ++i) {
        if (!in_view(v, i)) continue;
        s += "<text class=\"row-label\" x=\"" + num(v.left - 8) + "\" y=\"" +
             num(v.top + (static_cast<double>(row++) + 0.5) * row_ + 4) +
             "\" font-size=\"11\" text-anchor=\"end\">" + escape(p_.names[i]) + "</text>\n";
      }
    }
    return s;
  }

  std::vector<std::string> legend_lines() const {
    std::vector<std::string> lines = d_.legend;
    if (!d_.conflict.empty()) {
      lines.push_back("These constraints cannot all hold at once:");
      for (std::size_t k : d_.conflict) {
        const Constraint& c = p_.constraints[k];
        lines.push_back("  line " + std::to_string(c.source ? c.source->line : 0) + ": " +
                        (c.source ? c.source->text : explain(c, p_.names, dims_)));
      }
    }
    return lines;
  }
  // The line naming the labels without room, as many names as fit the width.
  std::string dropped_line() const {
    std::vector<std::string> names = dropped_;
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    std::string line = "Not labelled for lack of room (hover for the name): ";
    const double room = (width_ - 2 * kMarginLeft) / 7.5;
    std::size_t k = 0;
    for (; k < names.size(); ++k) {
      const std::string more = " and " + std::to_string(names.size() - k) + " more";
      if (static_cast<double>(line.size() + names[k].size() + 2 + more.size()) > room) break;
      line += (k ? ", " : "") + names[k];
    }
    if (k < names.size()) line += (k ? " and " : "") + std::to_string(names.size() - k) + " more";
    return line;
  }

  // The key: one swatch per kind of shape in the picture, wrapped to the width.
  struct KeyEntry {
    const char* style;
    std::string text;
  };
  std::vector<KeyEntry> key_entries() const {
    const bool regions = d_.network != nullptr;
    const bool one = dims_ == 1;  // an interval has a start and an end, not corners
    std::vector<KeyEntry> out{
        {"fill=\"#c6dbef\" stroke=\"#08306b\" stroke-width=\"1.5\"", "exactly known"}};
    if (regions) {
      out.push_back({"fill=\"url(#hatch)\" stroke=\"#e6550d\" stroke-width=\"0.8\"",
                     one ? "start may go" : "lower corner may go"});
      out.push_back(
          {"fill=\"#fdae6b\" fill-opacity=\"0.55\" stroke=\"#a63603\" stroke-dasharray=\"2,2\"",
           one ? "end may go" : "upper corner may go"});
      out.push_back(
          {"fill=\"none\" stroke=\"#e6550d\" stroke-width=\"1.5\" stroke-dasharray=\"6,3\"",
           one ? "admissible interval" : "admissible hull"});
    }
    if (d_.placement)
      out.push_back(
          {"fill=\"#a1d99b\" stroke=\"#00441b\" stroke-width=\"2\"", "centred placement"});
    if (!d_.moves.empty()) {
      out.push_back({"fill=\"none\" stroke=\"#b2182b\" stroke-width=\"2\" stroke-dasharray=\"5,3\"",
                     "culprit, observed"});
      out.push_back(
          {"fill=\"#f4a582\" stroke=\"#b2182b\" stroke-width=\"2.5\"", "culprit, new place"});
    }
    if (!d_.conflict.empty()) {
      out.push_back({"fill=\"none\" stroke=\"#b2182b\" stroke-width=\"3\"", "in the conflict"});
    }
    return out;
  }
  static double key_width(const KeyEntry& e) {
    return 40 + 7.0 * static_cast<double>(e.text.size());
  }
  int key_rows(double width) const {
    int rows = 1;
    double x = kMarginLeft;
    for (const KeyEntry& e : key_entries()) {
      if (x + key_width(e) > width && x > kMarginLeft) ++rows, x = kMarginLeft;
      x += key_width(e);
    }
    return rows;
  }
  std::string key(double y) const {
    std::string s = "<g class=\"key\">";
    double x = kMarginLeft;
    for (const KeyEntry& e : key_entries()) {
      if (x + key_width(e) > width_ && x > kMarginLeft) y += kLine, x = kMarginLeft;
      s += "<rect x=\"" + num(x) + "\" y=\"" + num(y - 11) + "\" width=\"22\" height=\"13\" " +
           e.style + "/>";
      s += "<text x=\"" + num(x + 28) + "\" y=\"" + num(y) + "\" font-size=\"12\">" +
           escape(e.text) + "</text>";
      x += key_width(e);
    }
    return s + "</g>\n";
  }

  std::string legend() const {
    std::string s = "<g class=\"legend\">\n";
    s += key(key_top_);
    double y = legend_top_;
    std::vector<std::string> lines = legend_lines();
    if (!dropped_.empty()) lines.push_back(dropped_line());
    for (const std::string& line : lines) {
      s += "<text class=\"legend-line\" x=\"" + num(kMarginLeft) + "\" y=\"" + num(y) +
           "\" font-size=\"13\" xml:space=\"preserve\">" + escape(line) + "</text>\n";
      y += kLine;
    }
    return s + "</g>\n";
  }

  const Drawing& d_;
  const Problem& p_;
  int dims_;
  std::vector<bool> shown_;
  std::vector<Extent> extents_;
  Extent row_extent_;
  std::vector<View> views_;
  std::vector<std::string> dropped_;
  double row_ = kRow;
  int legend_extra_ = 0;
  double width_ = 0, height_ = 0, key_top_ = 0, legend_top_ = 0;
};

}  // namespace

std::string render_svg(const Drawing& d) {
  if (!d.problem) throw Error("render_svg needs a problem");
  return Svg(d).render();
}

}  // namespace araplus
