// SPDX-License-Identifier: MIT
#include "araplus/reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <forward_list>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "araplus/names.h"

namespace araplus {
namespace {

// A view into its line, or, for a word with the UTF-8 infinity spelled out,
// into its lexer's copy: tokens live no longer than the line's parser.
struct Token {
  enum Kind { word, punct, end } kind = end;
  std::string_view text;    // a word, or the one punctuation character
  std::int64_t column = 0;  // 1-based, in characters
};

// Thrown inside one line; the reader turns it into a Diagnostic and goes on with
// the next line.
struct LineError {
  std::int64_t column;
  std::string message;
};

// ASCII only, whatever the C locale says (the format is ASCII outside comments).
constexpr bool is_ascii_alnum(unsigned char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

// What the lexer makes of each byte, looked up once.
enum ByteClass : unsigned char { kOther, kWord, kPunct, kBlank };
constexpr std::array<ByteClass, 256> kByteClass = [] {
  std::array<ByteClass, 256> t{};
  for (int c = 0; c < 256; ++c) {
    if (is_ascii_alnum(static_cast<unsigned char>(c))) t[c] = kWord;
  }
  for (const char c : std::string_view("_.-+")) t[static_cast<unsigned char>(c)] = kWord;
  for (const char c : std::string_view("<>{}[](),*")) t[static_cast<unsigned char>(c)] = kPunct;
  for (const char c : std::string_view(" \t\r")) t[static_cast<unsigned char>(c)] = kBlank;
  return t;
}();

bool is_word_byte(unsigned char c) { return kByteClass[c] == kWord; }

// The length of the well-formed UTF-8 sequence at the start of `s` (2 to 4
// bytes, no overlong forms, no surrogates), or 0.
std::size_t utf8_length(std::string_view s, char32_t* code) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  char32_t v = 0;
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2, v = c & 0x1f;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3, v = c & 0x0f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4, v = c & 0x07;
  } else {
    return 0;
  }
  if (s.size() < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xc0) != 0x80) return 0;
    v = (v << 6) | (b(k) & 0x3f);
  }
  if ((n == 3 && v < 0x800) || (n == 4 && (v < 0x10000 || v > 0x10ffff)) ||
      (v >= 0xd800 && v <= 0xdfff)) {
    return 0;
  }
  *code = v;
  return n;
}

// What the lexer says about a character it cannot use, at the start of `rest`.
std::string describe_stray(std::string_view rest) {
  const unsigned char c = static_cast<unsigned char>(rest[0]);
  if (c >= 0x20 && c < 0x7f)
    return std::string("unexpected character '") + static_cast<char>(c) + "'";
  if (c < 0x80) return fmt::format("unexpected control byte 0x{:02x}", c);
  char32_t code = 0;
  if (const std::size_t n = utf8_length(rest, &code)) {
    return fmt::format("unexpected character '{}' (U+{:04X})", rest.substr(0, n),
                       static_cast<unsigned>(code));
  }
  return fmt::format("invalid UTF-8 byte 0x{:02x}", c);
}

// A token's text as a message shows it: long words are cut.
std::string clip(std::string_view text) {
  constexpr std::size_t kMax = 40;
  if (text.size() <= kMax) return std::string(text);
  std::size_t cut = kMax - 8;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xc0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + "...(" + std::to_string(text.size()) + " characters)";
}

// The tokens of one line, one at a time, so that a hostile line costs no more
// than the statement it starts. The UTF-8 brackets and infinity copied from the
// paper's PDF become their ASCII forms.
class Lexer {
 public:
  explicit Lexer(std::string_view line) : line_(line) {}

  // The next token (`end` at the end of the line or at a comment). Throws
  // LineError at a character that starts no token.
  Token next() {
    while (i_ < line_.size()) {
      const unsigned char c = byte(i_);
      switch (kByteClass[c]) {
        case kBlank: {  // a run of blanks at once (ASCII: a byte a column)
          std::size_t i = i_ + 1;
          while (i < line_.size() && kByteClass[byte(i)] == kBlank) ++i;
          column_ += static_cast<std::int64_t>(i - i_);
          i_ = i;
          continue;
        }
        case kPunct:
          return symbol(std::string_view(line_.data() + i_, 1), 1);
        case kWord:
          return word();
        case kOther:
          if (c == '#') return end();
          return other(c);
      }
    }
    return end();
  }

  // The bytes not lexed yet.
  std::string_view rest() const { return line_.substr(i_); }
  // Past `n` bytes of `rest()` that are ASCII and one token or more.
  void skip(std::size_t n) { i_ += n, column_ += static_cast<std::int64_t>(n); }

 private:
  unsigned char byte(std::size_t k) const { return static_cast<unsigned char>(line_[k]); }
  bool at(std::string_view s) const { return line_.compare(i_, s.size(), s) == 0; }

  Token end() const { return {Token::end, "", column_}; }

  // A UTF-8 form or a stray byte: apart, as spelled_word.
  [[gnu::noinline]] Token other(unsigned char c) {
    // The UTF-8 forms all start with 0xe2.
    if (c == 0xe2) {
      if (at("\u27e8") || at("\u2329")) return symbol("<", 3);
      if (at("\u27e9") || at("\u232a")) return symbol(">", 3);
      if (at("\u221e")) return word();
    }
    throw LineError{column_, describe_stray(line_.substr(i_))};
  }

  Token symbol(std::string_view text, std::size_t bytes) {
    Token t{Token::punct, text, column_};
    i_ += bytes, ++column_;
    return t;
  }

  // Past a run of word bytes (ASCII: a byte a column).
  void skip_word_bytes() {
    // In locals: a char read may alias a member, as the compiler sees it, so a
    // member index would be stored before every byte read.
    const char* const bytes = line_.data();
    const std::size_t size = line_.size();
    std::size_t i = i_;
    while (i < size && is_word_byte(static_cast<unsigned char>(bytes[i]))) ++i;
    column_ += static_cast<std::int64_t>(i - i_);
    i_ = i;
  }
  bool at_infinity() const { return i_ < line_.size() && byte(i_) == 0xe2 && at("\u221e"); }

  Token word() {
    const std::int64_t column = column_;
    const std::size_t from = i_;
    skip_word_bytes();
    if (at_infinity()) return spelled_word(from, column);
    return {Token::word, std::string_view(line_.data() + from, i_ - from), column};
  }

