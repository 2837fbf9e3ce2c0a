// SPDX-License-Identifier: MIT
// Names to their indices in a list of names: the objects of a network, or of a
// problem being read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace araplus::detail {

/// A flat table of (hash, index) slots beside a list of names, linear probing,
/// at most half full: one block to allocate and to copy, where a map of nodes
/// costs an allocation a name (and a cache miss or two a lookup).
class NameTable {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// The index of `name` in `names`, or kNone.
  std::uint32_t find(std::string_view name, const std::vector<std::string>& names) const;
  /// Records that `names[index]` is `name`. Precondition: no other index has it.
  void insert(std::string_view name, std::uint32_t index);

 private:
  struct Slot {
    std::uint32_t hash = 0;  // the low half of the name's hash
    std::uint32_t index = kNone;
  };
  std::size_t home(std::uint64_t hash) const;
  void place(const Slot& s);
  void grow();

  std::vector<Slot> slots_;  // a power of two in size, or empty
  std::size_t used_ = 0;
  int shift_ = 64;
};

}  // namespace araplus::detail
