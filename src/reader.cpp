// SPDX-License-Identifier: MIT
#include "araplus/reader.h"

#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <unordered_map>

namespace araplus {
namespace {

struct Token {
  enum Kind { word, punct, end } kind = end;
  std::string text;  // a word, or the one punctuation character
  int column = 0;    // 1-based, in characters
};

// Thrown inside one line; the reader turns it into a Diagnostic and goes on with
// the next line.
struct LineError {
  int column;
  std::string message;
};

// ASCII only, whatever the C locale says (the format is ASCII outside comments).
bool is_ascii_alnum(unsigned char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

bool is_word_byte(unsigned char c) {
  return is_ascii_alnum(c) || c == '_' || c == '.' || c == '-' || c == '+';
}

bool is_punct_byte(unsigned char c) {
  switch (c) {
    case '<':
    case '>':
    case '{':
    case '}':
    case '[':
    case ']':
    case '(':
    case ')':
    case ',':
    case '*':
      return true;
    default:
      return false;
  }
}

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
  char buf[48];
  if (c >= 0x20 && c < 0x7f)
    return std::string("unexpected character '") + static_cast<char>(c) + "'";
  if (c < 0x80) {
    std::snprintf(buf, sizeof buf, "unexpected control byte 0x%02x", c);
    return buf;
  }
  char32_t code = 0;
  if (const std::size_t n = utf8_length(rest, &code)) {
    std::snprintf(buf, sizeof buf, " (U+%04X)", static_cast<unsigned>(code));
    return "unexpected character '" + std::string(rest.substr(0, n)) + "'" + buf;
  }
  std::snprintf(buf, sizeof buf, "invalid UTF-8 byte 0x%02x", c);
  return buf;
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
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i_, ++column_;
        continue;
      }
      if (c == '#') break;
      if (is_punct_byte(c)) return symbol(line_.substr(i_, 1), 1);
      if (is_word_byte(c)) return word();
      // The UTF-8 forms all start with 0xe2.
      if (c == 0xe2) {
        if (at("\u27e8") || at("\u2329")) return symbol("<", 3);
        if (at("\u27e9") || at("\u232a")) return symbol(">", 3);
        if (at("\u221e")) return word();
      }
      throw LineError{column_, describe_stray(line_.substr(i_))};
    }
    return {Token::end, "", column_};
  }

 private:
  unsigned char byte(std::size_t k) const { return static_cast<unsigned char>(line_[k]); }
  bool at(std::string_view s) const { return line_.compare(i_, s.size(), s) == 0; }

  Token symbol(std::string_view text, std::size_t bytes) {
    Token t{Token::punct, std::string(text), column_};
    i_ += bytes, ++column_;
    return t;
  }

  Token word() {
    Token t{Token::word, "", column_};
    std::size_t run = i_;  // start of the bytes not yet copied into t.text
    while (i_ < line_.size()) {
      if (byte(i_) == 0xe2 && at("\u221e")) {
        t.text.append(line_.substr(run, i_ - run)).append("inf");
        i_ += 3, ++column_;
        run = i_;
      } else if (is_word_byte(byte(i_))) {
        ++i_, ++column_;
      } else {
        break;
      }
    }
    t.text.append(line_.substr(run, i_ - run));
    return t;
  }

  std::string_view line_;
  std::size_t i_ = 0;
  int column_ = 1;
};