  // The rest of the word that started at `from`, at an infinity: a copy, with
  // each infinity as "inf". Apart (and rare), so the common path saves few
  // registers.
  [[gnu::noinline]] Token spelled_word(std::size_t from, std::int64_t column) {
    std::string& spelled = spelled_.emplace_front();
    std::size_t run = from;  // start of the bytes not yet copied
    do {
      spelled.append(line_.substr(run, i_ - run)).append("inf");
      i_ += 3, ++column_;
      run = i_;
      skip_word_bytes();
    } while (at_infinity());
    spelled.append(line_.substr(run, i_ - run));
    return {Token::word, spelled, column};
  }

  std::string_view line_;
  std::forward_list<std::string> spelled_;  // stable, and empty costs nothing: tokens view them
  std::size_t i_ = 0;
  std::int64_t column_ = 1;
};

// ASCII, not std::isalnum: a word holds only the lexer's word bytes, and the
// locale's calls cost more than the whole test.
constexpr bool is_ascii_alpha(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

// A number of at most 9 digits, as parse_fixed reads it, without its general
// path: most of a scene's bounds are such numbers.
std::optional<Fixed> whole_number(std::string_view w) {
  if (w.empty() || w.size() > 9) return std::nullopt;
  std::int64_t n = 0;
  for (const char c : w) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + (c - '0');
  }
  return Fixed::from_millionths(n * 1'000'000);
}

// `inf`, `+inf` or `-inf`.
bool is_infinity(std::string_view w) {
  if (w.size() == 4 && (w[0] == '+' || w[0] == '-')) w.remove_prefix(1);
  return w.size() == 3 && w[0] == 'i' && w[1] == 'n' && w[2] == 'f';
}

bool is_name(std::string_view w) {
  if (w.empty() || !(is_ascii_alpha(static_cast<unsigned char>(w[0])) || w[0] == '_')) return false;
  for (char c : w) {  // the word bytes but '+': letters, digits, '_', '.', '-'
    if (kByteClass[static_cast<unsigned char>(c)] != kWord || c == '+') return false;
  }
  return true;
}

std::string shown(const Token& t) {
  if (t.kind == Token::end) return "end of line";
  std::string s(1, '\'');  // appended, not `"'" + ...`: GCC 12 warns wrongly on that
  s += clip(t.text);
  s += '\'';
  return s;
}

constexpr const char* kAtomList = "b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq";

// The disjuncts one constraint may have, so that a line cannot multiply out
// into unbounded memory (the contract's Limits).
constexpr std::size_t kMaxDisjuncts = 4096;

// Room made at once for the names of an `objects` line, or for the constraints
// of a text, at most: a hint, not a limit, so a hostile input reserves little.
constexpr std::size_t kNamesReservedAtMost = 1024;
constexpr std::size_t kConstraintsReservedAtMost = 256;

// The parser of one line.
class LineParser {
 public:
  LineParser(std::string_view line, int dimensions) : lexer_(line), dims_(dimensions) {}

  // The current token, lexed when first looked at, so that an error in an
  // earlier token is reported before a stray byte after it.
  const Token& peek() {
    if (!lexed_) current_ = lexer_.next(), lexed_ = true;
    return current_;
  }
  // The current token; the one after it becomes current. At the end, stays there.
  Token next() {
    peek();
    if (current_.kind != Token::end) lexed_ = false;
    return current_;
  }
  // Inlined: most calls find the token lexed already.
  [[gnu::always_inline]] bool at_punct(char c) {
    const Token& t = peek();
    return t.kind == Token::punct && t.text[0] == c;
  }
  // The bytes after the current token (after the last one given, if none is current).
  std::string_view rest() const { return lexer_.rest(); }
  [[noreturn]] void fail(const Token& t, std::string message) const {
    throw LineError{t.column, std::move(message)};
  }
  void expect(char c, const std::string& after) {
    if (!at_punct(c))
      fail(peek(), "expected '" + std::string(1, c) + "' " + after + ", found " + shown(peek()));
    next();
  }
  void expect_end() {
    if (peek().kind != Token::end) fail(peek(), "expected end of line, found " + shown(peek()));
  }

  // `[l,u]`, `(l,u)`, ...; infinities are open whatever the bracket.
  Range range() {
    if (const std::optional<Range> r = plain_range()) return *r;
    const Token& open = next();  // '[' or '(', as ranges() saw
    const bool lo_open = open.text[0] == '(';
    const Token& lo_tok = next();
    const Limit lo = limit(lo_tok, lo_open);
    if (!at_punct(','))
      fail(peek(), "expected ',' after " + clip(lo_tok.text) + ", found " + shown(peek()));
    next();
    const Token& hi_tok = next();
    Limit hi;
    if (!(at_punct(']') || at_punct(')'))) {
      hi = limit(hi_tok, false);
      fail(peek(), "expected ']' or ')' after " + clip(hi_tok.text) + ", found " + shown(peek()));
    }
    hi = limit(hi_tok, next().text[0] == ')');
    const bool lo_pos_inf = lo.infinite && lo_tok.text.find('-') == std::string::npos;
    const bool hi_neg_inf = hi.infinite && hi_tok.text.find('-') != std::string::npos;
    if (lo_pos_inf || hi_neg_inf || (!lo.infinite && !hi.infinite && lo.value > hi.value)) {
      fail(lo_tok,
           "lower bound " + clip(lo_tok.text) + " is above upper bound " + clip(hi_tok.text));
    }
    Range r{lo, hi};
    if (r.empty()) fail(open, "range " + r.to_string() + " is empty");
    return r;
  }

  // The common range, `[5,20]`, `[5,inf)`: whole numbers (at most 9 digits,
  // as whole_number reads them) or an upper `inf`, nothing between the tokens,
  // and well ordered; read from the bytes after the current bracket without a
  // token each. Anything else is left as it is, to range().
  std::optional<Range> plain_range() {
    const std::string_view s = lexer_.rest();
    std::size_t k = 0;
    // A whole number at k, as whole_number reads it, into `v`; k past its digits.
    const auto number = [&](std::int64_t& v) {
      const std::size_t from = k;
      v = 0;
      for (; k < s.size() && s[k] >= '0' && s[k] <= '9'; ++k) {
        if (k - from < 9) v = v * 10 + (s[k] - '0');
      }
      return k > from && k - from <= 9;
    };
    const auto at = [&](char c) { return k < s.size() && s[k] == c; };
    std::int64_t lo_units = 0, hi_units = 0;
    if (!number(lo_units) || !at(',')) return std::nullopt;
    ++k;
    const bool hi_infinite = at('i') && s.size() - k >= 3 && s[k + 1] == 'n' && s[k + 2] == 'f';
    if (hi_infinite) {
      k += 3;
    } else if (!number(hi_units)) {
      return std::nullopt;
    }
    if (!at(']') && !at(')')) return std::nullopt;
    const Limit lo{Fixed::from_millionths(lo_units * 1'000'000), current_.text[0] == '(', false};
    const Limit hi = hi_infinite
                         ? Limit::unbounded()
                         : Limit{Fixed::from_millionths(hi_units * 1'000'000), at(')'), false};
    // Ill ordered or empty (Range::empty, for a finite lower bound, inline):
    // left to range(), which says why.
    if (!hi_infinite && (lo_units > hi_units || (lo_units == hi_units && (lo.open || hi.open)))) {
      return std::nullopt;
    }
    const Range r{lo, hi};
    lexer_.skip(k + 1);
    lexed_ = false;
    return r;
  }

