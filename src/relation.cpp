// SPDX-License-Identifier: MIT
#include "araplus/relation.h"

#include <algorithm>
#include <bit>
#include <cassert>

namespace araplus {
namespace {

using E = Endpoint;
constexpr Slot kNone{E::a_start, E::a_start};

// The algebra's one table. Slots follow the format contract, gap = to - from.
constexpr std::array<AtomInfo, kAtomCount> kAtoms{{
    {"b", "before", Atom::bi, 0, 0, {kNone, kNone}, 0, {{{E::a_end, E::b_start}, kNone, kNone}}, 1},
    {"m", "meets", Atom::mi, 0, 1, {{{E::a_end, E::b_start}, kNone}}, 1, {kNone, kNone, kNone}, 0},
    {"o",
     "overlaps",
     Atom::oi,
     0,
     2,
     {kNone, kNone},
     0,
     {{{E::a_start, E::b_start}, {E::b_start, E::a_end}, {E::a_end, E::b_end}}},
     3},
    {"fi",
     "finished-by",
     Atom::f,
     0,
     3,
     {{{E::a_end, E::b_end}, kNone}},
     1,
     {{{E::a_start, E::b_start}, kNone, kNone}},
     1},
    {"di",
     "contains",
     Atom::d,
     0,
     4,
     {kNone, kNone},
     0,
     {{{E::a_start, E::b_start}, {E::b_end, E::a_end}, kNone}},
     2},
    {"s",
     "starts",
     Atom::si,
     1,
     2,
     {{{E::a_start, E::b_start}, kNone}},
     1,
     {{{E::a_end, E::b_end}, kNone, kNone}},
     1},
    {"eq",
     "equals",
     Atom::eq,
     1,
     3,
     {{{E::a_start, E::b_start}, {E::a_end, E::b_end}}},
     2,
     {kNone, kNone, kNone},
     0},
    {"si",
     "started-by",
     Atom::s,
     1,
     4,
     {{{E::a_start, E::b_start}, kNone}},
     1,
     {{{E::b_end, E::a_end}, kNone, kNone}},
     1},
    {"d",
     "during",
     Atom::di,
     2,
     2,
     {kNone, kNone},
     0,
     {{{E::b_start, E::a_start}, {E::a_end, E::b_end}, kNone}},
     2},
    {"f",
     "finishes",
     Atom::fi,
     2,
     3,
     {{{E::a_end, E::b_end}, kNone}},
     1,
     {{{E::b_start, E::a_start}, kNone, kNone}},
     1},
    {"oi",
     "overlapped-by",
     Atom::o,
     2,
     4,
     {kNone, kNone},
     0,
     {{{E::b_start, E::a_start}, {E::a_start, E::b_end}, {E::b_end, E::a_end}}},
     3},
    {"mi", "met-by", Atom::m, 3, 4, {{{E::b_end, E::a_start}, kNone}}, 1, {kNone, kNone, kNone}, 0},
    {"bi", "after", Atom::b, 4, 4, {kNone, kNone}, 0, {{{E::b_end, E::a_start}, kNone, kNone}}, 1},
}};

constexpr bool table_is_consistent() {
  for (int i = 0; i < kAtomCount; ++i) {
    if (static_cast<int>(kAtoms[i].inverse) != kAtomCount - 1 - i) return false;
  }
  return true;
}
static_assert(table_is_consistent(), "the inverse of atom i must be atom 12 - i");

// The atom at lattice place (p, q), or -1 where no atom lives (A- would not precede A+).
constexpr int atom_at(int p, int q) {
  for (int i = 0; i < kAtomCount; ++i) {
    if (kAtoms[i].start_place == p && kAtoms[i].end_place == q) return i;
  }
  return -1;
}

}  // namespace

const AtomInfo& info(Atom a) { return kAtoms[static_cast<int>(a)]; }

std::string_view to_string(Atom a) { return info(a).short_name; }

std::string_view to_string(Endpoint e) {
  static constexpr std::array<std::string_view, 4> kNames{"A-", "A+", "B-", "B+"};
  return kNames[static_cast<std::size_t>(e)];
}

std::optional<Atom> atom_named(std::string_view name) {
  if (name == "a") return Atom::bi;
  // The short names, which a file mostly uses, by their characters first: a
  // view's comparison is a call.
  if (name.size() <= 2) {
    for (int i = 0; i < kAtomCount; ++i) {
      const std::string_view s = kAtoms[i].short_name;
      if (s.size() == name.size() && s[0] == name[0] && (s.size() == 1 || s[1] == name[1]))
        return static_cast<Atom>(i);
    }
  }
  for (int i = 0; i < kAtomCount; ++i) {
    if (kAtoms[i].short_name == name || kAtoms[i].long_name == name) return static_cast<Atom>(i);
  }
  return std::nullopt;
}

Atom Relation::atom() const {
  assert(is_atomic());
  return static_cast<Atom>(std::countr_zero(bits_));
}

namespace {

// The places every set of atoms spans, by its bits, and the atoms of every
// box of places (whose union is the convex closure), made at compile time and
// read in O(1) (33 KB). A set's box is its lowest atom's merged with the
// rest's, so each entry takes a few steps (inside clang's limit of constant
// evaluation).
constexpr int kPlaceCount = 5;
constexpr int box_index(int start_lo, int start_hi, int end_lo, int end_hi) {
  return ((start_lo * kPlaceCount + start_hi) * kPlaceCount + end_lo) * kPlaceCount + end_hi;
}
struct Lattice {
  std::array<Relation::Places, 1u << kAtomCount> places{};
  std::array<std::uint16_t, kPlaceCount * kPlaceCount * kPlaceCount * kPlaceCount> inside{};
};
constexpr Lattice make_lattice() {
  Lattice t;
  for (int p_lo = 0; p_lo < kPlaceCount; ++p_lo) {
    for (int p_hi = p_lo; p_hi < kPlaceCount; ++p_hi) {
      for (int q_lo = 0; q_lo < kPlaceCount; ++q_lo) {
        for (int q_hi = q_lo; q_hi < kPlaceCount; ++q_hi) {
          unsigned bits = 0;
          for (int p = p_lo; p <= p_hi; ++p) {
            for (int q = q_lo; q <= q_hi; ++q) {
              if (const int i = atom_at(p, q); i >= 0) bits |= 1u << i;
            }
          }
          t.inside[box_index(p_lo, p_hi, q_lo, q_hi)] = static_cast<std::uint16_t>(bits);
        }
      }
    }
  }
  t.places[0] = {4, 0, 4, 0};
  for (unsigned bits = 1; bits < t.places.size(); ++bits) {
    const AtomInfo& low = kAtoms[std::countr_zero(bits)];
    Relation::Places x{low.start_place, low.start_place, low.end_place, low.end_place};
    if (const unsigned rest = bits & (bits - 1); rest != 0) {
      const Relation::Places& r = t.places[rest];
      x = {std::min(x.start_lo, r.start_lo), std::max(x.start_hi, r.start_hi),
           std::min(x.end_lo, r.end_lo), std::max(x.end_hi, r.end_hi)};
    }
    t.places[bits] = x;
  }
  return t;
}
constexpr Lattice kLattice = make_lattice();

}  // namespace

Relation::Places Relation::places() const { return kLattice.places[bits_]; }

Relation Relation::convex_closure() const {
  const Places x = places();
  return from_bits(kLattice.inside[box_index(x.start_lo, x.start_hi, x.end_lo, x.end_hi)]);
}

bool Relation::is_convex() const { return !empty() && convex_closure() == *this; }

namespace {

// Whether some `k` of `pieces[from..]` cover `left`; the chosen ones in `out`.
bool cover_with(std::uint16_t left, const std::vector<std::uint16_t>& pieces, std::size_t from,
                int k, std::vector<std::uint16_t>& out) {
  if (left == 0) return true;
  if (k == 0) return false;
  // The least atom still uncovered must be in some chosen piece: try only those,
  // so each cover is met once.
  const std::uint16_t low = static_cast<std::uint16_t>(left & (0u - left));
  for (std::size_t i = from; i < pieces.size(); ++i) {
    if (!(pieces[i] & low)) continue;
    out.push_back(pieces[i]);
    if (cover_with(static_cast<std::uint16_t>(left & ~pieces[i]), pieces, 0, k - 1, out))
      return true;
    out.pop_back();
  }
  return false;
}

}  // namespace

std::vector<Relation> Relation::convex_cover() const {
  if (empty()) return {};
  if (is_convex()) return {*this};
  // The maximal convex relations inside this one (at most 2^13 subsets to look at).
  std::vector<std::uint16_t> convex;
  for (std::uint16_t sub = bits_;; sub = static_cast<std::uint16_t>((sub - 1) & bits_)) {
    if (sub != 0 && from_bits(sub).is_convex()) convex.push_back(sub);
    if (sub == 0) break;
  }
  std::vector<std::uint16_t> maximal;
  for (std::uint16_t c : convex) {
    const bool inside_other = std::any_of(convex.begin(), convex.end(),
                                          [&](std::uint16_t o) { return o != c && (o & c) == c; });
    if (!inside_other) maximal.push_back(c);
  }
  std::sort(maximal.begin(), maximal.end());
  std::vector<std::uint16_t> chosen;
  for (int k = 2; !cover_with(bits_, maximal, 0, k, chosen); ++k) chosen.clear();
  std::vector<Relation> out;
  for (std::uint16_t c : chosen) out.push_back(from_bits(c));
  std::sort(out.begin(), out.end(), [](Relation x, Relation y) {
    return std::countr_zero(x.bits()) < std::countr_zero(y.bits()) ||
           (std::countr_zero(x.bits()) == std::countr_zero(y.bits()) && x.bits() < y.bits());
  });
  return out;
}

namespace {

// Where a point of rank x lies against an interval of ranks [lo, hi], as a
// place of Ligozat's lattice.
constexpr int place_of(int x, int lo, int hi) {
  return x < lo ? 0 : x == lo ? 1 : x < hi ? 2 : x == hi ? 3 : 4;
}

// The composition of sets, by halves of the second operand: `low[a][s & 127] |
// high[a][s >> 7]` is atom a composed with the set s.
struct CompositionTable {
  std::array<std::array<std::uint16_t, 128>, kAtomCount> low{};
  std::array<std::array<std::uint16_t, 64>, kAtomCount> high{};

