// SPDX-License-Identifier: MIT
#include "araplus/packed.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace araplus::detail {
namespace {

// A record: a head byte (the kind, bit 2 when there is a source), the source's
// fixed fields (its file's index first, at byte 1, so that `erase` can renumber
// it in place; then line, column and the text's length), the kind's fields, and
// last the source's text. Ranges equal to Range{} are left out, each kind
// saying which are present by a mask.
enum Kind : std::uint8_t { kBox = 0, kSize = 1, kAt = 2 };
constexpr std::uint8_t kHasSource = 4;
constexpr std::size_t kRangeBytes = 2 * (8 + 1);
// A record's bytes but the text: the head, the source's 28, and a box's ids
// and three axes of three ranges each, the largest kind.
constexpr std::size_t kMostFixedBytes = 1 + 28 + 2 * 8 + 3 * (2 + 1 + 3 * kRangeBytes);

static_assert(std::is_trivially_copyable_v<ObjectId> && sizeof(ObjectId) == 8);

// Writes a record's fixed part into a buffer of kMostFixedBytes (one copy
// into the block for the whole record, not one a field), or only counts its
// bytes (to reserve a batch's room at once).
template <bool kCounting>
class Writer {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (!kCounting) std::memcpy(buffer_.data() + size_, &v, sizeof(T));
    size_ += sizeof(T);
  }
  void put_limit(const Limit& l) {
    put(l.value.millionths());
    put(static_cast<std::uint8_t>((l.open ? 1 : 0) | (l.infinite ? 2 : 0)));
  }
  // A mask, `flags` in its low `first` bits and then a bit for each range of
  // `rs` that is not Range{}, followed by those ranges.
  template <std::size_t N>
  void put_ranges(const std::array<Range, N>& rs, std::uint8_t flags = 0, int first = 0) {
    static_assert(N + 1 <= 8);
    auto mask = flags;
    for (std::size_t k = 0; k < N; ++k) {
      if (rs[k] != Range{}) mask = static_cast<std::uint8_t>(mask | (1u << (k + first)));
    }
    put(mask);
    for (std::size_t k = 0; k < N; ++k) {
      if ((mask >> (k + first)) & 1u) {
        put_limit(rs[k].lo);
        put_limit(rs[k].hi);
      }
    }
  }
  std::span<const std::byte> bytes() const requires(!kCounting) {
    return std::span(buffer_).first(size_);
  }
  std::size_t size() const { return size_; }

 private:
  struct Nothing {};
  [[no_unique_address]] std::conditional_t<kCounting, Nothing,
                                           std::array<std::byte, kMostFixedBytes>>
      buffer_;
  std::size_t size_ = 0;
};

class Reader {
 public:
  explicit Reader(const std::byte* at) : at_(at) {}
  template <class T>
  T get() {
    std::array<std::byte, sizeof(T)> raw;
    std::memcpy(raw.data(), at_, sizeof(T));
    at_ += sizeof(T);
    return std::bit_cast<T>(raw);
  }
  Limit limit() {
    Limit l;
    l.value = Fixed::from_millionths(get<std::int64_t>());
    const auto flags = get<std::uint8_t>();
    l.open = (flags & 1) != 0;
    l.infinite = (flags & 2) != 0;
    return l;
  }
  Range range() {
    Range r;
    r.lo = limit();
    r.hi = limit();
    return r;
  }
  // The ranges `put_ranges` wrote, given its mask.
  template <std::size_t N>
  void ranges(std::array<Range, N>& rs, std::uint8_t mask, int first = 0) {
    for (std::size_t k = 0; k < N; ++k) {
      if ((mask >> (k + static_cast<std::size_t>(first))) & 1u) rs[k] = range();
    }
  }
  std::string text(std::size_t n) { return {reinterpret_cast<const char*>(at_), n}; }

 private:
  const std::byte* at_;
};

constexpr std::size_t kCountedBatch = 4096;
constexpr std::size_t kSpareFiles = 64;

// A record's fixed part, its source's file at index `file`.
template <class Out>
void write_fixed(Out& w, const Constraint& c, std::uint32_t file) {
  w.put(static_cast<std::uint8_t>(c.what.index() | (c.source ? kHasSource : 0)));
  if (c.source) {
    w.put(file);
    w.put(c.source->line);
    w.put(c.source->column);
    w.put(static_cast<std::uint64_t>(c.source->text.size()));
  }
  if (const auto* r = std::get_if<BoxRelation>(&c.what)) {
    w.put(r->a);
    w.put(r->b);
    for (const AxisRelation& axis : r->axes) {
      w.put(axis.relation.bits());
      w.put_ranges(axis.slots, axis.bounded ? 1 : 0, 1);
    }
  } else if (const auto* s = std::get_if<SizeConstraint>(&c.what)) {
    w.put(s->object);
    w.put_ranges(s->length);
  } else {
    const auto& at = std::get<AtConstraint>(c.what);
    w.put(at.object);
    std::array<Range, 2 * kMaxDimensions> corners;
    std::copy(at.start.begin(), at.start.end(), corners.begin());
    std::copy(at.end.begin(), at.end.end(), corners.begin() + kMaxDimensions);
    w.put_ranges(corners);
  }
}

std::size_t record_bytes(const Constraint& c) {
  Writer<true> w;
  write_fixed(w, c, 0);
  return w.size() + (c.source ? c.source->text.size() : 0);
}

}  // namespace

