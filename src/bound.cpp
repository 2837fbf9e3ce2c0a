// SPDX-License-Identifier: MIT
#include "araplus/bound.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace araplus {

Fixed fixed_from_double(double value) {
  if (!std::isfinite(value) || std::fabs(value) > to_double(kMaxMagnitude)) {
    throw RangeError("coordinate out of range: at most 1e9 in magnitude");
  }
  const double scaled = value * static_cast<double>(kScale);
  return static_cast<Fixed>(std::llround(scaled));
}

std::string format_fixed(Fixed f) {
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
  if (first == std::string::npos) return Fixed{0};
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
  if (units > static_cast<unsigned long long>(kMaxMagnitude)) return fail(out_of_range);
  const Fixed v = static_cast<Fixed>(units);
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