  Limit limit(const Token& t, bool open) {
    if (t.kind != Token::word) fail(t, "expected a number, found " + shown(t));
    if (const auto v = whole_number(t.text)) return {*v, open, false};
    if (is_infinity(t.text)) return Limit::unbounded();
    std::string why;
    auto v = parse_fixed(t.text, &why);
    if (!v) {
      std::string lower(t.text.size() <= 4 ? t.text : "");
      for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (lower == "nan" || lower == "+nan" || lower == "-nan") {
        fail(t, "expected a number, found '" + std::string(t.text) + "': NaN is not a bound");
      }
      // parse_fixed quotes the whole text; a message shows it cut.
      if (const std::size_t at = why.find(t.text); at != std::string::npos && t.text.size() > 40) {
        why.replace(at, t.text.size(), clip(t.text));
      }
      fail(t, why);
    }
    return {*v, open, false};
  }

  // A run of ranges: all are read and counted, the first few kept (a statement
  // takes at most 2 * kMaxDimensions), so a hostile run costs no memory.
  struct Ranges {
    std::array<Range, 2 * kMaxDimensions> kept{};
    std::size_t count = 0;
    std::size_t size() const { return count; }
    bool empty() const { return count == 0; }
    const Range& operator[](std::size_t k) const { return kept[k]; }
  };
  Ranges ranges() {
    Ranges rs;
    while (at_punct('[') || at_punct('(')) {
      const Range r = range();
      if (rs.count < rs.kept.size()) rs.kept[rs.count] = r;
      ++rs.count;
    }
    return rs;
  }

  Atom atom_name(const Token& t) {
    if (t.kind == Token::word) {
      if (auto a = atom_named(t.text)) return *a;
      fail(t, "unknown relation " + shown(t) + "; expected one of " + kAtomList +
                  ", a set {...} or *");
    }
    fail(t, std::string("expected a relation (one of ") + kAtomList + "), found " + shown(t));
  }

  // The convex relations on one axis whose disjunction the text says: one for
  // `*`, an atom or a convex set (the paper's kind), more for a set that is not
  // convex (its convex cover) or holds bounded atoms (each its own).
  using Alternatives = std::vector<AxisRelation>;

  // An atom with optional bounds: `b`, `b[10,15]`, `d[5,inf)[5,20]`.
  AxisRelation atom_relation() {
    const Token name = next();
    const Atom a = atom_name(name);
    const Token first_bound = peek();
    // The ranges straight into the slots, as ranges() reads them: all counted,
    // the first few kept.
    AxisRelation ar = AxisRelation::of(a);
    std::size_t count = 0;
    while (at_punct('[') || at_punct('(')) {
      const Range r = range();
      if (count < ar.slots.size()) ar.slots[count] = r;
      ++count;
    }
    if (count == 0) return ar;
    const int slots = info(a).slot_count;
    if (static_cast<int>(count) != slots) {
      fail(first_bound,
           "relation " + std::string(name.text) + " takes " +
               (slots == 0 ? std::string("no bounds")
                           : std::to_string(slots) + (slots == 1 ? " bound" : " bounds")) +
               ", found " + std::to_string(count));
    }
    ar.bounded = true;
    return ar;
  }

  // `*`, `{b,m,o}`, `{b[2,inf), bi[2,inf)}`, or an atom with optional bounds.
  // Into `out`, which is cleared first.
  void axis_relation(Alternatives& out) {
    out.clear();
    if (at_punct('*')) {
      next();
      if (at_punct('[') || at_punct('(')) {
        fail(peek(),
             "bounds on the universal relation * are not allowed; bounds go on a single atomic "
             "relation");
      }
      out.push_back(AxisRelation::of(Relation::all()));
      return;
    }
    if (!at_punct('{')) {
      out.push_back(atom_relation());
      return;
    }
    const Token open = next();
    Relation plain, all;
    do {  // the bounded atoms go into `out` now, the cover of the plain ones before them at the end
      const AxisRelation ar = atom_relation();
      all = all | ar.relation;
      if (!ar.bounded) {
        plain = plain | ar.relation;
      } else if (out.size() < kMaxDisjuncts) {
        out.push_back(ar);
      } else {
        fail(open, too_many_disjuncts());
      }
    } while (at_punct(',') && (next(), true));
    expect('}', "to close the set of relations");
    if (at_punct('[') || at_punct('(')) {
      if (all.is_atomic() && out.empty()) {
        fail(peek(), "bounds on the set {" + all.to_string() + "} are not allowed; write " +
                         all.to_string() + "[...] without braces");
      }
      fail(peek(), "bounds on the disjunction " + all.to_string() +
                       " are not allowed; bounds go on a single atomic relation");
    }
    Alternatives cover;
    for (Relation piece : plain.convex_cover()) cover.push_back(AxisRelation::of(piece));
    out.insert(out.begin(), cover.begin(), cover.end());
  }

  static std::string too_many_disjuncts() {
    return "the relation has more than " + std::to_string(kMaxDisjuncts) +
           " disjuncts, the limit of a constraint";
  }

  using Axes = std::array<Alternatives, kMaxDimensions>;

  // One relation per axis, `<rx, ry>`, each with its alternatives, into `axes`
  // (a caller's buffers, reused from line to line).
  void tuple_alternatives(Axes& axes, const char* in = "the relation") {
    const Token open = next();
    for (Alternatives& a : axes) a.clear();
    Alternatives extra;  // an axis past the last is read, then refused
    int n = 0;
    for (;;) {
      axis_relation(n < kMaxDimensions ? axes[n] : extra);
      ++n;
      if (at_punct(',')) {
        next();
        continue;
      }
      if (at_punct('>')) break;
      fail(peek(), std::string("expected ',' or '>' in ") + in + ", found " + shown(peek()));
    }
    next();
    check_axes(n, open);
  }

