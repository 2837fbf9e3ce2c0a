// SPDX-License-Identifier: MIT
#include "araplus/names.h"

#include <bit>
#include <functional>

namespace araplus::detail {

std::uint32_t NameTable::find(std::string_view name, const std::vector<std::string>& names) const {
  if (slots_.empty()) return kNone;
  const std::uint64_t h = std::hash<std::string_view>{}(name);
  for (std::size_t i = home(h);; i = (i + 1) & (slots_.size() - 1)) {
    const Slot& s = slots_[i];
    if (s.index == kNone) return kNone;
    if (s.hash == static_cast<std::uint32_t>(h) && names[s.index] == name) return s.index;
  }
}

void NameTable::insert(std::string_view name, std::uint32_t index) {
  if (2 * (used_ + 1) > slots_.size()) grow();
  place(Slot{static_cast<std::uint32_t>(std::hash<std::string_view>{}(name)), index});
  ++used_;
}

std::size_t NameTable::home(std::uint64_t hash) const {
  // The high bits of a multiplicative spread: std::hash may be weak in the low ones.
  return static_cast<std::size_t>((static_cast<std::uint32_t>(hash) * 0x9e3779b97f4a7c15ull) >>
                                  shift_);
}

void NameTable::place(const Slot& s) {
  std::size_t i = home(s.hash);
  while (slots_[i].index != kNone) i = (i + 1) & (slots_.size() - 1);
  slots_[i] = s;
}

void NameTable::grow() {
  std::vector<Slot> old = std::move(slots_);
  // 16 slots at first: a scene of a few objects copies one small block.
  slots_.assign(old.empty() ? 16 : 2 * old.size(), Slot{});
  shift_ = 64 - std::countr_zero(slots_.size());
  for (const Slot& s : old) {
    if (s.index != kNone) place(s);
  }
}

}  // namespace araplus::detail
