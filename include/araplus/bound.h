// SPDX-License-Identifier: MIT
// Exact coordinates and difference bounds: `x_j - x_i <= c` or `x_j - x_i < c`,
// with an absorbing infinity, and ranges of reals with open or closed ends.
#pragma once

#include <compare>
#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "araplus/error.h"

namespace araplus {

/// A coordinate or a length in the user's unit, exact: held as an integer count
/// of millionths.
///
/// Why fixed point and not `double`: every input is a decimal, and decimal sums are
/// not exact in binary floating point (0.1 + 0.2 != 0.3), so a network that is
/// consistent only just (gaps summing to zero) would be declared inconsistent, or
/// the other way round, depending on the order of the additions. With integers,
/// sums are exact and consistency does not depend on the unit or on the order.
/// Six decimal places cover micrometres in metres; values are limited to
/// `kMaxMagnitude` (1e9 units) so that no sum the solver forms can overflow.
///
/// Every constructor takes user units, and none is implicit: `Fixed(5)` is five
/// units, `Fixed(2.5)` two and a half, `Fixed("0.1")` exactly one tenth, and
/// `Fixed::ratio(1, 4)` a quarter. The count of millionths is reached only by
/// name (`from_millionths`, `millionths`), so a plain number can never be taken
/// for millionths by accident. Streams and `to_string` print the decimal.
class Fixed {
 public:
  /// Zero.
  constexpr Fixed() = default;
  /// `units` whole units. Throws RangeError beyond `kMaxMagnitude`.
  template <std::integral T>
  requires(!std::same_as<T, bool>) constexpr explicit Fixed(T units)
      : millionths_(checked_units(units)) {}
  /// The nearest millionth to `units` (a double rarely holds a decimal exactly).
  /// Throws RangeError for NaN, infinities and values beyond `kMaxMagnitude`.
  explicit Fixed(double units);
  /// Parses a decimal (`-2`, `0.25`, `1e-3`) exactly. Throws RangeError when it is
  /// not a number, has more than six decimal places or is beyond `kMaxMagnitude`.
  explicit Fixed(std::string_view decimal);
  explicit Fixed(const char* decimal) : Fixed(std::string_view(decimal)) {}
  explicit Fixed(bool) = delete;  // a truth value is no coordinate
  /// `numerator / denominator` units, exactly. Throws RangeError when the value is
  /// not a whole number of millionths (1/3), is out of range, or `denominator` is 0.
  static Fixed ratio(std::int64_t numerator, std::int64_t denominator);

  /// The value with this count of millionths, unchecked: for code that works in
  /// the internal resolution on purpose.
  static constexpr Fixed from_millionths(std::int64_t m) {
    Fixed f;
    f.millionths_ = m;
    return f;
  }
  constexpr std::int64_t millionths() const { return millionths_; }
  /// The value in units, rounded to the nearest double.
  constexpr double to_double() const { return static_cast<double>(millionths_) / 1e6; }
  /// The value as a reduced fraction of units: `{5, 2}` for 2.5.
  struct Fraction {
    std::int64_t numerator;
    std::int64_t denominator;
  };
  Fraction fraction() const;
  /// The shortest decimal that reads back as this value: `47`, `12.5`, `-0.000001`.
  std::string to_string() const;

  friend constexpr Fixed operator+(Fixed x, Fixed y) {
    return from_millionths(x.millionths_ + y.millionths_);
  }
  friend constexpr Fixed operator-(Fixed x, Fixed y) {
    return from_millionths(x.millionths_ - y.millionths_);
  }
  friend constexpr Fixed operator-(Fixed x) { return from_millionths(-x.millionths_); }
  friend constexpr Fixed abs(Fixed x) { return x.millionths_ < 0 ? -x : x; }
  /// Scaling by a count (`3 * width`), exact.
  friend constexpr Fixed operator*(std::int64_t k, Fixed x) {
    return from_millionths(k * x.millionths_);
  }
  friend constexpr Fixed operator*(Fixed x, std::int64_t k) {
    return from_millionths(k * x.millionths_);
  }
  constexpr Fixed& operator+=(Fixed y) { return *this = *this + y; }
  constexpr Fixed& operator-=(Fixed y) { return *this = *this - y; }
  friend constexpr auto operator<=>(Fixed, Fixed) = default;
  friend constexpr bool operator==(Fixed, Fixed) = default;
  friend std::ostream& operator<<(std::ostream& out, Fixed f);