void PackedConstraints::push_back(const Constraint& c) {
  starts_.push_back(bytes_.size());
  // Runs of one file share an entry; `erase` drops, now and then, those no
  // record uses.
  if (c.source && (files_.empty() || files_.back() != c.source->file)) {
    files_.push_back(c.source->file);
  }
  Writer<false> w;
  write_fixed(w, c, c.source ? static_cast<std::uint32_t>(files_.size() - 1) : 0);
  bytes_.insert(bytes_.end(), w.bytes().begin(), w.bytes().end());
  if (c.source) {
    const auto* text = reinterpret_cast<const std::byte*>(c.source->text.data());
    bytes_.insert(bytes_.end(), text, text + c.source->text.size());
  }
}

void PackedConstraints::append(std::span<const Constraint> cs) {
  const Mark before = mark();
  try {
    // Room reserved geometrically (one constraint at a time stays linear),
    // but a large batch's bytes counted first: grown by doubling, its block
    // would take up to three times its bytes while it is copied. (Counting
    // costs about half the packing; a small batch's regrowth costs less.)
    auto reserve = [](auto& v, std::size_t need) {
      if (need > v.capacity()) v.reserve(std::max(need, 2 * v.capacity()));
    };
    reserve(starts_, starts_.size() + cs.size());
    if (cs.size() >= kCountedBatch) {
      std::size_t bytes = bytes_.size();
      for (const Constraint& c : cs) bytes += record_bytes(c);
      reserve(bytes_, bytes);
    }
    for (const Constraint& c : cs) push_back(c);
  } catch (...) {
    truncate(before);
    throw;
  }
}

void PackedConstraints::truncate(Mark m) noexcept {
  bytes_.resize(m.bytes);
  starts_.resize(m.records);
  files_.erase(files_.begin() + static_cast<std::ptrdiff_t>(m.files), files_.end());
  compacted_files_ = std::min(compacted_files_, files_.size());
}

Constraint PackedConstraints::operator[](std::size_t i) const {
  Reader r(bytes_.data() + starts_[i]);
  const auto head = r.get<std::uint8_t>();
  std::optional<SourceLocation> source;
  std::size_t text = 0;
  if (head & kHasSource) {
    SourceLocation& s = source.emplace();
    s.file = files_[r.get<std::uint32_t>()];
    s.line = r.get<std::int64_t>();
    s.column = r.get<std::int64_t>();
    text = static_cast<std::size_t>(r.get<std::uint64_t>());
  }
  // The text last, past the kind's fields.
  auto with_text = [&](auto what) {
    if (source) source->text = r.text(text);
    return Constraint{what, std::move(source)};
  };
  switch (head & 3) {
    case kBox: {
      BoxRelation box{r.get<ObjectId>(), r.get<ObjectId>(), {}};
      for (AxisRelation& axis : box.axes) {
        axis.relation = Relation::from_bits(r.get<std::uint16_t>());
        const auto mask = r.get<std::uint8_t>();
        axis.bounded = (mask & 1) != 0;
        r.ranges(axis.slots, mask, 1);
      }
      return with_text(box);
    }
    case kSize: {
      SizeConstraint size{r.get<ObjectId>(), {}};
      r.ranges(size.length, r.get<std::uint8_t>());
      return with_text(size);
    }
    default: {
      AtConstraint at{r.get<ObjectId>(), {}, {}};
      std::array<Range, 2 * kMaxDimensions> corners{};
      r.ranges(corners, r.get<std::uint8_t>());
      std::copy(corners.begin(), corners.begin() + kMaxDimensions, at.start.begin());
      std::copy(corners.begin() + kMaxDimensions, corners.end(), at.end.begin());
      return with_text(at);
    }
  }
}

void PackedConstraints::erase(std::span<const std::size_t> positions) {
  if (positions.empty()) return;
  // The files' table is compacted once it may hold more than kSpareFiles
  // entries no record uses, walking every record; otherwise only the records
  // past the first erased move (a frame's observations, erased from the end,
  // cost what they take).
  const bool compact = files_.size() > compacted_files_ + kSpareFiles;
  constexpr auto kUnused = std::numeric_limits<std::uint32_t>::max();
  // Allocated before anything moves: past here nothing throws.
  std::vector<std::uint32_t> renumbered(compact ? files_.size() : 0, kUnused);
  std::vector<std::string> files;
  files.reserve(compact ? files_.size() : 0);
  const std::size_t first = compact ? 0 : positions.front();
  std::size_t to = starts_[first], kept = first, next = 0;
  for (std::size_t i = first; i < starts_.size(); ++i) {
    if (next < positions.size() && positions[next] == i) {
      ++next;
      continue;
    }
    const std::size_t from = starts_[i];
    const std::size_t end = i + 1 < starts_.size() ? starts_[i + 1] : bytes_.size();
    if (to != from) std::memmove(bytes_.data() + to, bytes_.data() + from, end - from);
    if (compact && (std::to_integer<std::uint8_t>(bytes_[to]) & kHasSource)) {
      std::uint32_t file;
      std::memcpy(&file, bytes_.data() + to + 1, sizeof file);
      if (renumbered[file] == kUnused) {
        renumbered[file] = static_cast<std::uint32_t>(files.size());
        files.push_back(std::move(files_[file]));
      }
      std::memcpy(bytes_.data() + to + 1, &renumbered[file], sizeof file);
    }
    starts_[kept++] = to;
    to += end - from;
  }
  bytes_.resize(to);
  starts_.resize(kept);
  if (compact) {
    files_ = std::move(files);
    compacted_files_ = files_.size();
  }
}

}  // namespace araplus::detail
