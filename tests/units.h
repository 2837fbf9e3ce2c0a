// SPDX-License-Identifier: MIT
// Numbers for the tests: `U(5)` is five units, `M(3)` three millionths (the
// resolution of coordinates), both as exact Fixed values.
#pragma once

#include <cstdint>

#include "araplus/bound.h"

namespace araplus::test {

constexpr Fixed U(std::int64_t units) { return Fixed::from_millionths(units * kScale); }
constexpr Fixed M(std::int64_t millionths) { return Fixed::from_millionths(millionths); }

}  // namespace araplus::test
