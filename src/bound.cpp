// SPDX-License-Identifier: MIT
#include "araplus/bound.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <ostream>

namespace araplus {

Fixed::Fixed(double units) {
  if (!std::isfinite(units) || std::fabs(units) > kMaxMagnitude.to_double()) {
    throw RangeError("coordinate out of range: at most 1e9 in magnitude");
  }
  millionths_ = std::llround(units * static_cast<double>(kScale));
}

Fixed::Fixed(std::string_view decimal) {
  std::string why;
  const std::optional<Fixed> f = parse_fixed(decimal, &why);
  if (!f) throw RangeError(why);
  *this = *f;
}

Fixed Fixed::ratio(std::int64_t numerator, std::int64_t denominator) {
  if (denominator == 0) throw RangeError("a ratio with denominator 0");
  __extension__ using Wide = __int128;
  const Wide scaled = static_cast<Wide>(numerator) * kScale;
  if (scaled % denominator != 0) {
    throw RangeError(std::to_string(numerator) + "/" + std::to_string(denominator) +
                     " is not a whole number of millionths, the resolution of coordinates");
  }
  const Wide m = scaled / denominator;
  if (m > kMaxMagnitude.millionths() || m < -kMaxMagnitude.millionths()) {
    throw RangeError("coordinate out of range: at most 1e9 in magnitude");
  }
  return from_millionths(static_cast<std::int64_t>(m));
}

Fixed::Fraction Fixed::fraction() const {
  const std::int64_t g = std::gcd(millionths_, kScale);
  return {millionths_ / g, kScale / g};
}

std::string Fixed::to_string() const { return format_fixed(*this); }

std::ostream& operator<<(std::ostream& out, Fixed f) { return out << format_fixed(f); }

std::string format_fixed(Fixed value) {
  const std::int64_t f = value.millionths();
  const bool negative = f < 0;
  // kMaxMagnitude keeps |f| far from the int64 edge, but format any value safely.
  const unsigned long long mag =
      negative ? 0ull - static_cast<unsigned long long>(f) : static_cast<unsigned long long>(f);
  std::string s = std::to_string(mag / kScale);
  unsigned long long frac = mag % kScale;
  if (frac != 0) {
    std::string digits = std::to_string(frac);
    digits.insert(0, kDecimals - digits.size(), '0');
    while (digits.back() == '0') digits.pop_back();
    s += '.';
    s += digits;
  }
  if (negative) s.insert(s.begin(), '-');
  return s;
}

std::optional<Fixed> parse_fixed(std::string_view text, std::string* why) {
  // The messages are built only on failure: a scene's numbers parse without
  // allocating.
  const auto fail = [&](auto message) -> std::optional<Fixed> {
    if (why) *why = message();
    return std::nullopt;
  };
  const auto not_a_number = [&] { return "expected a number, found '" + std::string(text) + "'"; };
  const auto is_digit = [&](std::size_t k) {
    return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]));
  };
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  const std::size_t int_begin = i;
  while (is_digit(i)) ++i;
  std::string_view integer = text.substr(int_begin, i - int_begin), fraction;
  if (i < text.size() && text[i] == '.') {
    const std::size_t begin = ++i;
    while (is_digit(i)) ++i;
    fraction = text.substr(begin, i - begin);
  }
  if (integer.empty() && fraction.empty()) return fail(not_a_number);
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) exp_negative = text[i++] == '-';
    if (!is_digit(i)) return fail(not_a_number);
    for (; is_digit(i); ++i) {
      if (exponent < 100000) exponent = exponent * 10 + (text[i] - '0');
    }
    if (exp_negative) exponent = -exponent;
  }
  if (i != text.size()) return fail(not_a_number);

  // value = digits * 10^(exponent - fraction digits), the digits those of
  // `integer` then `fraction`; in units: * 10^kDecimals.
  long shift = exponent - static_cast<long>(fraction.size()) + kDecimals;
  while (!integer.empty() && integer.front() == '0') integer.remove_prefix(1);
  if (integer.empty()) {
    while (!fraction.empty() && fraction.front() == '0') fraction.remove_prefix(1);
  }
  if (integer.empty() && fraction.empty()) return Fixed();
  while (shift < 0) {  // trailing zeros, while they are below the resolution
    std::string_view& last = fraction.empty() ? integer : fraction;
    if (last.back() != '0') break;
    last.remove_suffix(1);
    ++shift;
  }
  if (shift < 0) {
    return fail([&] {
      return std::string(text) + " has more than " + std::to_string(kDecimals) +
             " decimal places, the resolution of coordinates";
    });
  }
  const auto out_of_range = [&] {
    return std::string(text) + " is out of range: numbers are at most 1e9 in magnitude";
  };
  if (static_cast<long>(integer.size() + fraction.size()) + shift > 16) return fail(out_of_range);
  unsigned long long units = 0;  // at most 16 digits: no overflow
  for (const std::string_view part : {integer, fraction}) {
    for (const char c : part) units = units * 10 + static_cast<unsigned>(c - '0');
  }
  for (long k = 0; k < shift; ++k) units *= 10;
  if (units > static_cast<unsigned long long>(kMaxMagnitude.millionths()))
    return fail(out_of_range);
  const Fixed v = Fixed::from_millionths(static_cast<std::int64_t>(units));
  return negative ? -v : v;
}

std::string Bound::to_string() const {
  if (is_infinite()) return "< inf";
  std::string s = strict() ? "< " : "<= ";
  s += format_fixed(value());
  return s;
}

Range Range::from_bounds(Bound lower, Bound upper) {
  Range r;
  if (lower.is_finite()) r.lo = {-lower.value(), lower.strict(), false};
  if (upper.is_finite()) r.hi = {upper.value(), upper.strict(), false};
  return r;
}

bool Range::empty() const {
  if (lo.infinite || hi.infinite) return false;
  if (lo.value != hi.value) return lo.value > hi.value;
  return lo.open || hi.open;
}

bool Range::contains(Fixed x) const {
  const bool above = lo.infinite || (lo.open ? x > lo.value : x >= lo.value);
  const bool below = hi.infinite || (hi.open ? x < hi.value : x <= hi.value);
  return above && below;
}

std::string Range::to_string() const {
  std::string s;
  if (lo.infinite) {
    s = "(-inf";
  } else {
    s.push_back(lo.open ? '(' : '[');
    s += format_fixed(lo.value);
  }
  s += ',';
  if (hi.infinite) {
    s += "inf)";
  } else {
    s += format_fixed(hi.value);
    s += hi.open ? ')' : ']';
  }
  return s;
}

}  // namespace araplus
