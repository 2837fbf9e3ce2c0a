// SPDX-License-Identifier: MIT
// Fuzz target: the `.ara` reader on any bytes. It never crashes, and every
// error and warning it reports has a line and a column inside the input; a
// problem it returns names only its own objects, with sources inside the input.
// Each input is read three times: as it is, strictly, and under tight limits
// (so that every limit is passed somewhere).
#include "araplus/reader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "araplus/error.h"
#include "harness.h"

namespace {

constexpr const char* kFile = "fuzz.ara";

// The lines of the input, as the reader counts them: split at '\n', the last
// one possibly empty.
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string_view::npos ? nl : nl - start));
    if (nl == std::string_view::npos) return lines;
    start = nl + 1;
  }
}

// The characters of a line: UTF-8 lead bytes and single bytes (a column counts
// one per character; a stray continuation byte counts nothing, so this is an
// upper bound on the columns before the end).
std::int64_t characters(std::string_view line) {
  std::int64_t n = 0;
  for (unsigned char c : line) n += (c & 0xc0) != 0x80;
  return n;
}

void check_place(const std::vector<std::string_view>& lines, std::int64_t line, std::int64_t column,
                 const std::string& what) {
  FUZZ_CHECK(
      line >= 1 && line <= static_cast<std::int64_t>(lines.size()),
      what + ": line " + std::to_string(line) + " outside 1.." + std::to_string(lines.size()));
  const std::int64_t end = characters(lines[static_cast<std::size_t>(line - 1)]) + 1;
  FUZZ_CHECK(column >= 1 && column <= end, what + ": column " + std::to_string(column) +
                                               " outside 1.." + std::to_string(end) + " of line " +
                                               std::to_string(line));
}

void check_diagnostic(const std::vector<std::string_view>& lines, const araplus::Diagnostic& d) {
  FUZZ_CHECK(d.file == kFile, "a diagnostic names file " + d.file);
  FUZZ_CHECK(!d.message.empty(), "a diagnostic without a message");
  check_place(lines, d.line, d.column, d.to_string());
}

araplus::ObjectId object_of(const araplus::Constraint& c) {
  if (const auto* r = std::get_if<araplus::BoxRelation>(&c.what)) return r->a;
  if (const auto* s = std::get_if<araplus::SizeConstraint>(&c.what)) return s->object;
  return std::get<araplus::AtConstraint>(c.what).object;
}

void check_problem(const std::vector<std::string_view>& lines, const araplus::Problem& p,
                   const araplus::ReadOptions& options) {
  FUZZ_CHECK(p.dimensions >= 1 && p.dimensions <= 3, "dimensions out of 1..3");
  FUZZ_CHECK(p.fixed.size() == p.names.size(), "a fixed flag per object");
  FUZZ_CHECK(p.names.size() <= options.limits.objects, "more objects than the limit");
  FUZZ_CHECK(p.constraints.size() <= options.limits.constraints, "more constraints than the limit");
  FUZZ_CHECK(!options.strict || p.warnings.empty(), "a strict read with warnings");
  for (const araplus::Diagnostic& w : p.warnings) {
    FUZZ_CHECK(w.severity == araplus::Severity::warning, "a warning that is an error");
    check_diagnostic(lines, w);
  }
  for (const araplus::Constraint& c : p.constraints) {
    FUZZ_CHECK(c.source.has_value(), "a constraint read without its source");
    check_place(lines, c.source->line, c.source->column, "a constraint's source");
    FUZZ_CHECK(object_of(c).family() == p.family, "an object of another family");
    FUZZ_CHECK(object_of(c).index() < p.names.size(), "an object beyond the names");
  }
}

void read(std::string_view text, const araplus::ReadOptions& options) {
  const std::vector<std::string_view> lines = lines_of(text);
  try {
    check_problem(lines, araplus::read_problem(text, kFile, options), options);
  } catch (const araplus::ParseError& e) {
    FUZZ_CHECK(!e.diagnostics().empty(), "a ParseError without a diagnostic");
    FUZZ_CHECK(e.diagnostics().size() <= options.limits.errors + 1, "more errors than the limit");
    for (const araplus::Diagnostic& d : e.diagnostics()) check_diagnostic(lines, d);
  }
  // Anything else thrown (another Error, bad_alloc) escapes and is a finding.
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  read(text, {});
  araplus::ReadOptions strict;
  strict.strict = true;
  read(text, strict);
  araplus::ReadOptions tight;
  tight.limits = {.file_bytes = 200,
                  .line_bytes = 40,
                  .objects = 3,
                  .constraints = 4,
                  .errors = 2,
                  .warnings = 1};
  read(text, tight);
  return 0;
}