 private:
  template <class T>
  static constexpr std::int64_t checked_units(T units) {
    constexpr std::int64_t kMax = 1'000'000'000;
    if (std::cmp_greater(units, kMax) || std::cmp_less(units, -kMax)) {
      throw RangeError("coordinate out of range: at most 1e9 in magnitude");
    }
    return static_cast<std::int64_t>(units) * 1'000'000;
  }
  std::int64_t millionths_ = 0;
};

/// Millionths per unit, and the decimals a value can have.
inline constexpr std::int64_t kScale = 1'000'000;
inline constexpr int kDecimals = 6;
inline constexpr Fixed kMaxMagnitude = Fixed::from_millionths(1'000'000'000 * kScale);

/// `Fixed(value)`: the nearest millionth. Throws RangeError like it.
inline Fixed fixed_from_double(double value) { return Fixed(value); }
/// `Fixed(units)`: whole units.
constexpr Fixed fixed_from_int(std::int64_t units) { return Fixed(units); }
constexpr double to_double(Fixed f) { return f.to_double(); }

/// `f.to_string()`.
std::string format_fixed(Fixed f);

/// Parses a decimal (`-2`, `0.25`, `1e-3`) exactly. Returns nothing and sets
/// `why` when the text is not a number, has more than six decimal places, or is
/// beyond `kMaxMagnitude`.
std::optional<Fixed> parse_fixed(std::string_view text, std::string* why = nullptr);

namespace literals {
/// `2.5_u`, `5_u`, `1e-3_u`: a Fixed from a literal, read exactly from its decimal
/// text at compile time (a literal with more than six decimals does not compile).
consteval Fixed operator""_u(const char* text) {
  std::int64_t digits = 0;
  int decimals = -1;  // -1: no point yet
  std::int64_t exponent = 0;
  bool exp_negative = false;
  bool in_exponent = false;
  for (const char* c = text; *c; ++c) {
    if (*c == '\'') continue;
    if (in_exponent) {
      if (*c == '-' || *c == '+') {
        exp_negative = *c == '-';
      } else if (*c >= '0' && *c <= '9') {
        exponent = exponent * 10 + (*c - '0');
      } else {
        throw "not a decimal literal";
      }
    } else if (*c == '.') {
      decimals = 0;
    } else if (*c == 'e' || *c == 'E') {
      in_exponent = true;
    } else if (*c >= '0' && *c <= '9') {
      digits = digits * 10 + (*c - '0');
      if (digits > 1'000'000'000'000'000) throw "literal out of range";
      if (decimals >= 0) ++decimals;
    } else {
      throw "not a decimal literal";
    }
  }
  std::int64_t shift = 6 - (decimals < 0 ? 0 : decimals) + (exp_negative ? -exponent : exponent);
  for (; shift < 0; ++shift) {
    if (digits % 10 != 0) throw "more than six decimals";
    digits /= 10;
  }
  for (; shift > 0; --shift) {
    digits *= 10;
    if (digits > 1'000'000'000'000'000) throw "literal out of range";
  }
  return Fixed::from_millionths(digits);
}
}  // namespace literals

/// An upper bound on a difference: `x <= c` (weak) or `x < c` (strict), or no bound.
///
/// Encoded in one word as `2c + weak`, so that integer order is bound order
/// (`(c, <)` is tighter than `(c, <=)`) and addition is one integer addition.
/// Infinity is the largest word and absorbs addition.
class Bound {
 public:
  /// No bound (`x < +inf`).
  constexpr Bound() = default;

  static constexpr Bound infinity() { return Bound(); }
  static constexpr Bound le(Fixed c) { return from_raw(2 * c.millionths() + 1); }
  static constexpr Bound lt(Fixed c) { return from_raw(2 * c.millionths()); }
  static constexpr Bound of(Fixed c, bool strict) { return strict ? lt(c) : le(c); }
  /// `x <= 0`: the diagonal of a consistent distance matrix.
  static constexpr Bound zero() { return le(Fixed()); }
  static constexpr Bound from_raw(std::int64_t raw) {
    Bound b;
    b.raw_ = raw;
    return b;
  }

  constexpr bool is_infinite() const { return raw_ == kInfinityRaw; }
  constexpr bool is_finite() const { return raw_ != kInfinityRaw; }
  /// Precondition: finite.
  constexpr Fixed value() const { return Fixed::from_millionths(raw_ >> 1); }
  /// True for `<`; infinity is strict.
  constexpr bool strict() const { return is_infinite() || (raw_ & 1) == 0; }
  constexpr std::int64_t raw() const { return raw_; }

  /// The bound on a sum of two differences: strict when either is. Throws
  /// RangeError instead of wrapping when the finite sum does not fit.
  friend constexpr Bound operator+(Bound x, Bound y) {
    if (x.is_infinite() || y.is_infinite()) return infinity();
    std::int64_t sum = 0;
    if (__builtin_add_overflow(x.raw_, y.raw_, &sum) ||
        __builtin_sub_overflow(sum, (x.raw_ | y.raw_) & 1, &sum) || sum == kInfinityRaw) {
      throw RangeError("a sum of bounds exceeds the exact range");
    }
    return from_raw(sum);
  }

  friend constexpr auto operator<=>(Bound, Bound) = default;
  friend constexpr bool operator==(Bound, Bound) = default;

  /// `< 5`, `<= -2.5`, `< inf`.
  std::string to_string() const;

 private:
  static constexpr std::int64_t kInfinityRaw = std::numeric_limits<std::int64_t>::max();
  std::int64_t raw_ = kInfinityRaw;
};

/// One end of a Range: a value that is included (closed) or not (open), or an
/// infinity, which is always open.
struct Limit {
  Fixed value;
  bool open = true;
  bool infinite = true;

  static constexpr Limit closed(Fixed v) { return {v, false, false}; }
  static constexpr Limit opened(Fixed v) { return {v, true, false}; }
  static constexpr Limit unbounded() { return {}; }
  friend constexpr bool operator==(const Limit&, const Limit&) = default;
};

/// A set of reals `{x : lo (<|<=) x (<|<=) hi}`; the form of every metric bound of
/// the format (`[5,20]`, `(0,inf)`) and of every admissible coordinate range.
struct Range {
  Limit lo;
  Limit hi;

  static constexpr Range all() { return {}; }
  static constexpr Range closed(Fixed l, Fixed h) { return {Limit::closed(l), Limit::closed(h)}; }
  static constexpr Range point(Fixed v) { return closed(v, v); }
  /// `(0, inf)`: the default of every bound slot, a strictly positive gap.
  static constexpr Range positive() { return {Limit::opened(Fixed()), Limit::unbounded()}; }

  /// The bound `hi` puts on `x`, and the bound `lo` puts on `-x`.
  Bound upper_bound() const {
    return hi.infinite ? Bound::infinity() : Bound::of(hi.value, hi.open);
  }
  Bound lower_bound() const {
    return lo.infinite ? Bound::infinity() : Bound::of(-lo.value, lo.open);
  }
  /// The range `{x : -x <= lower, x <= upper}`.
  static Range from_bounds(Bound lower, Bound upper);

  bool empty() const;
  bool contains(Fixed x) const;
  /// `[5,20]`, `(0,inf)`, `[3,3]`.
  std::string to_string() const;
  friend constexpr bool operator==(const Range&, const Range&) = default;
};

}  // namespace araplus