  CompositionTable() {
    // Atom by atom, from every placement of the six endpoints of A, B and C on
    // ranks 0..5 (which reaches every order of them, ties included).
    std::array<std::array<std::uint16_t, kAtomCount>, kAtomCount> atoms{};
    std::array<int, 6> r{};
    for (int code = 0; code < 6 * 6 * 6 * 6 * 6 * 6; ++code) {
      for (int i = 0, c = code; i < 6; ++i, c /= 6) r[i] = c % 6;
      if (r[0] >= r[1] || r[2] >= r[3] || r[4] >= r[5]) continue;
      auto atom = [&](int x, int y) {
        return atom_at(place_of(r[x], r[y], r[y + 1]), place_of(r[x + 1], r[y], r[y + 1]));
      };
      const int ab = atom(0, 2), bc = atom(2, 4), ac = atom(0, 4);
      assert(ab >= 0 && bc >= 0 && ac >= 0);
      atoms[ab][bc] = static_cast<std::uint16_t>(atoms[ab][bc] | (1u << ac));
    }
    for (int a = 0; a < kAtomCount; ++a) {
      for (int s = 0; s < 128; ++s) {
        for (int b = 0; b < 7; ++b) {
          if (s >> b & 1) low[a][s] = static_cast<std::uint16_t>(low[a][s] | atoms[a][b]);
        }
      }
      for (int s = 0; s < 64; ++s) {
        for (int b = 0; b < 6; ++b) {
          if (s >> b & 1) high[a][s] = static_cast<std::uint16_t>(high[a][s] | atoms[a][b + 7]);
        }
      }
    }
  }
};

}  // namespace

Relation compose(Relation r, Relation s) {
  static const CompositionTable table;  // immutable once built (thread-safe static)
  // One table row per atom of the left operand: by (r ; s) = (s^-1 ; r^-1)^-1,
  // loop over the smaller one.
  if (s.size() < r.size()) return compose(s.inverse(), r.inverse()).inverse();
  const unsigned lo = s.bits() & 127u, hi = s.bits() >> 7;
  std::uint16_t out = 0;
  for (std::uint16_t left = r.bits(); left != 0;
       left = static_cast<std::uint16_t>(left & (left - 1))) {
    const int a = std::countr_zero(left);
    out = static_cast<std::uint16_t>(out | table.low[a][lo] | table.high[a][hi]);
  }
  return Relation::from_bits(out);
}

std::string Relation::to_string() const {
  if (is_universal()) return "*";
  if (is_atomic()) return std::string(kAtoms[static_cast<int>(atom())].short_name);
  std::string s = "{";
  for (int i = 0; i < kAtomCount; ++i) {
    if (!contains(static_cast<Atom>(i))) continue;
    if (s.size() > 1) s += ',';
    s += kAtoms[i].short_name;
  }
  return s + "}";
}

}  // namespace araplus
