// SPDX-License-Identifier: MIT
// The one place where the command line turns the library's numbers (coordinates,
// ranges, boxes, regions) into JSON values and text, and JSON trees into text.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "araplus/bound.h"
#include "araplus/solve.h"

namespace ara {

/// A JSON value whose objects keep their keys in insertion order.
using Json = nlohmann::ordered_json;

// --- Numbers -----------------------------------------------------------------

/// The exact decimal of a coordinate, as text: `47`, `12.5`, `0.000001`.
std::string text(araplus::Fixed f);
/// `[5,20]`, `(0,inf)`.
std::string text(const araplus::Range& r);

/// A coordinate as a JSON number written as its exact decimal (`dump` writes it
/// digit for digit, never through a double: 0.000001 stays 0.000001).
Json number(araplus::Fixed f);
/// `[lo, hi]`, null for an infinite end (the contract's range).
Json range(const araplus::Range& r);
/// `[lo_open, hi_open]`: whether each end of `r` is excluded (an infinite end is open).
Json open(const araplus::Range& r);

/// The value of a range that holds one number only (`[3,3]`), as text; nothing otherwise.
std::optional<std::string> only_value(const araplus::Range& r);
/// The range that holds `f` only.
araplus::Range exactly(araplus::Fixed f);
/// `G` for a positive grid, nothing for the exact reading (0).
std::optional<std::string> grid_text(araplus::Fixed grid);

/// A decimal option value (`--grid 0.5`): throws Error "invalid OPTION VALUE: why"
/// when it is not a number of the format or is negative.
araplus::Fixed nonnegative_option(std::string_view option, const std::string& value);
/// A whole number of the format, 0 or more (`12`, `1e3`); nothing otherwise.
std::optional<std::size_t> whole_number(const std::string& value);
/// `whole_number`, or Error "invalid OPTION VALUE: expected a whole number".
std::size_t whole_option(std::string_view option, const std::string& value);

// --- Points of a box, in the contract's order ----------------------------------

/// `x-`, `x+`, `y-`, ...: the key of one point of an object.
std::string point_key(int axis, araplus::Side side);
/// `{"x-": 1, "x+": 2, "y-": ...}`: the coordinates of a box, axis by axis.
Json box(const araplus::Box& b, int dimensions);
/// `{"x-": [lo, hi], "x+": [...], ...}` for a region (lower corner = starts, upper
/// corner = ends), and the same shape with `open` pairs.
Json region(const araplus::Region& r, int dimensions);
Json region_open(const araplus::Region& r, int dimensions);

/// `x [40,46], y [10,29]`: a box as a person reads it.
std::string box_text(const araplus::Box& b, int dimensions);

// --- Writing -------------------------------------------------------------------

/// One line of JSON, `{"a": 1, "b": [1, 2]}`: keys in order, exact decimals,
/// strings as UTF-8 (invalid bytes replaced).
std::string dump(const Json& j);
/// Adds `key`, which `object` does not have yet, in O(1): ordered_json's own
/// insertion searches the keys first, quadratic over 100,000 objects.
void append(Json& object, std::string key, Json value);

}  // namespace ara
