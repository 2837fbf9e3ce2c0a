// SPDX-License-Identifier: MIT
// Allen's interval algebra as data: the 13 atoms, relations as 13-bit sets,
// names, inverses, convexity (Ligozat's lattice), composition and the bound
// slots of each atom.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace araplus {

/// The 13 atomic relations of `A r B`, ordered so that the inverse of atom i is atom 12 - i.
enum class Atom : std::uint8_t { b, m, o, fi, di, s, eq, si, d, f, oi, mi, bi };

inline constexpr int kAtomCount = 13;

/// An endpoint of one of the two intervals of `A r B`: `A-`, `A+`, `B-` or `B+`.
enum class Endpoint : std::uint8_t { a_start, a_end, b_start, b_end };

/// The gap `to - from` that one bound slot of an atom bounds.
struct Slot {
  Endpoint from;
  Endpoint to;
};

/// Everything the algebra knows about one atom; see `info(Atom)`.
struct AtomInfo {
  std::string_view short_name;  ///< `b`, `bi`, ...
  std::string_view long_name;   ///< `before`, `after`, ...
  Atom inverse;
  /// Place of `A-` (first) and `A+` (second) among `B`'s endpoints, in Ligozat's
  /// lattice: 0 before `B-`, 1 at `B-`, 2 inside, 3 at `B+`, 4 after `B+`.
  std::uint8_t start_place;
  std::uint8_t end_place;
  /// Point equalities the atom imposes (`m`: `A+ = B-`), `equal_count` of them.
  std::array<Slot, 2> equal;
  std::uint8_t equal_count;
  /// Bound slots in the order of the format contract, `slot_count` of them; each
  /// defaults to the open range `(0, inf)`.
  std::array<Slot, 3> slots;
  std::uint8_t slot_count;
};

/// The table entry of an atom.
const AtomInfo& info(Atom a);

/// The short name of an atom (`b`, `bi`, ...): `info(a).short_name`.
std::string_view to_string(Atom a);
/// `A-`, `A+`, `B-` or `B+`.
std::string_view to_string(Endpoint e);

/// The atom named `name` (short or long form; `a` is accepted for `bi`).
std::optional<Atom> atom_named(std::string_view name);

/// A set of atoms: a disjunction of atomic relations. A value type of 16 bits.
///
/// Invariants: only the low 13 bits are ever set.
class Relation {
 public:
  constexpr Relation() = default;
  constexpr Relation(Atom a) : bits_(static_cast<std::uint16_t>(1u << static_cast<int>(a))) {}

  static constexpr Relation none() { return Relation(); }
  static constexpr Relation all() { return from_bits(kAllBits); }
  static constexpr Relation from_bits(std::uint16_t bits) {
    Relation r;
    r.bits_ = static_cast<std::uint16_t>(bits & kAllBits);
    return r;
  }

  constexpr std::uint16_t bits() const { return bits_; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr bool contains(Atom a) const { return (bits_ >> static_cast<int>(a)) & 1u; }
  constexpr bool is_atomic() const { return bits_ != 0 && (bits_ & (bits_ - 1)) == 0; }
  constexpr bool is_universal() const { return bits_ == kAllBits; }
  constexpr int size() const {
    // A popcount of 13 bits without the library call (the build targets plain x86-64).
    std::uint32_t x = bits_;
    x = x - ((x >> 1) & 0x5555u);
    x = (x & 0x3333u) + ((x >> 2) & 0x3333u);
    x = (x + (x >> 4)) & 0x0f0fu;
    return static_cast<int>((x + (x >> 8)) & 0x1fu);
  }
  /// The single atom of an atomic relation. Precondition: `is_atomic()`.
  Atom atom() const;

  /// `B r' A` for `A r B`: the set of inverses.
  constexpr Relation inverse() const {
    // Atom i's inverse is atom 12 - i: the 13 bits reversed.
    std::uint32_t x = bits_;
    x = ((x >> 1) & 0x5555u) | ((x & 0x5555u) << 1);
    x = ((x >> 2) & 0x3333u) | ((x & 0x3333u) << 2);
    x = ((x >> 4) & 0x0f0fu) | ((x & 0x0f0fu) << 4);
    x = ((x >> 8) & 0x00ffu) | ((x & 0x00ffu) << 8);
    return from_bits(static_cast<std::uint16_t>(x >> 3));
  }
  /// True when the set is an interval of Ligozat's lattice, so that its metric
  /// translation is a conjunction of point inequalities. The empty set is not convex.
  bool is_convex() const;
  /// The smallest convex relation that contains this one (empty stays empty).
  Relation convex_closure() const;
  /// The places of Ligozat's lattice that the atoms span (see
  /// `AtomInfo::start_place`): `A-` from `start_lo` to `start_hi`, `A+` from
  /// `end_lo` to `end_hi`. The convex closure is the atoms of this box. For the
  /// empty set `{4, 0, 4, 0}`. O(1), from a table.
  struct Places {
    std::uint8_t start_lo, start_hi, end_lo, end_hi;
  };
  Places places() const;

  /// The fewest convex relations whose union is this one, each contained in it:
  /// the relation itself when convex, `b` and `bi` for `{b,bi}`; none when empty.
  /// Ordered by their least atom (in Atom order), so the cover is the same on
  /// every run. A non-convex relation is the disjunction of its cover.
  std::vector<Relation> convex_cover() const;

  /// `b`, `{b,m,o}` or `*`, in the notation of the `.ara` format.
  std::string to_string() const;

  friend constexpr Relation operator|(Relation x, Relation y) {
    return from_bits(static_cast<std::uint16_t>(x.bits_ | y.bits_));
  }
  friend constexpr Relation operator&(Relation x, Relation y) {
    return from_bits(static_cast<std::uint16_t>(x.bits_ & y.bits_));
  }
  friend constexpr bool operator==(Relation, Relation) = default;

 private:
  static constexpr std::uint16_t kAllBits = (1u << kAtomCount) - 1;
  std::uint16_t bits_ = 0;
};

/// The composition `r ; s`: the atoms `t` for which some intervals have `A r B`,
/// `B s C` and `A t C` (empty when either is empty). Computed once from the
/// atoms' places among the endpoints (every order of six endpoints), not typed in.
Relation compose(Relation r, Relation s);

}  // namespace araplus
