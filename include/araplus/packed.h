// SPDX-License-Identifier: MIT
// Constraints packed into one block of bytes: the form in which a network keeps
// them (a Constraint is 424 bytes, most of them default ranges and an empty
// source; packed, a relation between two boxes takes 26).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "araplus/constraint.h"

namespace araplus::detail {

/// A sequence of constraints, each packed as a record of only what it holds: the
/// ranges that differ from `Range{}`, its source's file as an index into the
/// block's table of files and its line's text in place. Unpacking gives back the
/// constraint exactly (every field, unused slots included).
///
/// A value type; appending a constraint is amortised O(its record's size),
/// `operator[]` is O(the record's size) and allocates only the source's strings.
class PackedConstraints {
 public:
  std::size_t size() const { return starts_.size(); }
  bool empty() const { return starts_.empty(); }
  /// The bytes the records take (their starts and the files' table aside).
  std::size_t bytes() const { return bytes_.size(); }

  /// Where the sequence ends: what `truncate` takes it back to.
  struct Mark {
    std::size_t records, bytes, files;
  };
  Mark mark() const { return {starts_.size(), bytes_.size(), files_.size()}; }
  /// Drops what was appended since `m`, a mark of this sequence with nothing
  /// erased since.
  void truncate(Mark m) noexcept;

  /// Appends `cs` in order; on a throw (memory only) changes nothing.
  void append(std::span<const Constraint> cs);
  /// The constraint at position `i` (below `size()`), unpacked.
  Constraint operator[](std::size_t i) const;
  /// Removes the constraints at `positions` (ascending, distinct, each below
  /// `size()`), keeping the others in order: O(the bytes past the first), and
  /// now and then O(bytes()) to drop the files no record uses. On a throw
  /// (memory only) changes nothing.
  void erase(std::span<const std::size_t> positions);

 private:
  void push_back(const Constraint& c);

  std::vector<std::byte> bytes_;
  std::vector<std::size_t> starts_;  // of each record in bytes_
  // The files of the sources: an entry for each run of records of one file
  // (few: a network is read from a handful of files), and at most a few dozen
  // that no record uses any more (`erase`).
  std::vector<std::string> files_;
  std::size_t compacted_files_ = 0;  // the entries left by the last compaction
};

}  // namespace araplus::detail
