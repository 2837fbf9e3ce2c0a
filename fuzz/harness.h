// SPDX-License-Identifier: MIT
// What the fuzz targets share: a reader of the fuzzer's bytes as choices, the
// check that aborts on a broken invariant, small random problems decoded from
// bytes, and an evaluator of constraints on numbers that knows nothing of the
// library's translation (the format contract's table, written out again).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "araplus/bound.h"
#include "araplus/constraint.h"
#include "araplus/network.h"
#include "araplus/problem.h"
#include "araplus/solve.h"

namespace fuzz {

/// A broken invariant: says which and aborts, so that libFuzzer (or the replay
/// driver) reports the input.
[[noreturn]] inline void fail(const char* where, int line, const std::string& what) {
  std::fprintf(stderr, "%s:%d: invariant broken: %s\n", where, line, what.c_str());
  std::fflush(stderr);
  std::abort();
}
#define FUZZ_CHECK(cond, what)                           \
  do {                                                   \
    if (!(cond)) ::fuzz::fail(__FILE__, __LINE__, what); \
  } while (0)

/// The fuzzer's bytes as a stream of choices; past the end every byte is 0, so
/// any input decodes to something.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// A choice among `n` (n > 0).
  unsigned below(unsigned n) { return byte() % n; }
  bool flag() { return byte() & 1; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A coordinate: mostly small integers, sometimes a few millionths (strictness
/// at the resolution), sometimes near the 1e9 limit (the exact range).
araplus::Fixed number(Bytes& in);
/// A range with open, closed or infinite ends; `gap`: its numbers are mostly
/// non-negative (lengths, gaps). Empty only rarely, on purpose.
araplus::Range range(Bytes& in, bool gap);

/// A constraint between the `objects` objects of `ids` on `dimensions` axes:
/// mostly well-formed (convex relations, non-empty ranges), sometimes not.
araplus::Constraint constraint(Bytes& in, const std::vector<araplus::ObjectId>& ids,
                               int dimensions);

/// A small problem: 1 to 3 axes, 1 to `max_objects` objects, some fixed, up to
/// `max_constraints` constraints.
araplus::Problem problem(Bytes& in, std::size_t max_objects, std::size_t max_constraints);

/// `p` as `.ara` text (dimensions, objects, constraints, fixed), so that a
/// decoded problem that breaks an invariant can be replayed with `ara`.
std::string to_ara(const araplus::Problem& p);

// --- The independent evaluator ------------------------------------------------

/// True when `x` is in `r`, from the ends' own meaning.
bool contains(const araplus::Range& r, araplus::Fixed x);

/// The atom of `[a1, a2] r [b1, b2]` from comparisons of the endpoints.
/// Precondition: a1 < a2, b1 < b2.
araplus::Atom atom_of(araplus::Fixed a1, araplus::Fixed a2, araplus::Fixed b1, araplus::Fixed b2);

/// Why `boxes` (one per object) break `c` on the first `dimensions` axes, or
/// empty when they satisfy it. Every interval must have positive length.
std::string violation(const araplus::Constraint& c, const std::vector<araplus::Box>& boxes,
                      int dimensions);

/// The first constraint of `cs` that `boxes` break, as "constraint K: why", or empty.
std::string first_violation(const std::vector<araplus::Constraint>& cs,
                            const std::vector<araplus::Box>& boxes, int dimensions);

// --- Networks built afresh ------------------------------------------------------

/// Every endpoint's range of every object, axis by axis: what two networks with
/// the same consequences agree on.
std::vector<araplus::Range> bounds(const araplus::Network& net);

/// A fresh network with the objects (and fixed flags) of `p` to which `cs` are
/// added in one `add_all`: consistent or not. Throws what `add_all` throws.
bool consistent(const araplus::Problem& p, const std::vector<araplus::Constraint>& cs);

/// Aborts unless `cs` is an irreducible inconsistent set: inconsistent, and
/// consistent without any one of its members.
void check_irreducible(const araplus::Problem& p, const std::vector<araplus::Constraint>& cs,
                       const char* what);

/// `bounds` as text, for a message.
std::string text(const std::vector<araplus::Range>& bounds);

}  // namespace fuzz
