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
  auto fail = [&](std::string message) -> std::optional<Fixed> {
    if (why) *why = std::move(message);
    return std::nullopt;
  };
  const std::string shown(text);
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  std::string digits;  // the significant digits, integer part then fraction
  int fraction_digits = 0;
  bool any_digit = false;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
    digits += text[i++];
    any_digit = true;
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      digits += text[i++];
      ++fraction_digits;
      any_digit = true;
    }
  }
  if (!any_digit) return fail("expected a number, found '" + shown + "'");
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) exp_negative = text[i++] == '-';
    bool any_exp = false;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (exponent < 100000) exponent = exponent * 10 + (text[i] - '0');
      ++i;
      any_exp = true;
    }
    if (!any_exp) return fail("expected a number, found '" + shown + "'");
    if (exp_negative) exponent = -exponent;
  }
  if (i != text.size()) return fail("expected a number, found '" + shown + "'");

  // value = digits * 10^(exponent - fraction_digits); in units: * 10^kDecimals.
  std::size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return Fixed();
  digits.erase(0, first);
  long shift = exponent - fraction_digits + kDecimals;
  while (shift < 0 && !digits.empty() && digits.back() == '0') {
    digits.pop_back();
    ++shift;
  }
  if (shift < 0) {
    return fail(shown + " has more than " + std::to_string(kDecimals) +
                " decimal places, the resolution of coordinates");
  }
  const std::string out_of_range = shown + " is out of range: numbers are at most 1e9 in magnitude";
  if (static_cast<long>(digits.size()) + shift > 16) return fail(out_of_range);
  unsigned long long units = std::stoull(digits);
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
