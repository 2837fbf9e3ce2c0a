// SPDX-License-Identifier: MIT
#include "araplus/reader.h"

#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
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

bool is_word_byte(unsigned char c) {
  return std::isalnum(c) || c == '_' || c == '.' || c == '-' || c == '+';
}

std::string describe_byte(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
  return buf;
}

// Splits one line into tokens. The UTF-8 brackets and infinity copied from the
// paper's PDF become their ASCII forms.
std::vector<Token> lex(std::string_view line) {
  std::vector<Token> tokens;
  int column = 1;
  std::size_t i = 0;
  auto starts = [&](const char* s) { return line.substr(i).starts_with(s); };
  while (i < line.size()) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i, ++column;
      continue;
    }
    if (c == '#') break;
    if (starts("\u27e8") || starts("\u2329")) {
      tokens.push_back({Token::punct, "<", column});
      i += 3, ++column;
      continue;
    }
    if (starts("\u27e9") || starts("\u232a")) {
      tokens.push_back({Token::punct, ">", column});
      i += 3, ++column;
      continue;
    }
    if (std::strchr("<>{}[](),*", c) != nullptr) {
      tokens.push_back({Token::punct, std::string(1, static_cast<char>(c)), column});
      ++i, ++column;
      continue;
    }
    if (is_word_byte(c) || starts("\u221e")) {
      Token t{Token::word, "", column};
      while (i < line.size()) {
        if (starts("\u221e")) {
          t.text += "inf";
          i += 3, ++column;
        } else if (is_word_byte(static_cast<unsigned char>(line[i]))) {
          t.text += line[i++];
          ++column;
        } else {
          break;
        }
      }
      tokens.push_back(std::move(t));
      continue;
    }
    throw LineError{column, "unexpected " + describe_byte(c)};
  }
  tokens.push_back({Token::end, "", column});
  return tokens;
}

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
  return t.kind == Token::end ? "end of line" : "'" + t.text + "'";
}

constexpr const char* kAtomList = "b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq";

// The parser of one line.
class LineParser {
 public:
  LineParser(std::vector<Token> tokens, int dimensions)
      : tokens_(std::move(tokens)), dims_(dimensions) {}

  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() { return tokens_[pos_ < tokens_.size() - 1 ? pos_++ : pos_]; }
  bool at_punct(char c) const { return peek().kind == Token::punct && peek().text[0] == c; }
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
      fail(peek(), "expected ',' after " + lo_tok.text + ", found " + shown(peek()));
    next();
    const Token& hi_tok = next();
    Limit hi;
    if (!(at_punct(']') || at_punct(')'))) {
      hi = limit(hi_tok, false);
      fail(peek(), "expected ']' or ')' after " + hi_tok.text + ", found " + shown(peek()));
    }
    hi = limit(hi_tok, next().text == ")");
    const bool lo_pos_inf = lo.infinite && lo_tok.text.find('-') == std::string::npos;
    const bool hi_neg_inf = hi.infinite && hi_tok.text.find('-') != std::string::npos;
    if (lo_pos_inf || hi_neg_inf || (!lo.infinite && !hi.infinite && lo.value > hi.value)) {
      fail(lo_tok, "lower bound " + lo_tok.text + " is above upper bound " + hi_tok.text);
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
    if (!v) fail(t, why);
    return {*v, open, false};
  }

  std::vector<Range> ranges() {
    std::vector<Range> rs;
    while (at_punct('[') || at_punct('(')) rs.push_back(range());
    return rs;
  }

  Atom atom_name(const Token& t) {
    if (t.kind == Token::word) {
      if (auto a = atom_named(t.text)) return *a;
    }
    fail(t,
         "unknown relation " + shown(t) + "; expected one of " + kAtomList + ", a set {...} or *");
  }

  // `*`, `{b,m,o}`, or an atom with optional bounds.
  AxisRelation axis_relation() {
    if (at_punct('*')) {
      next();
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
        fail(peek(), "bounds on the disjunction " + r.to_string() +
                         " are not allowed; bounds go on a single atomic relation");
      }
      check_convex(r, open);
      return AxisRelation::of(r);
    }
    const Token name = next();
    const Atom a = atom_name(name);
    const Token first_bound = peek();
    std::vector<Range> rs = ranges();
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
            fail(peek(), "bounds are not allowed inside a set of atoms");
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

  std::array<Range, kMaxDimensions> take(const std::vector<Range>& rs, std::size_t from) const {
    std::array<Range, kMaxDimensions> out{};
    for (int a = 0; a < dims_; ++a) out[a] = rs[from + a];
    return out;
  }

  std::vector<Range> counted(const Token& keyword, std::size_t want) {
    const Token first = peek();
    std::vector<Range> rs = ranges();
    if (rs.size() != want) {
      fail(rs.empty() ? first : keyword, keyword.text + " takes " + std::to_string(want) +
                                             " ranges in " + std::to_string(dims_) +
                                             (dims_ == 1 ? " dimension" : " dimensions") +
                                             ", found " + std::to_string(rs.size()));
    }
    return rs;
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int dims_;
};

class Reader {
 public:
  explicit Reader(std::string_view file) : file_(file) {}

  Problem read(std::string_view text) {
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
    LineParser p(lex(line), problem_.dimensions);
    if (p.peek().kind == Token::end) return;
    const Token first = p.next();
    if (first.kind == Token::word && first.text == "dimensions" && p.peek().kind == Token::word &&
        !is_name(p.peek().text)) {
      const Token n = p.next();
      if (seen_statement_)
        throw LineError{first.column, "'dimensions' must be the first statement"};
      if (n.text != "1" && n.text != "2" && n.text != "3") {
        throw LineError{n.column, "expected 1, 2 or 3 dimensions, found '" + n.text + "'"};
      }
      p.expect_end();
      problem_.dimensions = n.text[0] - '0';
      seen_statement_ = true;
      return;
    }
    seen_statement_ = true;
    const int dims = problem_.dimensions;
    // Declare objects only once the statement is known to be well formed.
    const Token& second = p.peek();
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
      std::vector<Range> rs = p.counted(keyword, dims);
      p.expect_end();
      problem_.constraints.push_back({SizeConstraint{object(first), p.take(rs, 0)}, where()});
      return;
    }
    if (keyword.kind == Token::word && keyword.text == "At") {
      std::vector<Range> rs = p.counted(keyword, 2 * dims);
      p.expect_end();
      problem_.constraints.push_back(
          {AtConstraint{object(first), p.take(rs, 0), p.take(rs, dims)}, where()});
      return;
    }
    p.fail(second, "expected a relation <...>, Size, At or fixed after '" + first.text +
                       "', found " + shown(keyword));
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

Problem read_problem_file(const std::string& path) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot read " + path + ": " + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  return read_problem(text, path == "-" ? "<stdin>" : path);
}

}  // namespace araplus