bool is_name(std::string_view w) {
  if (w.empty() || !(std::isalpha(static_cast<unsigned char>(w[0])) || w[0] == '_')) return false;
  for (char c : w) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) {
      return false;
    }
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
  bool at_punct(char c) { return peek().kind == Token::punct && peek().text[0] == c; }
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
    const Token& open = next();
    const bool lo_open = open.text == "(";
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
    hi = limit(hi_tok, next().text == ")");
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

  Limit limit(const Token& t, bool open) {
    if (t.kind != Token::word) fail(t, "expected a number, found " + shown(t));
    if (t.text == "inf" || t.text == "+inf" || t.text == "-inf") return Limit::unbounded();
    std::string why;
    auto v = parse_fixed(t.text, &why);
    if (!v) {
      std::string lower = t.text.size() <= 4 ? t.text : "";
      for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (lower == "nan" || lower == "+nan" || lower == "-nan") {
        fail(t, "expected a number, found '" + t.text + "': NaN is not a bound");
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

  // `*`, `{b,m,o}`, or an atom with optional bounds.
  AxisRelation axis_relation() {
    if (at_punct('*')) {
      next();
      if (at_punct('[') || at_punct('(')) {
        fail(peek(),
             "bounds on the universal relation * are not allowed; bounds go on a single atomic "
             "relation");
      }
      return AxisRelation::of(Relation::all());
    }
    if (at_punct('{')) {
      const Token open = next();
      Relation r;
      do {
        r = r | Relation(atom_name(next()));
      } while (at_punct(',') && (next(), true));
      expect('}', "to close the set of relations");
      if (at_punct('[') || at_punct('(')) {
        if (r.is_atomic()) {
          fail(peek(), "bounds on the set {" + r.to_string() + "} are not allowed; write " +
                           r.to_string() + "[...] without braces");
        }
        fail(peek(), "bounds on the disjunction " + r.to_string() +
                         " are not allowed; bounds go on a single atomic relation");
      }
      check_convex(r, open);
      return AxisRelation::of(r);
    }
    const Token name = next();
    const Atom a = atom_name(name);
    const Token first_bound = peek();
    Ranges rs = ranges();
    if (rs.empty()) return AxisRelation::of(a);
    const int slots = info(a).slot_count;
    if (static_cast<int>(rs.size()) != slots) {
      fail(first_bound,
           "relation " + name.text + " takes " +
               (slots == 0 ? std::string("no bounds")
                           : std::to_string(slots) + (slots == 1 ? " bound" : " bounds")) +
               ", found " + std::to_string(rs.size()));
    }
    AxisRelation ar = AxisRelation::of(a);
    ar.bounded = true;
    for (int k = 0; k < slots; ++k) ar.slots[k] = rs[k];
    return ar;
  }

  void check_convex(Relation r, const Token& at) {
    if (!r.is_convex()) {
      fail(at, "relation " + r.to_string() + " is not convex; its convex closure is " +
                   r.convex_closure().to_string());
    }
  }

  // `<rx, ry>`.
  std::array<AxisRelation, kMaxDimensions> tuple_relation() {
    const Token open = next();
    std::array<AxisRelation, kMaxDimensions> axes{};
    int n = 0;
    for (;;) {
      AxisRelation ar = axis_relation();
      if (n < kMaxDimensions) axes[n] = ar;
      ++n;
      if (at_punct(',')) {
        next();
        continue;
      }
      if (at_punct('>')) break;
      fail(peek(), "expected ',' or '>' in the relation, found " + shown(peek()));
    }
    next();
    check_axes(n, open);
    return axes;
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
  std::array<AxisRelation, kMaxDimensions> set_relation() {
    const Token open = next();
    std::set<std::array<int, kMaxDimensions>> tuples;
    std::array<Relation, kMaxDimensions> per_axis{};
    do {
      std::array<int, kMaxDimensions> tuple{};
      if (at_punct('<')) {
        const Token t_open = next();
        int n = 0;
        for (;;) {
          const Token t = next();
          const Atom a = atom_name(t);
          if (at_punct('[') || at_punct('(')) {
            fail(peek(),
                 "bounds are not allowed inside a set of atoms (a disjunction); bounds go on a "
                 "single atomic relation");
          }
          if (n < kMaxDimensions) {
            tuple[n] = static_cast<int>(a);
            per_axis[n] = per_axis[n] | Relation(a);
          }
          ++n;
          if (at_punct(',')) {
            next();
            continue;
          }
          if (at_punct('>')) break;
          fail(peek(), "expected ',' or '>' in the atom, found " + shown(peek()));
        }
        next();
        check_axes(n, t_open);
      } else if (dims_ == 1) {
        const Atom a = atom_name(next());
        tuple[0] = static_cast<int>(a);
        per_axis[0] = per_axis[0] | Relation(a);
      } else {
        fail(peek(), "expected '<' to start an atom of the set, found " + shown(peek()));
      }
      tuples.insert(tuple);
    } while (at_punct(',') && (next(), true));
    expect('}', "to close the set of atoms");
    std::size_t product = 1;
    for (int a = 0; a < dims_; ++a) product *= static_cast<std::size_t>(per_axis[a].size());
    if (tuples.size() != product) {
      fail(open,
           "the set of atoms is not a product of one relation per axis, so it has no convex "
           "metric translation; write one relation per axis, such as <" +
               product_hint(per_axis) + ">");
    }
    std::array<AxisRelation, kMaxDimensions> axes{};
    for (int a = 0; a < dims_; ++a) {
      check_convex(per_axis[a], open);
      axes[a] = AxisRelation::of(per_axis[a]);
    }
    return axes;
  }

  std::string product_hint(const std::array<Relation, kMaxDimensions>& per_axis) const {
    std::string s;
    for (int a = 0; a < dims_; ++a) s += (a ? ", " : "") + per_axis[a].convex_closure().to_string();
    return s;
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
      fail(rs.empty() ? first : keyword, keyword.text + " takes " + std::to_string(want) +
                                             (want == 1 ? " range in " : " ranges in ") +
                                             std::to_string(dims_) +
                                             (dims_ == 1 ? " dimension" : " dimensions") +
                                             ", found " + std::to_string(rs.size()));
    }
    return rs;
  }

  Lexer lexer_;
  Token current_;
  bool lexed_ = false;
  int dims_;
};

class Reader {
 public:
  explicit Reader(std::string_view file) : file_(file) {}

  Problem read(std::string_view text) {
    // A byte order mark, as some editors write one, is not part of the first line.
    if (text.starts_with("\xef\xbb\xbf")) text.remove_prefix(3);
    int number = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
      std::size_t stop = text.find('\n', start);
      if (stop == std::string_view::npos) stop = text.size();
      ++number;
      const std::string_view line = text.substr(start, stop - start);
      try {
        statement(line, number);
      } catch (const LineError& e) {
        errors_.push_back({file_, number, e.column, e.message});
      }
      start = stop + 1;
    }
    if (!errors_.empty()) throw ParseError(std::move(errors_));
    return std::move(problem_);
  }

 private:
  ObjectId object(const Token& t) {
    if (t.kind != Token::word || !is_name(t.text)) {
      throw LineError{t.column, "expected an object name, found " + shown(t)};
    }
    auto it = index_.find(t.text);
    if (it != index_.end()) return problem_.id(it->second);
    index_.emplace(t.text, problem_.names.size());
    problem_.names.push_back(t.text);
    problem_.fixed.push_back(false);
    return problem_.id(problem_.names.size() - 1);
  }

  void statement(std::string_view line, int number) {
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
    const int dims = problem_.dimensions;
    // Declare objects only once the statement is known to be well formed.
    const Token second = p.peek();
    auto where = [&] { return SourceLocation{file_, number, first.column, trimmed(line)}; };
    if (p.at_punct('<') || p.at_punct('{')) {
      auto axes = p.at_punct('<') ? p.tuple_relation() : p.set_relation();
      const Token b = p.next();
      if (b.kind != Token::word || !is_name(b.text)) {
        p.fail(b, "expected an object name after the relation, found " + shown(b));
      }
      p.expect_end();
      const ObjectId oa = object(first), ob = object(b);
      problem_.constraints.push_back({BoxRelation{oa, ob, axes}, where()});
      return;
    }
    if (!is_name(first.text) || first.kind != Token::word) {
      throw LineError{first.column,
                      "expected an object name or 'dimensions', found " + shown(first)};
    }
    const Token keyword = p.next();
    if (keyword.kind == Token::word && keyword.text == "fixed") {
      p.expect_end();
      problem_.fixed[object(first).index()] = true;
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "Size") {
      const auto rs = p.counted(keyword, dims);
      p.expect_end();
      problem_.constraints.push_back({SizeConstraint{object(first), p.take(rs, 0)}, where()});
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "At") {
      const auto rs = p.counted(keyword, 2 * dims);
      p.expect_end();
      problem_.constraints.push_back(
          {AtConstraint{object(first), p.take(rs, 0), p.take(rs, dims)}, where()});
      return;
    }
    p.fail(second, "expected a relation <...>, Size, At or fixed after " + shown(first) +
                       ", found " + shown(keyword));
  }

  static std::string trimmed(std::string_view line) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back())))
      line.remove_suffix(1);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.front())))
      line.remove_prefix(1);
    return std::string(line);
  }

  std::string file_;
  Problem problem_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<Diagnostic> errors_;
  bool seen_statement_ = false;
};

}  // namespace

Problem read_problem(std::string_view text, std::string_view file) {
  return Reader(file).read(text);
}

namespace {

// All of `in`; false when reading failed (not at the end of the input).
bool read_all(std::istream& in, std::string& text) {
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  return !in.bad();
}

}  // namespace

Problem read_problem_file(const std::string& path) {
  std::string text;
  if (path == "-") {
    if (!read_all(std::cin, text)) throw Error("cannot read standard input");
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw Error("cannot read " + path + ": it is a directory");
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot read " + path + ": " + std::strerror(errno ? errno : ENOENT));
    if (!read_all(in, text))
      throw Error("cannot read " + path + ": " + std::strerror(errno ? errno : EIO));
  }
  return read_problem(text, path == "-" ? "<stdin>" : path);
}

}  // namespace araplus
