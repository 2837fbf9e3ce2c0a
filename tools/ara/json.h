// SPDX-License-Identifier: MIT
// A small streaming JSON writer for the command line's results.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "araplus/bound.h"

namespace ara {

/// Writes one JSON value into a string; commas and nesting are tracked.
class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& string(std::string_view s);
  JsonWriter& boolean(bool b);
  JsonWriter& number(araplus::Fixed f);  // exact decimal
  JsonWriter& number(double d);          // shortest round-trip form
  JsonWriter& integer(long long i);
  JsonWriter& null();
  /// `[lo, hi]` with null for an infinite end.
  JsonWriter& range(const araplus::Range& r);
  const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

std::string quote(std::string_view s);

}  // namespace ara
