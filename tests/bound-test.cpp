// SPDX-License-Identifier: MIT
// Tests of exact numbers and bounds: the order and sums of bounds against an
// independent (value, strict) model, overflow, decimal parsing and formatting,
// and ranges.
#include "araplus/bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "expect-throw.h"
#include "units.h"

namespace araplus {
namespace {

using test::M;
constexpr Fixed kUnit = test::U(1);

// The model: a bound as a plain pair, compared and added by the definition.
struct Model {
  bool infinite;
  Fixed value;
  bool strict;
};
bool model_less(const Model& x, const Model& y) {
  if (x.infinite || y.infinite) return !x.infinite && y.infinite;
  if (x.value != y.value) return x.value < y.value;
  return x.strict && !y.strict;
}
Model model_sum(const Model& x, const Model& y) {
  if (x.infinite || y.infinite) return {true, Fixed(), true};
  return {false, x.value + y.value, x.strict || y.strict};
}
Bound to_bound(const Model& m) {
  return m.infinite ? Bound::infinity() : Bound::of(m.value, m.strict);
}

TEST(Bound, Encoding) {
  EXPECT_EQ(Bound::le(M(3)).raw(), 7);
  EXPECT_EQ(Bound::lt(M(3)).raw(), 6);
  EXPECT_EQ(Bound::le(M(-3)).raw(), -5);
  EXPECT_EQ(Bound::zero(), Bound::le(M(0)));
  EXPECT_EQ(Bound(), Bound::infinity());
  EXPECT_TRUE(Bound::infinity().is_infinite());
  EXPECT_TRUE(Bound::infinity().strict());
  for (Fixed v : {M(-7), M(0), M(5), kMaxMagnitude, -kMaxMagnitude}) {
    EXPECT_EQ(Bound::le(v).value(), v);
    EXPECT_EQ(Bound::lt(v).value(), v);
    EXPECT_FALSE(Bound::le(v).strict());
    EXPECT_TRUE(Bound::lt(v).strict());
    EXPECT_TRUE(Bound::le(v).is_finite());
    EXPECT_EQ(Bound::of(v, true), Bound::lt(v));
    EXPECT_EQ(Bound::of(v, false), Bound::le(v));
    EXPECT_EQ(Bound::from_raw(Bound::le(v).raw()), Bound::le(v));
  }
}

TEST(Bound, Order) {
  EXPECT_LT(Bound::lt(M(5)), Bound::le(M(5)));
  EXPECT_LT(Bound::le(M(5)), Bound::lt(M(6)));
  EXPECT_LT(Bound::le(M(4)), Bound::lt(M(5)));
  EXPECT_LT(Bound::lt(M(-1)), Bound::lt(M(0)));
  EXPECT_LT(Bound::le(M(0)), Bound::infinity());
  EXPECT_LT(Bound::le(M(std::int64_t{1} << 61)), Bound::infinity());
  EXPECT_FALSE(Bound::infinity() < Bound::infinity());
  EXPECT_EQ(Bound::infinity(), Bound::infinity());
}

TEST(Bound, AddExamples) {
  EXPECT_EQ(Bound::le(M(2)) + Bound::le(M(3)), Bound::le(M(5)));
  EXPECT_EQ(Bound::lt(M(2)) + Bound::le(M(3)), Bound::lt(M(5)));
  EXPECT_EQ(Bound::le(M(2)) + Bound::lt(M(3)), Bound::lt(M(5)));
  EXPECT_EQ(Bound::lt(M(2)) + Bound::lt(M(3)), Bound::lt(M(5)));
  EXPECT_EQ(Bound::le(M(-2)) + Bound::le(M(2)), Bound::zero());
  EXPECT_EQ(Bound::lt(M(-2)) + Bound::le(M(2)), Bound::lt(M(0)));
  EXPECT_EQ(Bound::infinity() + Bound::le(M(-100)), Bound::infinity());
  EXPECT_EQ(Bound::lt(M(-100)) + Bound::infinity(), Bound::infinity());
  EXPECT_EQ(Bound::infinity() + Bound::infinity(), Bound::infinity());
  EXPECT_EQ(Bound::zero() + Bound::lt(M(7)), Bound::lt(M(7)));
}

TEST(Bound, OrderAndSumMatchTheModel) {
  std::mt19937_64 rng(20130101);
  auto random_model = [&]() {
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_int_distribution<std::int64_t> small(-6, 6);
    std::uniform_int_distribution<std::int64_t> large(-kMaxMagnitude.millionths(),
                                                      kMaxMagnitude.millionths());
    const int k = kind(rng);
    if (k == 0) return Model{true, Fixed(), true};
    const Fixed v = M(k < 6 ? small(rng) : large(rng));
    return Model{false, v, (rng() & 1) != 0};
  };
  for (int n = 0; n < 100000; ++n) {
    const Model x = random_model(), y = random_model();
    const Bound bx = to_bound(x), by = to_bound(y);
    ASSERT_EQ(bx < by, model_less(x, y));
    ASSERT_EQ(bx == by, !model_less(x, y) && !model_less(y, x));
    const Model s = model_sum(x, y);
    const Bound bs = bx + by;
    ASSERT_EQ(bs, to_bound(s));
    ASSERT_EQ(bs, by + bx);
    if (!s.infinite) {
      ASSERT_EQ(bs.value(), s.value);
      ASSERT_EQ(bs.strict(), s.strict);
    }
  }
}

TEST(Bound, OverflowThrowsInsteadOfWrapping) {
  const Fixed huge = M(std::int64_t{1} << 61);  // raw 2^62 + 1
  const Fixed one = M(1);
  EXPECT_THROW_MSG(Bound::le(huge) + Bound::le(huge), RangeError,
                   "a sum of bounds exceeds the exact range");
  EXPECT_THROW(Bound::lt(huge) + Bound::le(huge), RangeError);
  EXPECT_THROW(Bound::lt(huge) + Bound::lt(huge), RangeError);
  EXPECT_EQ(Bound::lt(-huge) + Bound::lt(-huge), Bound::lt(-2 * huge));  // the smallest word
  // The weak sum whose raw total is exactly the smallest word: its true value
  // -2^62 - 1 is not representable, and must not wrap around to infinity.
  EXPECT_THROW(Bound::le(-huge) + Bound::le(-huge - one), RangeError);
  EXPECT_EQ(Bound::le(-huge + one) + Bound::le(-huge - one), Bound::le(-2 * huge));
  // A finite sum never turns into infinity.
  EXPECT_THROW(Bound::le(huge - one) + Bound::le(huge), RangeError);
  EXPECT_EQ(Bound::lt(huge) + Bound::le(huge - one), Bound::lt(2 * huge - one));  // largest finite
  // The largest sums that fit are exact.
  EXPECT_EQ(Bound::le(M((std::int64_t{1} << 61) / 2)) + Bound::le(M((std::int64_t{1} << 61) / 2)),
            Bound::le(huge));
  EXPECT_EQ(Bound::lt(-M((std::int64_t{1} << 61) / 2)) + Bound::le(-M((std::int64_t{1} << 61) / 2)),
            Bound::lt(-huge));
  EXPECT_EQ(Bound::le(kMaxMagnitude) + Bound::lt(kMaxMagnitude), Bound::lt(2 * kMaxMagnitude));
}

TEST(Bound, ToString) {
  EXPECT_EQ(Bound::lt(5 * kUnit).to_string(), "< 5");
  EXPECT_EQ(Bound::le(-2 * kUnit - M(500000)).to_string(), "<= -2.5");
  EXPECT_EQ(Bound::infinity().to_string(), "< inf");
  EXPECT_EQ(Bound::le(M(1)).to_string(), "<= 0.000001");
}

// --- Decimals ---------------------------------------------------------------

std::string why_not(std::string_view text) {
  std::string why;
  const auto v = parse_fixed(text, &why);
  EXPECT_FALSE(v) << text << " read as " << *v;
  return why;
}

TEST(Fixed, ParseExamples) {
  EXPECT_EQ(parse_fixed("0.1"), M(100000));
  EXPECT_EQ(parse_fixed("1e-3"), M(1000));
  EXPECT_EQ(parse_fixed("1E-3"), M(1000));
  EXPECT_EQ(parse_fixed("-2"), -2 * kUnit);
  EXPECT_EQ(parse_fixed("+2"), 2 * kUnit);
  EXPECT_EQ(parse_fixed("12.5"), M(12500000));
  EXPECT_EQ(parse_fixed("0.25"), M(250000));
  EXPECT_EQ(parse_fixed("0.000001"), M(1));
  EXPECT_EQ(parse_fixed("-0.000001"), M(-1));
  EXPECT_EQ(parse_fixed("1.5e2"), 150 * kUnit);
  EXPECT_EQ(parse_fixed("1e+3"), 1000 * kUnit);
  EXPECT_EQ(parse_fixed("1234.5e-3"), M(1234500));
  EXPECT_EQ(parse_fixed(".5"), M(500000));
  EXPECT_EQ(parse_fixed("5."), 5 * kUnit);
  EXPECT_EQ(parse_fixed("007"), 7 * kUnit);
  EXPECT_EQ(parse_fixed("0"), M(0));
  EXPECT_EQ(parse_fixed("-0"), M(0));
  EXPECT_EQ(parse_fixed("0e999999999"), M(0));
  EXPECT_EQ(parse_fixed("1.0000000000"), kUnit);  // zeros beyond 6 places are exact
  EXPECT_EQ(parse_fixed("1e9"), kMaxMagnitude);
  EXPECT_EQ(parse_fixed("-1e9"), -kMaxMagnitude);
  EXPECT_EQ(parse_fixed("999999999.999999"), kMaxMagnitude - M(1));
}

TEST(Fixed, ParseRejects) {
  EXPECT_EQ(why_not("0.0000001"),
            "0.0000001 has more than 6 decimal places, the resolution of coordinates");
  EXPECT_EQ(why_not("1e-7"), "1e-7 has more than 6 decimal places, the resolution of coordinates");
  EXPECT_EQ(why_not("1.0000001"),
            "1.0000001 has more than 6 decimal places, the resolution of coordinates");
  EXPECT_EQ(why_not("1e-999999999"),
            "1e-999999999 has more than 6 decimal places, the resolution of coordinates");
  EXPECT_EQ(why_not("1000000000.000001"),
            "1000000000.000001 is out of range: numbers are at most 1e9 in magnitude");
  EXPECT_EQ(why_not("1e10"), "1e10 is out of range: numbers are at most 1e9 in magnitude");
  EXPECT_EQ(why_not("-2e9"), "-2e9 is out of range: numbers are at most 1e9 in magnitude");
  EXPECT_EQ(why_not("1e999999999"),
            "1e999999999 is out of range: numbers are at most 1e9 in magnitude");
  EXPECT_EQ(why_not("99999999999999999999999"),
            "99999999999999999999999 is out of range: numbers are at most 1e9 in magnitude");
  EXPECT_EQ(why_not("nan"), "expected a number, found 'nan'");
  EXPECT_EQ(why_not("NaN"), "expected a number, found 'NaN'");
  EXPECT_EQ(why_not("inf"), "expected a number, found 'inf'");
  EXPECT_EQ(why_not(""), "expected a number, found ''");
  EXPECT_EQ(why_not("-"), "expected a number, found '-'");
  EXPECT_EQ(why_not("."), "expected a number, found '.'");
  EXPECT_EQ(why_not("1e"), "expected a number, found '1e'");
  EXPECT_EQ(why_not("1e+"), "expected a number, found '1e+'");
  EXPECT_EQ(why_not("1.2.3"), "expected a number, found '1.2.3'");
  EXPECT_EQ(why_not("0x10"), "expected a number, found '0x10'");
  EXPECT_EQ(why_not(" 1"), "expected a number, found ' 1'");
  EXPECT_EQ(why_not("1 "), "expected a number, found '1 '");
  EXPECT_EQ(why_not("--1"), "expected a number, found '--1'");
  EXPECT_FALSE(parse_fixed("nan"));  // without a reason asked for
}

TEST(Fixed, Format) {
  EXPECT_EQ(format_fixed(47 * kUnit), "47");
  EXPECT_EQ(format_fixed(M(12500000)), "12.5");
  EXPECT_EQ(format_fixed(M(-1)), "-0.000001");
  EXPECT_EQ(format_fixed(M(0)), "0");
  EXPECT_EQ(format_fixed(M(100000)), "0.1");
  EXPECT_EQ(format_fixed(-2 * kUnit), "-2");
  EXPECT_EQ(format_fixed(kMaxMagnitude), "1000000000");
  EXPECT_EQ(format_fixed(M(1000010)), "1.00001");
  EXPECT_EQ(format_fixed(M(std::numeric_limits<std::int64_t>::min())), "-9223372036854.775808");
}

TEST(Fixed, RoundTrips) {
  for (const char* text :
       {"0.1", "12.5", "-2", "0.000001", "-999999999.999999", "1000000000", "3.14159", "0"}) {
    const auto v = parse_fixed(text);
    ASSERT_TRUE(v) << text;
    EXPECT_EQ(format_fixed(*v), text);
  }
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> any(-kMaxMagnitude.millionths(),
                                                  kMaxMagnitude.millionths());
  std::uniform_int_distribution<std::int64_t> small(-3 * kScale, 3 * kScale);
  for (int n = 0; n < 20000; ++n) {
    const Fixed f = M(n % 2 ? any(rng) : small(rng));
    const std::string s = format_fixed(f);
    ASSERT_EQ(parse_fixed(s), f) << s;
  }
}

// Every writing of a value parses to it: its digits with the point moved by an
// exponent, leading and trailing zeros added.
TEST(Fixed, ParsesEveryWritingOfAValue) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int64_t> any(-kMaxMagnitude.millionths(),
                                                  kMaxMagnitude.millionths());
  std::uniform_int_distribution<int> shift(-9, 9), zeros(0, 4), coin(0, 1);
  for (int n = 0; n < 20000; ++n) {
    const std::int64_t m = n % 3 ? any(rng) : any(rng) % 1000;
    const int e = shift(rng);  // the value is |m| * 10^-(6 + e) * 10^e
    std::string digits = std::to_string(m < 0 ? -m : m);
    const int places = 6 + e;  // digits after the point
    if (places < 0) digits.append(static_cast<std::size_t>(-places), '0');
    if (places > 0 && static_cast<int>(digits.size()) <= places) {
      digits.insert(0, static_cast<std::size_t>(places + 1) - digits.size(), '0');
    }
    std::string text = std::string(static_cast<std::size_t>(zeros(rng)), '0') + digits;
    if (places > 0) text.insert(text.size() - static_cast<std::size_t>(places), ".");
    if (places > 0 || coin(rng)) {
      if (places <= 0) text += '.';
      text.append(static_cast<std::size_t>(zeros(rng)), '0');
    }
    if (e != 0 || coin(rng)) text += (coin(rng) ? "e" : "E") + std::to_string(e);
    if (m < 0 || (m == 0 && coin(rng))) text.insert(0, "-");
    std::string why;
    const auto v = parse_fixed(text, &why);
    ASSERT_TRUE(v) << text << ": " << why;
    EXPECT_EQ(*v, M(m)) << text;
  }
}

TEST(Fixed, FromDouble) {
  EXPECT_EQ(fixed_from_double(0.5), M(500000));
  EXPECT_EQ(fixed_from_double(-2.0), -2 * kUnit);
  EXPECT_EQ(fixed_from_double(0.1), M(100000));
  EXPECT_EQ(fixed_from_double(1e9), kMaxMagnitude);
  EXPECT_EQ(fixed_from_int(3), 3 * kUnit);
  EXPECT_EQ(to_double(fixed_from_int(-4)), -4.0);
  EXPECT_THROW_MSG(fixed_from_double(std::nan("")), RangeError,
                   "coordinate out of range: at most 1e9 in magnitude");
  EXPECT_THROW(fixed_from_double(2e9), RangeError);
  EXPECT_THROW(fixed_from_double(-HUGE_VAL), RangeError);
}

// --- User units -------------------------------------------------------------

// The misuses a new user made compile no more: a plain number is never taken
// for a Fixed (it used to mean millionths).
template <class... A>
concept RangeClosedTakes = requires(A... a) {
  Range::closed(a...);
};
template <class A>
concept LimitClosedTakes = requires(A a) {
  Limit::closed(a);
};
static_assert(!RangeClosedTakes<double, int>);  // Range::closed(2.5, 5)
static_assert(!RangeClosedTakes<int, int>);
static_assert(!LimitClosedTakes<int>);  // Range{Limit::opened(0), Limit::closed(10)}
static_assert(!std::is_convertible_v<int, Fixed>);
static_assert(!std::is_convertible_v<double, Fixed>);
static_assert(!std::is_convertible_v<std::int64_t, Fixed>);
static_assert(!std::is_convertible_v<Fixed, std::int64_t>);
static_assert(!std::is_convertible_v<Fixed, double>);
static_assert(!std::is_constructible_v<Fixed, bool>);
static_assert(RangeClosedTakes<Fixed, Fixed>);

TEST(Fixed, ConstructorsTakeUserUnits) {
  using namespace literals;
  EXPECT_EQ(Fixed(5).millionths(), 5'000'000);
  EXPECT_EQ(Fixed(2.5).millionths(), 2'500'000);
  EXPECT_EQ(Fixed(-0.1).millionths(), -100'000);
  EXPECT_EQ(Fixed("0.1").millionths(), 100'000);
  EXPECT_EQ(Fixed(std::string_view("1e-3")).millionths(), 1'000);
  EXPECT_EQ(Fixed::ratio(5, 2), Fixed(2.5));
  EXPECT_EQ(Fixed::ratio(-1, 8).millionths(), -125'000);
  EXPECT_EQ(Fixed::from_millionths(7).millionths(), 7);
  EXPECT_EQ(2.5_u, Fixed(2.5));
  EXPECT_EQ(5_u, Fixed(5));
  EXPECT_EQ(1e-3_u, Fixed("0.001"));
  EXPECT_EQ(0.000001_u, M(1));
  EXPECT_EQ(12.5e1_u, Fixed(125));
  EXPECT_EQ(Fixed(3) + Fixed(0.5), Fixed(3.5));
  EXPECT_EQ(3 * Fixed(0.5), Fixed(1.5));
  EXPECT_EQ(abs(Fixed(-2)), Fixed(2));
  EXPECT_EQ(Fixed(7.25).to_double(), 7.25);
  EXPECT_EQ(Fixed(2.5).fraction().numerator, 5);
  EXPECT_EQ(Fixed(2.5).fraction().denominator, 2);
  EXPECT_EQ(Fixed(-3).fraction().denominator, 1);
  EXPECT_EQ(Fixed(71.999995).to_string(), "71.999995");
  std::ostringstream out;
  out << Fixed(71.999995) << " " << Range::closed(Fixed(2.5), Fixed(5)).to_string();
  EXPECT_EQ(out.str(), "71.999995 [2.5,5]");
}

TEST(Fixed, ConstructorsRejectWhatIsNotAValue) {
  EXPECT_THROW_MSG(Fixed("0.0000001"), RangeError,
                   "0.0000001 has more than 6 decimal places, the resolution of coordinates");
  EXPECT_THROW_MSG(Fixed("abc"), RangeError, "expected a number, found 'abc'");
  EXPECT_THROW_MSG(Fixed(std::nan("")), RangeError,
                   "coordinate out of range: at most 1e9 in magnitude");
  EXPECT_THROW(Fixed{HUGE_VAL}, RangeError);
  EXPECT_THROW(Fixed(2'000'000'000), RangeError);
  EXPECT_THROW(Fixed(-2'000'000'000LL), RangeError);
  EXPECT_THROW(Fixed(std::uint64_t{1} << 63), RangeError);
  EXPECT_THROW_MSG(Fixed::ratio(1, 3), RangeError,
                   "1/3 is not a whole number of millionths, the resolution of coordinates");
  EXPECT_THROW_MSG(Fixed::ratio(1, 0), RangeError, "a ratio with denominator 0");
  EXPECT_THROW(Fixed::ratio(std::int64_t{1} << 40, 1), RangeError);
}

// --- Ranges -----------------------------------------------------------------

TEST(Range, EmptyAndContains) {
  const Range closed = Range::closed(M(3), M(5));
  EXPECT_FALSE(closed.empty());
  EXPECT_TRUE(closed.contains(M(3)));
  EXPECT_TRUE(closed.contains(M(5)));
  EXPECT_FALSE(closed.contains(M(2)));
  EXPECT_FALSE(closed.contains(M(6)));

  const Range open{Limit::opened(M(3)), Limit::opened(M(5))};
  EXPECT_FALSE(open.empty());
  EXPECT_FALSE(open.contains(M(3)));
  EXPECT_TRUE(open.contains(M(4)));
  EXPECT_FALSE(open.contains(M(5)));
  EXPECT_FALSE((Range{Limit::opened(M(3)), Limit::opened(M(4))}.empty()));  // reals in between

  EXPECT_FALSE(Range::point(M(3)).empty());
  EXPECT_TRUE(Range::point(M(3)).contains(M(3)));
  EXPECT_TRUE((Range{Limit::opened(M(3)), Limit::closed(M(3))}.empty()));
  EXPECT_TRUE((Range{Limit::closed(M(3)), Limit::opened(M(3))}.empty()));
  EXPECT_TRUE((Range{Limit::opened(M(3)), Limit::opened(M(3))}.empty()));
  EXPECT_TRUE(Range::closed(M(5), M(3)).empty());
  EXPECT_TRUE((Range{Limit::opened(M(5)), Limit::opened(M(-3))}.empty()));

  EXPECT_FALSE(Range::all().empty());
  EXPECT_TRUE(Range::all().contains(-kMaxMagnitude));
  EXPECT_TRUE(Range::all().contains(kMaxMagnitude));
  EXPECT_FALSE(Range::positive().empty());
  EXPECT_FALSE(Range::positive().contains(M(0)));
  EXPECT_TRUE(Range::positive().contains(M(1)));
  EXPECT_FALSE((Range{Limit::closed(M(7)), Limit::unbounded()}.empty()));
  EXPECT_FALSE((Range{Limit::unbounded(), Limit::opened(M(-7))}.empty()));
  EXPECT_TRUE((Range{Limit::unbounded(), Limit::opened(M(-7))}.contains(M(-8))));
  EXPECT_FALSE((Range{Limit::unbounded(), Limit::opened(M(-7))}.contains(M(-7))));
}

TEST(Range, ToString) {
  EXPECT_EQ(Range::closed(5 * kUnit, 20 * kUnit).to_string(), "[5,20]");
  EXPECT_EQ(Range::positive().to_string(), "(0,inf)");
  EXPECT_EQ(Range::point(3 * kUnit).to_string(), "[3,3]");
  EXPECT_EQ(Range::all().to_string(), "(-inf,inf)");
  EXPECT_EQ((Range{Limit::opened(M(1500000)), Limit::closed(2 * kUnit)}.to_string()), "(1.5,2]");
  EXPECT_EQ((Range{Limit::closed(-kUnit), Limit::opened(M(0))}.to_string()), "[-1,0)");
  EXPECT_EQ((Range{Limit::unbounded(), Limit::closed(M(-1))}.to_string()), "(-inf,-0.000001]");
}

TEST(Range, Bounds) {
  const Range r{Limit::opened(M(-2)), Limit::closed(M(7))};
  EXPECT_EQ(r.upper_bound(), Bound::le(M(7)));
  EXPECT_EQ(r.lower_bound(), Bound::lt(M(2)));  // -x < 2
  EXPECT_EQ(Range::from_bounds(r.lower_bound(), r.upper_bound()), r);
  EXPECT_EQ(Range::all().upper_bound(), Bound::infinity());
  EXPECT_EQ(Range::all().lower_bound(), Bound::infinity());
  EXPECT_EQ(Range::from_bounds(Bound::infinity(), Bound::infinity()), Range::all());
  EXPECT_EQ(Range::from_bounds(Bound::le(M(-3)), Bound::lt(M(9))),
            (Range{Limit::closed(M(3)), Limit::opened(M(9))}));
  EXPECT_EQ(Range::from_bounds(Bound::zero(), Bound::zero()), Range::point(M(0)));
  EXPECT_EQ(Range::from_bounds(Bound::lt(M(0)), Bound::infinity()), Range::positive());
}

}  // namespace
}  // namespace araplus
