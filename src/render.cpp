// SPDX-License-Identifier: MIT
#include "araplus/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

#include "araplus/explain.h"

namespace araplus {
namespace {

constexpr double kPlot = 520;  // pixels of the longer side of a view
constexpr double kMarginLeft = 64, kMarginTop = 48, kMarginBottom = 56, kGap = 40;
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

// One view: axis `ax` across, axis `ay` up (ay < 0: the 1-D bars).
struct View {
  int ax, ay;
  const Extent* ex;
  const Extent* ey;
  double left, top, scale, width, height;
  double px(double x) const { return left + (x - ex->lo) * scale; }
  double py(double y) const { return top + height - (y - ey->lo) * scale; }
};

class Svg {
 public:
  explicit Svg(const Drawing& d) : d_(d), p_(*d.problem), dims_(p_.dimensions) {}

  std::string render() {
    measure();
    layout();
    std::string body;
    for (const View& v : views_) body += view(v);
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
  bool moving(ObjectId o) const {
    return std::any_of(d_.moves.begin(), d_.moves.end(),
                       [&](const Drawing::Move& m) { return m.object == o; });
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

  void measure() {
    extents_.resize(dims_);
    for (std::size_t i = 0; i < p_.names.size(); ++i) {
      const ObjectId o = p_.id(i);
      for (int a = 0; a < dims_ && d_.network; ++a) {
        for (Side s : {Side::start, Side::end}) {
          extents_[a].add(range(o, a, s).lo);
          extents_[a].add(range(o, a, s).hi);
        }
      }
    }
    auto add_box = [&](const Box& b) {
      for (int a = 0; a < dims_; ++a) {
        extents_[a].add(to_double(b.start[a]));
        extents_[a].add(to_double(b.end[a]));
      }
    };
    if (d_.placement) {
      for (const Box& b : d_.placement->boxes) add_box(b);
    }
    for (const auto& m : d_.moves) add_box(m.from), add_box(m.to);
    if (!d_.network) {  // inconsistent: frame what the At constraints observe
      for (const Constraint& c : p_.constraints) {
        if (const auto* at = std::get_if<AtConstraint>(&c.what)) {
          for (int a = 0; a < dims_; ++a) {
            for (const Range* r : {&at->start[a], &at->end[a]})
              extents_[a].add(r->lo), extents_[a].add(r->hi);
          }
        }
      }
    }
    for (Extent& e : extents_) e.finish();
  }

  void layout() {
    std::vector<std::pair<int, int>> pairs;
    if (dims_ == 1) pairs = {{0, -1}};
    if (dims_ == 2) pairs = {{0, 1}};
    if (dims_ == 3) pairs = {{0, 1}, {0, 2}, {1, 2}};
    double left = kMarginLeft, tallest = 0;
    for (auto [ax, ay] : pairs) {
      const Extent& ex = extents_[ax];
      const Extent& ey = ay >= 0 ? extents_[ay] : row_extent_;
      if (ay < 0) {
        row_extent_ = {0, static_cast<double>(p_.names.size())};
      }
      const double span = std::max(ex.hi - ex.lo, ay >= 0 ? ey.hi - ey.lo : 0.0);
      const double scale = kPlot / span;
      View v{ax,
             ay,
             &ex,
             ay >= 0 ? &ey : &row_extent_,
             left,
             kMarginTop,
             scale,
             (ex.hi - ex.lo) * scale,
             ay >= 0 ? (ey.hi - ey.lo) * scale : kRow * static_cast<double>(p_.names.size())};
      if (ay < 0) v.scale = scale;
      views_.push_back(v);
      left += v.width + kMarginLeft + kGap;
      tallest = std::max(tallest, v.height);
    }
    // Wide enough for the title and the legend, at about 7.5 pixels a character.
    std::size_t text = d_.title.size() + 6;
    for (const std::string& line : legend_lines()) text = std::max(text, line.size());
    width_ = std::max({left - kGap, 480.0, kMarginLeft + 7.5 * static_cast<double>(text)});
    key_top_ = kMarginTop + tallest + kMarginBottom;
    legend_top_ = key_top_ + kLine * key_rows(width_) + 8;
    height_ = legend_top_ + kLine * static_cast<double>(legend_lines().size()) + 16;
  }

  // A rectangle in value coordinates [x0,x1] x [y0,y1] of view v.
  std::string rect(const View& v, double x0, double x1, double y0, double y1,
                   const std::string& cls, const std::string& object,
                   const std::string& style) const {
    double X = v.px(x0), W = v.px(x1) - X, Y, H;
    if (v.ay < 0) {
      Y = v.top + y0 * kRow + 4;
      H = (y1 - y0) * kRow - 8;
    } else {
      Y = v.py(y1);
      H = v.py(y0) - Y;
    }
    return "<rect class=\"" + cls + "\" data-object=\"" + escape(object) + "\" x=\"" + num(X) +
           "\" y=\"" + num(Y) + "\" width=\"" + num(std::max(W, 0.5)) + "\" height=\"" +
           num(std::max(H, 0.5)) + "\" " + style + "><title>" + escape(object) +
           "</title></rect>\n";
  }

  // The value-space y range of object i in view v (its row in 1-D).
  std::pair<double, double> yspan(const View& v, std::size_t i, double y0, double y1) const {
    if (v.ay < 0) return {static_cast<double>(i), static_cast<double>(i + 1)};
    return {y0, y1};
  }

  std::string view(const View& v) {
    // The view transform, for readers of the picture: pixel x = left + (x - x0) * scale,
    // pixel y = bottom - (y - y0) * scale.
    std::string s = "<g class=\"view\" data-axes=\"" + std::string(1, axis_name(v.ax)) +
                    (v.ay >= 0 ? std::string(1, axis_name(v.ay)) : std::string()) +
                    "\" data-scale=\"" + exact_num(v.scale) + "\" data-left=\"" +
                    exact_num(v.left) + "\" data-bottom=\"" + exact_num(v.top + v.height) +
                    "\" data-x0=\"" + exact_num(v.ex->lo) + "\" data-y0=\"" + exact_num(v.ey->lo) +
                    "\">\n";
    s += "<rect class=\"frame\" x=\"" + num(v.left) + "\" y=\"" + num(v.top) + "\" width=\"" +
         num(v.width) + "\" height=\"" + num(v.height) + "\" fill=\"none\" stroke=\"#bdbdbd\"/>\n";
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
    std::string fixed, regions, boxes, placements, moves, labels;
    // Labels of objects with the same box are merged ("fork = Fork").
    std::map<std::array<double, 4>, std::string> label_at;
    auto label = [&](double x0, double x1, double y0, double y1, const std::string& name) {
      std::string& l = label_at[{x0, x1, y0, y1}];
      l += (l.empty() ? "" : " = ") + name;
    };
    for (std::size_t i = 0; i < p_.names.size(); ++i) {
      const ObjectId o = p_.id(i);
      const std::string& name = p_.names[i];
      if (exact(o)) {
        const double x0 = at(o, v.ax, Side::start), x1 = at(o, v.ax, Side::end);
        auto [y0, y1] = v.ay >= 0 ? std::pair{at(o, v.ay, Side::start), at(o, v.ay, Side::end)}
                                  : yspan(v, i, 0, 0);
        if (moving(o)) continue;  // drawn with the recovery
        if (background(o)) {
          fixed += rect(v, x0, x1, y0, y1, "object fixed", name,
                        "fill=\"#f0f0f0\" stroke=\"#969696\" stroke-width=\"1.5\"");
        } else {
          boxes +=
              rect(v, x0, x1, y0, y1, involved[i] ? "object exact conflict" : "object exact", name,
                   involved[i] ? "fill=\"#c6dbef\" stroke=\"#b2182b\" stroke-width=\"3\""
                               : "fill=\"#c6dbef\" stroke=\"#08306b\" stroke-width=\"1.5\"");
        }
        if (!background(o)) label(x0, x1, y0, y1, name);
        continue;
      }
      if (!d_.network) continue;
      // Admissible region: lower corner, upper corner, hull.
      const Extent& ex = *v.ex;
      const Range sx = range(o, v.ax, Side::start), exr = range(o, v.ax, Side::end);
      double cy0 = 0, cy1 = 0, ey0 = 0, ey1 = 0;
      if (v.ay >= 0) {
        const Range sy = range(o, v.ay, Side::start), ey = range(o, v.ay, Side::end);
        cy0 = v.ey->clip(sy.lo, false), cy1 = v.ey->clip(sy.hi, true);
        ey0 = v.ey->clip(ey.lo, false), ey1 = v.ey->clip(ey.hi, true);
      } else {
        cy0 = ey0 = static_cast<double>(i), cy1 = ey1 = static_cast<double>(i + 1);
      }
      const double hx0 = ex.clip(sx.lo, false), hx1 = ex.clip(exr.hi, true);
      regions +=
          rect(v, hx0, hx1, std::min(cy0, ey0), std::max(cy1, ey1),
               involved[i] ? "region hull conflict" : "region hull", name,
               "fill=\"none\" stroke=\"#e6550d\" stroke-width=\"1.5\" stroke-dasharray=\"6,3\"");
      regions +=
          rect(v, ex.clip(sx.lo, false), ex.clip(sx.hi, true), cy0, cy1, "region lower", name,
               "fill=\"url(#hatch)\" fill-opacity=\"0.8\" stroke=\"#e6550d\" stroke-width=\"0.8\"");
      regions +=
          rect(v, ex.clip(exr.lo, false), ex.clip(exr.hi, true), ey0, ey1, "region upper", name,
               "fill=\"#fdae6b\" fill-opacity=\"0.55\" stroke=\"#a63603\" stroke-width=\"0.8\" "
               "stroke-dasharray=\"2,2\"");
      if (moving(o)) continue;  // its new place is drawn with the recovery
      if (d_.placement) {
        const Box& b = d_.placement->boxes[i];
        const double x0 = to_double(b.start[v.ax]), x1 = to_double(b.end[v.ax]);
        auto [y0, y1] = v.ay >= 0 ? std::pair{to_double(b.start[v.ay]), to_double(b.end[v.ay])}
                                  : yspan(v, i, 0, 0);
        placements += rect(v, x0, x1, y0, y1, "placement", name,
                           "fill=\"#a1d99b\" stroke=\"#00441b\" stroke-width=\"2\"");
        label(x0, x1, y0, y1, name);
      } else {
        label(hx0, hx1, std::min(cy0, ey0), std::max(cy1, ey1), name);
      }
    }
    for (const Drawing::Move& m : d_.moves) {
      const std::size_t i = m.object.index();
      const std::string& name = p_.names[i];
      auto y = [&](const Box& b) {
        return v.ay >= 0 ? std::pair{to_double(b.start[v.ay]), to_double(b.end[v.ay])}
                         : yspan(v, i, 0, 0);
      };
      const auto [fy0, fy1] = y(m.from);
      const auto [ty0, ty1] = y(m.to);
      const double fx0 = to_double(m.from.start[v.ax]), fx1 = to_double(m.from.end[v.ax]);
      const double tx0 = to_double(m.to.start[v.ax]), tx1 = to_double(m.to.end[v.ax]);
      moves += rect(v, fx0, fx1, fy0, fy1, "culprit from", name,
                    "fill=\"none\" stroke=\"#b2182b\" stroke-width=\"2\" stroke-dasharray=\"5,3\"");
      moves += rect(v, tx0, tx1, ty0, ty1, "culprit to", name,
                    "fill=\"#f4a582\" stroke=\"#b2182b\" stroke-width=\"2.5\"");
      const double ax0 = v.px((fx0 + fx1) / 2), ax1 = v.px((tx0 + tx1) / 2);
      const double ay0 =
          v.ay >= 0 ? v.py((fy0 + fy1) / 2) : v.top + (static_cast<double>(i) + 0.5) * kRow;
      const double ay1 = v.ay >= 0 ? v.py((ty0 + ty1) / 2) : ay0;
      moves += "<line class=\"move\" data-object=\"" + escape(name) + "\" x1=\"" + num(ax0) +
               "\" y1=\"" + num(ay0) + "\" x2=\"" + num(ax1) + "\" y2=\"" + num(ay1) +
               "\" stroke=\"#b2182b\" stroke-width=\"2\" marker-end=\"url(#arrow)\"/>\n";
      label(tx0, tx1, ty0, ty1, name + " (moved)");
    }
    // Labels go inside a box tall enough, else above it; one that would cover an
    // earlier label moves up a line until it is clear.
    std::vector<std::array<double, 4>> taken;  // x0, x1, y0, y1 in pixels
    for (const auto& [box, text] : label_at) {
      const double cx = v.px((box[0] + box[1]) / 2);
      double cy = v.ay >= 0 ? v.py(box[3]) - 5 : v.top + box[2] * kRow + kRow / 2 + 4;
      if (v.ay >= 0 && v.py(box[2]) - v.py(box[3]) > 30) cy = (v.py(box[2]) + v.py(box[3])) / 2 + 4;
      const double half = 3.4 * static_cast<double>(text.size()) + 3;
      auto clash = [&](double y) {
        return std::any_of(taken.begin(), taken.end(), [&](const std::array<double, 4>& t) {
          return cx - half < t[1] && cx + half > t[0] && y - 12 < t[3] && y + 2 > t[2];
        });
      };
      for (int tries = 0; tries < 8 && clash(cy); ++tries) cy -= 14;
      taken.push_back({cx - half, cx + half, cy - 12, cy + 2});
      labels += "<text class=\"label\" x=\"" + num(cx) + "\" y=\"" + num(cy) +
                "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#111\" stroke=\"white\" "
                "stroke-width=\"3\" paint-order=\"stroke\">" +
                escape(text) + "</text>\n";
    }
    s += fixed + boxes + regions + placements + moves + labels + axes(v) + "</g>\n";
    return s;
  }

  std::string axes(const View& v) const {
    std::string s;
    auto ticks = [&](const Extent& e, bool across) {
      const double step = tick_step(e.hi - e.lo, 8);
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
    s += "<text class=\"axis-name\" x=\"" + num(v.left + v.width / 2) + "\" y=\"" +
         num(v.top + v.height + 38) + "\" font-size=\"13\" text-anchor=\"middle\">" +
         std::string(1, axis_name(v.ax)) + "</text>\n";
    if (v.ay >= 0) {
      ticks(*v.ey, false);
      s += "<text class=\"axis-name\" x=\"" + num(v.left - 44) + "\" y=\"" +
           num(v.top + v.height / 2) + "\" font-size=\"13\" text-anchor=\"middle\">" +
           std::string(1, axis_name(v.ay)) + "</text>\n";
    } else {
      for (std::size_t i = 0; i < p_.names.size(); ++i) {
        s += "<text class=\"row-label\" x=\"" + num(v.left - 8) + "\" y=\"" +
             num(v.top + (static_cast<double>(i) + 0.5) * kRow + 4) +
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

  // The key: one swatch per kind of shape in the picture, wrapped to the width.
  struct KeyEntry {
    const char* style;
    std::string_view text;
  };
  std::vector<KeyEntry> key_entries() const {
    const bool regions = d_.network != nullptr;
    std::vector<KeyEntry> out{
        {"fill=\"#c6dbef\" stroke=\"#08306b\" stroke-width=\"1.5\"", "exactly known"}};
    if (regions) {
      out.push_back(
          {"fill=\"url(#hatch)\" stroke=\"#e6550d\" stroke-width=\"0.8\"", "lower corner may go"});
      out.push_back(
          {"fill=\"#fdae6b\" fill-opacity=\"0.55\" stroke=\"#a63603\" stroke-dasharray=\"2,2\"",
           "upper corner may go"});
      out.push_back(
          {"fill=\"none\" stroke=\"#e6550d\" stroke-width=\"1.5\" stroke-dasharray=\"6,3\"",
           "admissible hull"});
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
           std::string(e.text) + "</text>";
      x += key_width(e);
    }
    return s + "</g>\n";
  }

  std::string legend() const {
    std::string s = "<g class=\"legend\">\n";
    s += key(key_top_);
    double y = legend_top_;
    for (const std::string& line : legend_lines()) {
      s += "<text class=\"legend-line\" x=\"" + num(kMarginLeft) + "\" y=\"" + num(y) +
           "\" font-size=\"13\" xml:space=\"preserve\">" + escape(line) + "</text>\n";
      y += kLine;
    }
    return s + "</g>\n";
  }

  const Drawing& d_;
  const Problem& p_;
  int dims_;
  std::vector<Extent> extents_;
  Extent row_extent_;
  std::vector<View> views_;
  double width_ = 0, height_ = 0, key_top_ = 0, legend_top_ = 0;
};

}  // namespace

std::string render_svg(const Drawing& d) {
  if (!d.problem) throw Error("render_svg needs a problem");
  return Svg(d).render();
}

}  // namespace araplus