  // Every choice of one alternative per axis, into `out`: the disjuncts of a
  // relation whose axes are disjunctions (a conjunction of disjunctions,
  // multiplied out).
  void product(const Axes& axes, const Token& at, std::vector<Disjunct>& out) const {
    std::size_t count = 1;
    for (int a = 0; a < dims_; ++a) {
      count *= axes[a].size();
      if (count > kMaxDisjuncts) fail(at, too_many_disjuncts());
    }
    if (count == 1) {  // the convex kind, most relations: no strides
      out.clear();
      Disjunct& d = out.emplace_back();
      for (int a = 0; a < dims_; ++a) d[a] = axes[a][0];
      return;
    }
    out.assign(count, Disjunct{});
    std::size_t stride = count;
    for (int a = 0; a < dims_; ++a) {
      stride /= axes[a].size();
      for (std::size_t k = 0; k < count; ++k) out[k][a] = axes[a][(k / stride) % axes[a].size()];
    }
  }
  std::vector<Disjunct> product(const Axes& axes, const Token& at) const {
    std::vector<Disjunct> out;
    product(axes, at, out);
    return out;
  }

  // `<rx, ry>`: its disjuncts (one, of the convex kind, unless an axis is a
  // disjunction) into `out`; `axes` is room for the axes' alternatives.
  void tuple_relation(Axes& axes, std::vector<Disjunct>& out) {
    const Token open = peek();
    tuple_alternatives(axes);
    product(axes, open, out);
  }

  void check_axes(int n, const Token& at) {
    if (n != dims_) {
      fail(at, "expected " + std::to_string(dims_) +
                   (dims_ == 1 ? " axis relation" : " axis relations") + " (the network has " +
                   std::to_string(dims_) + (dims_ == 1 ? " dimension" : " dimensions") +
                   "), found " + std::to_string(n));
    }
  }

  // The paper's set-of-atoms notation, `{<b,o>, <m,o>}`; in 1-D also `{b, m}`.
  // A set of plain atoms that is a product of one relation per axis is that
  // product (a convex relation when each axis is, as before); any other set is
  // the disjunction of its elements, with elements that differ on one axis
  // merged where their union there is convex.
  void set_relation(std::vector<Disjunct>& out) {
    const Token open = next();
    std::vector<Axes> elements;
    bool plain_atoms = true;  // every element a tuple of atoms without bounds
    std::set<std::array<int, kMaxDimensions>> seen;
    do {
      Axes element{};
      if (at_punct('<')) {
        tuple_alternatives(element, "the atom");
      } else if (dims_ == 1) {
        element[0] = {atom_relation()};
      } else {
        fail(peek(), "expected '<' to start an atom of the set, found " + shown(peek()));
      }
      bool plain = true;
      std::array<int, kMaxDimensions> tuple{};
      for (int a = 0; a < dims_; ++a) {
        plain = plain && element[a].size() == 1 && !element[a][0].bounded &&
                element[a][0].relation.is_atomic();
        if (plain) tuple[a] = static_cast<int>(element[a][0].relation.atom());
      }
      plain_atoms = plain_atoms && plain;
      if (plain && !seen.insert(tuple).second) continue;  // a repeated atom costs nothing
      if (elements.size() >= kMaxDisjuncts) fail(open, too_many_disjuncts());
      elements.push_back(std::move(element));
    } while (at_punct(',') && (next(), true));
    expect('}', "to close the set of atoms");
    if (plain_atoms) {
      std::set<std::array<int, kMaxDimensions>> tuples;
      std::array<Relation, kMaxDimensions> per_axis{};
      for (const auto& e : elements) {
        std::array<int, kMaxDimensions> tuple{};
        for (int a = 0; a < dims_; ++a) {
          tuple[a] = static_cast<int>(e[a][0].relation.atom());
          per_axis[a] = per_axis[a] | e[a][0].relation;
        }
        tuples.insert(tuple);
      }
      std::size_t product_size = 1;
      for (int a = 0; a < dims_; ++a) product_size *= static_cast<std::size_t>(per_axis[a].size());
      if (tuples.size() == product_size) {
        Axes axes{};
        for (int a = 0; a < dims_; ++a) {
          for (Relation piece : per_axis[a].convex_cover())
            axes[a].push_back(AxisRelation::of(piece));
        }
        product(axes, open, out);
        return;
      }
    }
    out.clear();
    for (const auto& e : elements) {
      for (Disjunct& d : product(e, open)) {
        if (std::none_of(out.begin(), out.end(), [&](const Disjunct& o) { return same(o, d); })) {
          if (out.size() >= kMaxDisjuncts) fail(open, too_many_disjuncts());
          out.push_back(std::move(d));
        }
      }
    }
    merge(out);
  }

  bool same(const Disjunct& x, const Disjunct& y) const {
    for (int a = 0; a < dims_; ++a) {
      const AxisRelation &p = x[a], &q = y[a];
      if (p.relation != q.relation || p.bounded != q.bounded) return false;
      if (p.bounded) {
        for (int k = 0; k < info(p.relation.atom()).slot_count; ++k) {
          if (!(p.slots[k] == q.slots[k])) return false;
        }
      }
    }
    return true;
  }

  // Merges disjuncts without bounds that differ on one axis only, where their
  // union on that axis is convex; drops one inside another. Few disjuncts only:
  // the merge is cubic, and a cover need not be the least to be exact.
  void merge(std::vector<Disjunct>& ds) const {
    constexpr std::size_t kMergeAtMost = 64;
    if (ds.size() > kMergeAtMost) return;
    const auto plain = [&](const Disjunct& d) {
      for (int a = 0; a < dims_; ++a) {
        if (d[a].bounded) return false;
      }
      return true;
    };
    for (bool merged = true; merged;) {
      merged = false;
      for (std::size_t i = 0; i < ds.size() && !merged; ++i) {
        for (std::size_t j = 0; j < ds.size() && !merged; ++j) {
          if (i == j || !plain(ds[i]) || !plain(ds[j])) continue;
          int differ = 0, axis = 0;
          bool inside = true;  // ds[j] inside ds[i]
          for (int a = 0; a < dims_; ++a) {
            const Relation ri = ds[i][a].relation, rj = ds[j][a].relation;
            if (ri != rj) ++differ, axis = a;
            inside = inside && (ri & rj) == rj;
          }
          if (inside) {
            ds.erase(ds.begin() + static_cast<std::ptrdiff_t>(j));
            merged = true;
          } else if (differ == 1 && (ds[i][axis].relation | ds[j][axis].relation).is_convex()) {
            ds[i][axis].relation = ds[i][axis].relation | ds[j][axis].relation;
            ds.erase(ds.begin() + static_cast<std::ptrdiff_t>(j));
            merged = true;
          }
        }
      }
    }
  }

