// SPDX-License-Identifier: MIT
#include "values.h"

#include <fmt/format.h>

#include <cmath>

#include "araplus/error.h"
#include "araplus/explain.h"

namespace ara {

using namespace araplus;

namespace {

// Exact decimals travel as binary values of this subtype: nlohmann writes a
// double through its shortest binary form (1e-06, 12.499999999 for some sums),
// so the decimal text is kept as it is and `dump` writes it as a number.
constexpr std::uint64_t kDecimal = 0xDEC;

void write(std::string& out, const Json& j) {
  switch (j.type()) {
    case Json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [k, v] : j.items()) {
        if (!first) out += ", ";
        first = false;
        out += Json(k).dump(-1, ' ', false, Json::error_handler_t::replace);
        out += ": ";
        write(out, v);
      }
      out += '}';
      break;
    }
    case Json::value_t::array: {
      out += '[';
      bool first = true;
      for (const Json& v : j) {
        if (!first) out += ", ";
        first = false;
        write(out, v);
      }
      out += ']';
      break;
    }
    case Json::value_t::binary:
      if (j.get_binary().subtype() != kDecimal) throw Error("internal: binary JSON value");
      out.append(j.get_binary().begin(), j.get_binary().end());
      break;
    case Json::value_t::number_float:
      // The shortest form that reads back as the same double; JSON has no NaN.
      out += std::isfinite(j.get<double>()) ? fmt::format("{}", j.get<double>()) : "null";
      break;
    default:
      out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

}  // namespace

std::string text(Fixed f) { return format_fixed(f); }
std::string text(const Range& r) { return r.to_string(); }

Json number(Fixed f) {
  const std::string s = format_fixed(f);
  return Json::binary(Json::binary_t::container_type(s.begin(), s.end()), kDecimal);
}

Json range(const Range& r) {
  return Json::array({r.lo.infinite ? Json(nullptr) : number(r.lo.value),
                      r.hi.infinite ? Json(nullptr) : number(r.hi.value)});
}

Json open(const Range& r) { return Json::array({r.lo.open, r.hi.open}); }

std::optional<std::string> only_value(const Range& r) {
  if (r.lo.infinite || r.hi.infinite || !(r.lo == r.hi)) return std::nullopt;
  return text(r.lo.value);
}

Range exactly(Fixed f) { return Range::point(f); }

std::optional<std::string> grid_text(Fixed grid) {
  if (grid > Fixed()) return text(grid);
  return std::nullopt;
}

Fixed nonnegative_option(std::string_view option, const std::string& value) {
  std::string why;
  const auto f = parse_fixed(value, &why);
  if (!f) throw Error(fmt::format("invalid {} {}: {}", option, value, why));
  if (*f < Fixed()) {
    throw Error(fmt::format("invalid {} {}: {} must not be negative", option, value,
                            option == "--grid" ? "the grid" : "it"));
  }
  return *f;
}

std::optional<std::size_t> whole_number(const std::string& value) {
  const auto v = parse_fixed(value);
  if (!v || v->millionths() % kScale != 0 || *v < Fixed()) return std::nullopt;
  return static_cast<std::size_t>(v->millionths() / kScale);
}

std::size_t whole_option(std::string_view option, const std::string& value) {
  const auto n = whole_number(value);
  if (!n) throw Error(fmt::format("invalid {} {}: expected a whole number", option, value));
  return *n;
}

std::string point_key(int axis, Side side) {
  return fmt::format("{}{}", axis_name(axis), side == Side::start ? '-' : '+');
}

Json box(const Box& b, int dims) {
  Json j = Json::object();
  for (int a = 0; a < dims; ++a) {
    j[point_key(a, Side::start)] = number(b.start[a]);
    j[point_key(a, Side::end)] = number(b.end[a]);
  }
  return j;
}

Json region(const Region& r, int dims) {
  Json j = Json::object();
  for (int a = 0; a < dims; ++a) {
    j[point_key(a, Side::start)] = range(r.lower[a]);
    j[point_key(a, Side::end)] = range(r.upper[a]);
  }
  return j;
}

Json region_open(const Region& r, int dims) {
  Json j = Json::object();
  for (int a = 0; a < dims; ++a) {
    j[point_key(a, Side::start)] = open(r.lower[a]);
    j[point_key(a, Side::end)] = open(r.upper[a]);
  }
  return j;
}

std::string box_text(const Box& b, int dims) {
  std::string s;
  for (int a = 0; a < dims; ++a) {
    s += fmt::format("{}{} [{},{}]", a ? ", " : "", axis_name(a), text(b.start[a]), text(b.end[a]));
  }
  return s;
}

std::string dump(const Json& j) {
  std::string out;
  write(out, j);
  return out;
}

void append(Json& object, std::string key, Json value) {
  if (!object.is_object()) object = Json::object();
  auto& keys = object.get_ref<Json::object_t&>();
  static_cast<std::vector<Json::object_t::value_type>&>(keys).emplace_back(std::move(key),
                                                                           std::move(value));
}

}  // namespace ara
