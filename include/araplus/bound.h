// SPDX-License-Identifier: MIT
// Exact coordinates and difference bounds: `x_j - x_i <= c` or `x_j - x_i < c`,
// with an absorbing infinity, and ranges of reals with open or closed ends.
#pragma once

#include <compare>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "araplus/error.h"

namespace araplus {

/// A coordinate or a length, as an integer count of millionths of the user's unit.
///
/// Why fixed point and not `double`: every input is a decimal, and decimal sums are
/// not exact in binary floating point (0.1 + 0.2 != 0.3), so a network that is
/// consistent only just (gaps summing to zero) would be declared inconsistent, or
/// the other way round, depending on the order of the additions. With integers,
/// sums are exact and consistency does not depend on the unit or on the order.
/// Six decimal places cover micrometres in metres; inputs are limited to
/// `kMaxMagnitude` (1e9 units) so that no sum the solver forms can overflow (see Stn).
using Fixed = std::int64_t;

inline constexpr Fixed kScale = 1'000'000;
inline constexpr int kDecimals = 6;
inline constexpr Fixed kMaxMagnitude = 1'000'000'000 * kScale;

/// `value` units as a Fixed, rounded to the nearest millionth (a double rarely
/// holds a decimal exactly). Throws RangeError for NaN, infinities and values
/// beyond `kMaxMagnitude`.
Fixed fixed_from_double(double value);
constexpr Fixed fixed_from_int(std::int64_t units) { return units * kScale; }
constexpr double to_double(Fixed f) { return static_cast<double>(f) / kScale; }

/// The shortest decimal that reads back as `f`: `47`, `12.5`, `-0.000001`.
std::string format_fixed(Fixed f);

/// Parses a decimal (`-2`, `0.25`, `1e-3`) exactly. Returns nothing and sets
/// `why` when the text is not a number, has more than six decimal places, or is
/// beyond `kMaxMagnitude`.
std::optional<Fixed> parse_fixed(std::string_view text, std::string* why = nullptr);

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
  static constexpr Bound le(Fixed c) { return from_raw(2 * c + 1); }
  static constexpr Bound lt(Fixed c) { return from_raw(2 * c); }
  static constexpr Bound of(Fixed c, bool strict) { return strict ? lt(c) : le(c); }
  /// `x <= 0`: the diagonal of a consistent distance matrix.
  static constexpr Bound zero() { return le(0); }
  static constexpr Bound from_raw(std::int64_t raw) {
    Bound b;
    b.raw_ = raw;
    return b;
  }

  constexpr bool is_infinite() const { return raw_ == kInfinityRaw; }
  constexpr bool is_finite() const { return raw_ != kInfinityRaw; }
  /// Precondition: finite.
  constexpr Fixed value() const { return raw_ >> 1; }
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
  Fixed value = 0;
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
  static constexpr Range positive() { return {Limit::opened(0), Limit::unbounded()}; }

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