  // `apart` or `apart[d]`, after the keyword: on some axis one box is before the
  // other or meets it (`apart`), or before it by a gap of at least d.
  void apart(std::vector<Disjunct>& out) {
    std::optional<Fixed> gap;
    if (at_punct('[') || at_punct('(')) {
      if (!at_punct('[')) fail(peek(), "expected '[' to give the gap of apart, found '('");
      next();
      const Token t = next();
      const Limit l = limit(t, false);
      if (l.infinite || l.value < Fixed()) {
        fail(t, "the gap of apart must be a number, at least 0, found " + shown(t));
      }
      expect(']', "after the gap of apart");
      gap = l.value;
    }
    out.clear();
    for (int a = 0; a < dims_; ++a) {
      for (Atom side : {Atom::b, Atom::bi}) {
        Disjunct d{};
        for (int o = 0; o < dims_; ++o) d[o] = AxisRelation::of(Relation::all());
        if (gap) {
          d[a] = AxisRelation::atom(side, {Range{Limit{*gap, false, false}, Limit::unbounded()}});
        } else {
          d[a] = AxisRelation::of(side == Atom::b ? Relation(Atom::b) | Relation(Atom::m)
                                                  : Relation(Atom::mi) | Relation(Atom::bi));
        }
        out.push_back(d);
      }
    }
  }

  std::array<Range, kMaxDimensions> take(const Ranges& rs, std::size_t from) const {
    std::array<Range, kMaxDimensions> out{};
    for (int a = 0; a < dims_; ++a) out[a] = rs[from + a];
    return out;
  }

  Ranges counted(const Token& keyword, std::size_t want) {
    const Token first = peek();
    Ranges rs = ranges();
    if (rs.size() != want) {
      fail(rs.empty() ? first : keyword,
           std::string(keyword.text) + " takes " + std::to_string(want) +
               (want == 1 ? " range in " : " ranges in ") + std::to_string(dims_) +
               (dims_ == 1 ? " dimension" : " dimensions") + ", found " +
               std::to_string(rs.size()));
    }
    return rs;
  }

  Lexer lexer_;
  Token current_;
  bool lexed_ = false;
  int dims_;
};

// A limit passed inside a line: reported there, and the read stops.
struct LimitError {
  std::int64_t column;
  std::string message;
};

// Thrown once the read must stop (a limit passed, too many errors); the
// diagnostics are already recorded.
struct Stop {};

// `1 object`, `2 objects`.
std::string counted(std::uint64_t n, std::string_view what) {
  return std::to_string(n) + " " + std::string(what) + (n == 1 ? "" : "s");
}

constexpr std::string_view kByteOrderMark = "\xef\xbb\xbf";

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

bool is_axis_name(std::string_view w) {
  if (w.empty() || !((w[0] >= 'a' && w[0] <= 'z') || (w[0] >= 'A' && w[0] <= 'Z'))) return false;
  for (char c : w) {
    if (!(is_ascii_alnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Whether a line that starts with the keyword W (`objects`, `axis`) is W's
// statement: `W fixed`, `W Size[...]` and `W At[...]` name an object called W,
// as they did before these statements existed.
bool is_keyword_statement(LineParser p) {
  const Token second = p.next();
  if (second.kind != Token::word) return false;
  if (second.text == "fixed") return p.peek().kind != Token::end;
  if (second.text == "Size" || second.text == "At") return !(p.at_punct('[') || p.at_punct('('));
  return true;
}

// The statements of a problem, one line at a time: what each line says goes
// into the Problem, what is wrong with it into the diagnostics.
class Reader {
 public:
  // `file` outlives the reader.
  Reader(std::string_view file, const ReadOptions& options) : file_(file), options_(options) {}

  // Line `number` (without its newline).
  void line(std::int64_t number, std::string_view text) {
    if (number == 1 && text.starts_with(kByteOrderMark)) text.remove_prefix(kByteOrderMark.size());
    // Blank and comment lines, quickly: a file of them costs little more than a scan.
    // By the byte table: find_first_not_of looks each byte up in its set with a call.
    std::size_t start = 0;
    while (start < text.size() && kByteClass[static_cast<unsigned char>(text[start])] == kBlank)
      ++start;
    if (start == text.size() || text[start] == '#') return;
    try {
      statement(text, number);
    } catch (const LineError& e) {
      if (errors_.size() >= options_.limits.errors) {
        refuse(number, e.column,
               "more than " + counted(options_.limits.errors, "error") +
                   "; the rest of the input is not read");
      }
      errors_.push_back({std::string(file_), number, e.column, e.message});
    } catch (const LimitError& e) {
      refuse(number, e.column, e.message);
    }
  }

  // Room for `n` constraints, as many as a text's statement lines at most: the
  // vector grows once, not a doubling at a time with every constraint moved.
  void expect_constraints(std::size_t n) {
    problem_.constraints.reserve(std::min(n, kConstraintsReservedAtMost));
  }

  // Records an error at that place and stops the read.
  [[noreturn]] void refuse(std::int64_t number, std::int64_t column, std::string message) {
    errors_.push_back({std::string(file_), number, column, std::move(message)});
    stopped_ = true;
    throw Stop{};
  }

  // The problem, with its warnings; or ParseError with every error (and with
  // `strict`, every warning as an error), in order.
  Problem finish() {
    const bool warn = !stopped_ && (errors_.empty() || options_.strict);
    std::vector<Diagnostic> warnings = warn ? name_warnings() : std::vector<Diagnostic>{};
    if (options_.strict && !warnings.empty()) {
      for (Diagnostic& w : warnings) w.severity = Severity::error;
      std::vector<Diagnostic> all;
      all.reserve(errors_.size() + warnings.size());
      std::merge(std::make_move_iterator(errors_.begin()), std::make_move_iterator(errors_.end()),
                 std::make_move_iterator(warnings.begin()), std::make_move_iterator(warnings.end()),
                 std::back_inserter(all), [](const Diagnostic& a, const Diagnostic& b) {
                   return std::pair(a.line, a.column) < std::pair(b.line, b.column);
                 });
      // The error limit holds for the warnings made errors too.
      if (all.size() > options_.limits.errors) {
        const Diagnostic past = all[options_.limits.errors];
        all.resize(options_.limits.errors);
        all.push_back({std::string(file_), past.line, past.column,
                       "more than " + counted(options_.limits.errors, "error") +
                           "; the rest of the input is not read"});
      }
      errors_ = std::move(all);
    }
    if (!errors_.empty()) throw ParseError(std::move(errors_));
    problem_.warnings = std::move(warnings);
    return std::move(problem_);
  }

 private:
  // Where an object was first named (or declared), and how often it is named.
  struct Use {
    std::int64_t line = 0;
    std::int64_t column = 0;
    std::uint64_t count = 0;
  };

  // The object named by `t`: declared now if new, unless an `objects` statement
  // declared them all.
  ObjectId object(const Token& t, std::int64_t number) {
    if (t.kind != Token::word || !is_name(t.text)) {
      throw LineError{t.column, "expected an object name, found " + shown(t)};
    }
    if (const std::uint32_t i = find(t.text); i != detail::NameTable::kNone) {
      ++uses_[i].count;
      return problem_.id(i);
    }
    if (objects_first_line_ != 0) {
      throw LineError{
          t.column, "object '" + clip(t.text) + "' is not declared in the " + objects_statements()};
    }
    return declare(std::string(t.text), t.column, number);
  }

  // The index of `name` in `names`, or kNone; `table` indexes them once they
  // are more than kComparedAtMost. A few names are compared one by one:
  // cheaper than hashing the name.
  static constexpr std::size_t kComparedAtMost = 8;
  // Byte by byte: names are short, and most differ in their first bytes.
  static bool same_text(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k] != b[k]) return false;
    }
    return true;
  }
  static std::uint32_t index_of(std::string_view name, const std::vector<std::string>& names,
                                const detail::NameTable& table) {
    if (names.size() > kComparedAtMost) return table.find(name, names);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (same_text(names[i], name)) return static_cast<std::uint32_t>(i);
    }
    return detail::NameTable::kNone;
  }
  // Records in `table` that `name` is about to be `names.back()`, as index_of
  // finds it: a table only once there are more than a few names.
  static void index(detail::NameTable& table, const std::vector<std::string>& names,
                    std::string_view name) {
    if (names.size() == kComparedAtMost) {  // from now on, found by the table
      for (std::size_t k = 0; k < names.size(); ++k)
        table.insert(names[k], static_cast<std::uint32_t>(k));
    }
    if (names.size() >= kComparedAtMost)
      table.insert(name, static_cast<std::uint32_t>(names.size()));
  }
  // The index of the object called `name`, or kNone.
  std::uint32_t find(std::string_view name) const { return index_of(name, problem_.names, index_); }

  ObjectId declare(std::string name, std::int64_t column, std::int64_t number) {
    if (problem_.names.size() >= options_.limits.objects) {
      throw LimitError{column, "more than " + counted(options_.limits.objects, "object") +
                                   ", the limit of a problem"};
    }
    index(index_, problem_.names, name);
    problem_.names.push_back(std::move(name));
    problem_.fixed.push_back(false);
    uses_.push_back({number, column, objects_first_line_ == 0 ? 1u : 0u});
    return problem_.id(problem_.names.size() - 1);
  }

  // "objects statement at line 2", or "... statements at lines 2 to 4".
  std::string objects_statements() const {
    if (objects_first_line_ == objects_last_line_)
      return "objects statement at line " + std::to_string(objects_first_line_);
    return "objects statements at lines " + std::to_string(objects_first_line_) + " to " +
           std::to_string(objects_last_line_);
  }

  template <typename What>
  void add(const What& what, const Token& first, std::int64_t number, std::string_view line) {
    if (problem_.constraints.size() + problem_.disjunctions.size() >= options_.limits.constraints) {
      throw LimitError{first.column, "more than " +
                                         counted(options_.limits.constraints, "constraint") +
                                         ", the limit of a problem"};
    }
    problem_.constraints.push_back(
        {what, SourceLocation{std::string(file_), number, first.column, trimmed(line)}});
  }

  void statement(std::string_view line, std::int64_t number) {
    LineParser p(line, problem_.dimensions);
    if (p.peek().kind == Token::end) return;
    const Token first = p.next();
    if (first.kind == Token::word && first.text == "dimensions" && p.peek().kind == Token::word &&
        !is_name(p.peek().text)) {
      const Token n = p.next();
      if (seen_statement_)
        throw LineError{first.column, "'dimensions' must be the first statement"};
      if (n.text != "1" && n.text != "2" && n.text != "3") {
        throw LineError{n.column, "expected 1, 2 or 3 dimensions, found " + shown(n)};
      }
      p.expect_end();
      problem_.dimensions = n.text[0] - '0';
      seen_statement_ = true;
      return;
    }
    seen_statement_ = true;
    if (first.kind == Token::word && (first.text == "objects" || first.text == "axis") &&
        is_keyword_statement(p)) {
      if (seen_body_) {
        throw LineError{first.column, "'" + std::string(first.text) +
                                          "' must come before the first constraint or 'fixed'"};
      }
      if (first.text == "objects") {
        objects_statement(p, number);
      } else {
        axis_statement(p, first, number);
      }
      return;
    }
    seen_body_ = true;
    const int dims = problem_.dimensions;
    // Declare objects only once the statement is known to be well formed.
    const Token second = p.peek();
    if (p.at_punct('<') || p.at_punct('{')) {
      if (p.at_punct('<')) {
        p.tuple_relation(axes_, disjuncts_);
      } else {
        p.set_relation(disjuncts_);
      }
      relation(p, first, number, line);
      return;
    }
    if (!is_name(first.text) || first.kind != Token::word) {
      throw LineError{first.column,
                      "expected an object name or 'dimensions', found " + shown(first)};
    }
    const Token keyword = p.next();
    if (keyword.kind == Token::word && keyword.text == "apart") {
      p.apart(disjuncts_);
      relation(p, first, number, line);
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "fixed") {
      p.expect_end();
      problem_.fixed[object(first, number).index()] = true;
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "Size") {
      const auto rs = p.counted(keyword, dims);
      p.expect_end();
      add(SizeConstraint{object(first, number), p.take(rs, 0)}, first, number, line);
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "At") {
      const auto rs = p.counted(keyword, 2 * dims);
      p.expect_end();
      add(AtConstraint{object(first, number), p.take(rs, 0), p.take(rs, dims)}, first, number,
          line);
      return;
    }
    p.fail(second, "expected a relation <...>, Size, At or fixed after " + shown(first) +
                       ", found " + shown(keyword));
  }

  // The rest of `A RELATION B`, after the relation's disjuncts (in
  // `disjuncts_`): one disjunct is a convex relation (the paper's kind), more a
  // Disjunction.
  void relation(LineParser& p, const Token& first, std::int64_t number, std::string_view line) {
    const std::vector<Disjunct>& ds = disjuncts_;
    const Token b = p.next();
    if (b.kind != Token::word || !is_name(b.text)) {
      p.fail(b, "expected an object name after the relation, found " + shown(b));
    }
    p.expect_end();
    const ObjectId oa = object(first, number), ob = object(b, number);
    if (problem_.constraints.size() + problem_.disjunctions.size() >= options_.limits.constraints) {
      throw LimitError{first.column, "more than " +
                                         counted(options_.limits.constraints, "constraint") +
                                         ", the limit of a problem"};
    }
    SourceLocation where{std::string(file_), number, first.column, trimmed(line)};
    if (ds.size() == 1) {
      problem_.constraints.push_back({BoxRelation{oa, ob, ds[0]}, std::move(where)});
    } else {
      problem_.disjunctions.push_back({oa, ob, ds, std::move(where)});  // a copy of its size
    }
  }

  // `objects A, B, C`: the objects in that order; no other name may be used.
  void objects_statement(LineParser& p, std::int64_t number) {
    // The names of this line and their columns, declared once the whole line
    // is read; compared, or past a few a table of their own, find a name given
    // twice in it.
    std::vector<std::string> names;
    std::vector<std::int64_t> columns;
    detail::NameTable here;
    for (;;) {
      Token t = p.next();
      if (t.kind != Token::word || !is_name(t.text))
        p.fail(t, "expected an object name, found " + shown(t));
      if (const std::uint32_t i = find(t.text); i != detail::NameTable::kNone) {
        p.fail(t, "object '" + clip(t.text) + "' is already declared at line " +
                      std::to_string(uses_[i].line));
      }
      if (index_of(t.text, names, here) != detail::NameTable::kNone) {
        p.fail(t, "object '" + clip(t.text) + "' is already declared at line " +
                      std::to_string(number));
      }
      if (names.empty()) {  // room for the names the commas promise, within reason
        const auto commas =
            static_cast<std::size_t>(std::count(p.rest().begin(), p.rest().end(), ','));
        names.reserve(std::min<std::size_t>(commas + 1, kNamesReservedAtMost));
        columns.reserve(names.capacity());
      }
      index(here, names, t.text);
      names.emplace_back(t.text);
      columns.push_back(t.column);
      if (p.peek().kind == Token::end) break;
      if (!p.at_punct(','))
        p.fail(p.peek(),
               "expected ',' or end of line after an object name, found " + shown(p.peek()));
      p.next();
    }
    if (objects_first_line_ == 0) objects_first_line_ = number;
    objects_last_line_ = number;
    const std::size_t room = problem_.names.size() + names.size();
    problem_.names.reserve(room);
    problem_.fixed.reserve(room);
    uses_.reserve(room);
    for (std::size_t k = 0; k < names.size(); ++k) declare(std::move(names[k]), columns[k], number);
  }

  // `axis t`: the name of a 1-D network's axis.
  void axis_statement(LineParser& p, const Token& first, std::int64_t number) {
    if (axis_line_ != 0) {
      throw LineError{first.column,
                      "'axis' is given twice (first at line " + std::to_string(axis_line_) + ")"};
    }
    if (problem_.dimensions != 1) {
      throw LineError{first.column, "'axis' names the axis of a 1-D network; this one has " +
                                        std::to_string(problem_.dimensions) +
                                        " dimensions (write 'dimensions 1' first)"};
    }
    const Token name = p.next();
    if (name.kind != Token::word || !is_axis_name(name.text)) {
      p.fail(name,
             "expected an axis name (a letter, then letters, digits or _), found " + shown(name));
    }
    p.expect_end();
    problem_.axis_names[0] = name.text;
    axis_line_ = number;
  }

  // Without an `objects` statement: a name used once, or two that differ only
  // in case, are likely slips. In order, since objects are declared in order.
  std::vector<Diagnostic> name_warnings() const {
    std::vector<Diagnostic> out;
    if (objects_first_line_ != 0) return out;
    std::unordered_map<std::string, std::size_t> by_lowercase;
    std::size_t left_out = 0;
    const Use* first_left_out = nullptr;
    for (std::size_t i = 0; i < problem_.names.size(); ++i) {
      const std::string& name = problem_.names[i];
      const auto [it, fresh] = by_lowercase.emplace(lowercase(name), i);
      std::string message;
      if (!fresh) {
        const std::size_t other = it->second;
        message = "object '" + clip(name) + "' differs only in case from '" +
                  clip(problem_.names[other]) + "' (line " + std::to_string(uses_[other].line) +
                  ")";
      } else if (uses_[i].count == 1) {
        message =
            "object '" + clip(name) + "' is used only once (a misspelt name makes a new object)";
      } else {
        continue;
      }
      if (out.size() < options_.limits.warnings) {
        out.push_back({std::string(file_), uses_[i].line, uses_[i].column, std::move(message),
                       Severity::warning});
      } else if (left_out++ == 0) {
        first_left_out = &uses_[i];
      }
    }
    if (left_out > 0) {
      out.push_back({std::string(file_), first_left_out->line, first_left_out->column,
                     counted(left_out, "more warning") + " not shown (at most " +
                         std::to_string(options_.limits.warnings) + " are reported)",
                     Severity::warning});
    }
    return out;
  }

  // std::isspace's set in the C locale, without a call a byte.
  static constexpr bool is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }
  static std::string trimmed(std::string_view line) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
    while (!line.empty() && is_space(line.front())) line.remove_prefix(1);
    return std::string(line);
  }

  std::string_view file_;  // the caller's: no copy of its own
  const ReadOptions& options_;
  // A relation's alternatives and disjuncts, kept from line to line so that
  // after the first relation one costs no allocation.
  LineParser::Axes axes_{};
  std::vector<Disjunct> disjuncts_;
  Problem problem_;
  detail::NameTable index_;  // past a few names only (index_of)
  std::vector<Use> uses_;    // by object index
  std::vector<Diagnostic> errors_;
  bool seen_statement_ = false;  // any statement: `dimensions` comes first
  bool seen_body_ = false;       // a constraint or `fixed`: `objects` and `axis` come before
  std::int64_t objects_first_line_ = 0, objects_last_line_ = 0;  // 0: no `objects` statement
  std::int64_t axis_line_ = 0;
  bool stopped_ = false;
};

// The column of byte `index` (0-based) of a line that starts with `head` then
// `more`: one per character (a UTF-8 sequence is one), a byte order mark on the
// first line not counted, as the lexer counts.
std::int64_t column_of(std::string_view head, std::string_view more, std::size_t index,
                       bool first_line) {
  std::int64_t column = 0;
  std::size_t seen = 0;
  for (std::string_view part : {head, more}) {
    for (std::size_t k = 0; k < part.size() && seen <= index; ++k, ++seen) {
      if ((static_cast<unsigned char>(part[k]) & 0xc0) != 0x80) ++column;
    }
  }
  std::string start(head.substr(0, 3));
  start += more.substr(0, 3 - start.size());
  if (first_line && index >= 3 && start == kByteOrderMark) --column;
  return std::max<std::int64_t>(column, 1);
}

// Cuts an input, however it comes in chunks, into numbered lines for a Reader,
// holding at most one unfinished line; refuses the input at the first byte
// past a file's or a line's limit. A run of empty lines is counted, not read,
// so that a file of newlines costs no more than a scan.
class LineCutter {
 public:
  LineCutter(Reader& reader, const ReadLimits& limits) : reader_(reader), limits_(limits) {}

  // The next bytes of the input. Throws Stop when a limit is passed.
  void feed(std::string_view chunk) {
    if (chunk.size() > limits_.file_bytes - total_) {
      const std::size_t allowed = static_cast<std::size_t>(limits_.file_bytes - total_);
      cut(chunk.substr(0, allowed));
      reader_.refuse(number_,
                     column_of(pending_, chunk.substr(allowed, 1), pending_.size(), number_ == 1),
                     "the input is longer than " + counted(limits_.file_bytes, "byte") +
                         ", the limit of a file");
    }
    total_ += chunk.size();
    cut(chunk);
  }

  // The end of the input: its last line, if it has no newline.
  void finish() {
    if (!pending_.empty()) reader_.line(number_, pending_);
  }

 private:
  void cut(std::string_view chunk) {
    std::size_t i = 0;
    while (i < chunk.size()) {
      if (pending_.empty()) i = skip_newlines(chunk, i);
      if (i == chunk.size()) break;
      const void* nl = std::memchr(chunk.data() + i, '\n', chunk.size() - i);
      const std::size_t stop =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - chunk.data()) : chunk.size();
      const std::string_view part = chunk.substr(i, stop - i);
      if (part.size() > limits_.line_bytes - pending_.size()) {
        reader_.refuse(number_, column_of(pending_, part, limits_.line_bytes, number_ == 1),
                       "the line is longer than " + counted(limits_.line_bytes, "byte") +
                           ", the limit of a line");
      }
      if (!nl) {
        pending_.append(part);
        break;
      }
      if (pending_.empty()) {
        reader_.line(number_, part);  // the whole line is in the chunk: no copy
      } else {
        pending_.append(part);
        reader_.line(number_, pending_);
        pending_.clear();
      }
      ++number_;
      i = stop + 1;
    }
  }

  // Past the newlines at `i` (empty lines), a word at a time.
  std::size_t skip_newlines(std::string_view s, std::size_t i) {
    const std::size_t start = i;
    constexpr std::uint64_t kNewlines = 0x0a0a0a0a0a0a0a0aULL;
    for (std::uint64_t word; i + 8 <= s.size(); i += 8) {
      std::memcpy(&word, s.data() + i, 8);
      if (word != kNewlines) break;
    }
    while (i < s.size() && s[i] == '\n') ++i;
    number_ += static_cast<std::int64_t>(i - start);
    return i;
  }

  Reader& reader_;
  const ReadLimits& limits_;
  std::string pending_;  // the start of line `number_`, whose newline is not read yet
  std::int64_t number_ = 1;
  std::uint64_t total_ = 0;
};

// Reads `in` to its end in chunks. Throws Error when reading fails.
void feed_stream(std::FILE* in, const std::string& what, LineCutter& lines) {
  // Not zeroed, and small enough to stay in cache: touching a megabyte of fresh
  // pages cost more than reading a small file.
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  const auto buffer = std::make_unique_for_overwrite<char[]>(kChunk);
  for (;;) {
    const std::size_t n = std::fread(buffer.get(), 1, kChunk, in);
    if (n > 0) lines.feed(std::string_view(buffer.get(), n));
    if (n == kChunk) continue;
    if (std::ferror(in)) {
      const int why = errno;
      if (why == EINTR) {
        std::clearerr(in);
        continue;
      }
      throw Error("cannot read " + what + ": " + std::strerror(why ? why : EIO));
    }
    if (std::feof(in)) return;
  }
}

}  // namespace

// The lines of `text` that are not blank or a comment (at most one constraint
// each), counted up to `at_most`: a long text is not scanned twice whole.
std::size_t statement_lines(std::string_view text, std::size_t at_most) {
  std::size_t n = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p != end && n < at_most) {
    while (p != end && (kByteClass[static_cast<unsigned char>(*p)] == kBlank || *p == '\n')) ++p;
    if (p == end) break;
    if (*p != '#') ++n;
    p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!p) break;
  }
  return n;
}

Problem read_problem(std::string_view text, std::string_view file, const ReadOptions& options) {
  Reader reader(file, options);
  reader.expect_constraints(statement_lines(text, kConstraintsReservedAtMost));
  LineCutter lines(reader, options.limits);
  try {
    lines.feed(text);
    lines.finish();
  } catch (const Stop&) {
  }
  return reader.finish();
}

Problem read_problem_file(const std::string& path, const ReadOptions& options) {
  const bool standard_input = path == "-";
  Reader reader(standard_input ? std::string_view("<stdin>") : std::string_view(path), options);
  LineCutter lines(reader, options.limits);
  try {
    if (standard_input) {
      std::clearerr(stdin);  // an earlier failure or end is not this read's
      errno = 0;
      feed_stream(stdin, "standard input", lines);
    } else {
      std::error_code ec;
      if (std::filesystem::is_directory(path, ec))
        throw Error("cannot read " + path + ": it is a directory");
      errno = 0;
      std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
      if (!in) throw Error("cannot read " + path + ": " + std::strerror(errno ? errno : ENOENT));
      feed_stream(in.get(), path, lines);
    }
    lines.finish();
  } catch (const Stop&) {
  }
  return reader.finish();
}

}  // namespace araplus
