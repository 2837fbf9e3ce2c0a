// SPDX-License-Identifier: MIT
// Tests of the packed constraints: every field given back exactly (unused slots,
// odd limits and sources with any bytes included) on random constraints,
// against the vector they were packed from, through appends and erasures; the
// records' sizes.
#include "araplus/packed.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "araplus/network.h"

namespace araplus::detail {
namespace {

class RandomConstraints {
 public:
  explicit RandomConstraints(unsigned seed) : rng_(seed), net_(3) {
    for (int i = 0; i < 20; ++i) ids_.push_back(net_.add_object("o" + std::to_string(i)));
  }

  Constraint next() {
    std::optional<SourceLocation> source;
    if (uniform(0, 2) != 0) {
      source = SourceLocation{kFiles[uniform(0, 2)], uniform(-1, 1 << 20), uniform(0, 300), text()};
    }
    switch (uniform(0, 2)) {
      case 0: {
        BoxRelation r{id(), id(), {}};
        for (AxisRelation& a : r.axes) {
          a.relation = Relation::from_bits(static_cast<std::uint16_t>(uniform(0, 8191)));
          a.bounded = uniform(0, 1) != 0;
          ranges(a.slots);
        }
        return {r, source};
      }
      case 1: {
        SizeConstraint s{id(), {}};
        ranges(s.length);
        return {s, source};
      }
      default: {
        AtConstraint at{id(), {}, {}};
        ranges(at.start);
        ranges(at.end);
        return {at, source};
      }
    }
  }

 private:
  static constexpr const char* kFiles[] = {"scene.ara", "",
                                           "/a/path/longer/than/any/small/string.ara"};

  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  ObjectId id() { return ids_[static_cast<std::size_t>(uniform(0, 19))]; }
  // Any limit: the extremes of the millionths, and flags that disagree with
  // the value (infinite with a value, closed and infinite).
  Limit limit() {
    const std::int64_t values[] = {0,
                                   -1,
                                   7,
                                   std::numeric_limits<std::int64_t>::max(),
                                   std::numeric_limits<std::int64_t>::min(),
                                   uniform(-1000, 1000)};
    return {Fixed::from_millionths(values[uniform(0, 5)]), uniform(0, 1) != 0, uniform(0, 1) != 0};
  }
  template <std::size_t N>
  void ranges(std::array<Range, N>& rs) {
    for (Range& r : rs) {
      if (uniform(0, 2) != 0) r = {limit(), limit()};
    }
  }
  std::string text() {
    std::string s(static_cast<std::size_t>(uniform(0, 40)), ' ');
    for (char& c : s) c = static_cast<char>(uniform(0, 255));  // NULs too
    return s;
  }

  std::mt19937 rng_;
  Network net_;
  std::vector<ObjectId> ids_;
};

void expect_same(const PackedConstraints& packed, const std::vector<Constraint>& cs) {
  ASSERT_EQ(packed.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) ASSERT_TRUE(packed[i] == cs[i]) << "at " << i;
}

TEST(Packed, GivesBackEveryFieldThroughAppendsAndErasures) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    RandomConstraints random(seed);
    std::mt19937 rng(seed);
    PackedConstraints packed;
    std::vector<Constraint> oracle;
    for (int round = 0; round < 12; ++round) {
      std::vector<Constraint> batch;
      for (int k = std::uniform_int_distribution<int>(0, 30)(rng); k > 0; --k) {
        batch.push_back(random.next());
      }
      if (round % 2 == 0) {
        packed.append(batch);
      } else {
        for (const Constraint& c : batch) packed.append(std::span(&c, 1));
      }
      oracle.insert(oracle.end(), batch.begin(), batch.end());
      expect_same(packed, oracle);
      // A batch taken back (as a refused addition is), new files included.
      const PackedConstraints::Mark mark = packed.mark();
      packed.append(std::vector<Constraint>{random.next(), random.next()});
      packed.truncate(mark);
      expect_same(packed, oracle);
      // Erase a random subset (everything, sometimes).
      std::vector<std::size_t> gone;
      const bool all = round % 5 == 4;
      for (std::size_t i = 0; i < oracle.size(); ++i) {
        if (all || std::uniform_int_distribution<int>(0, 3)(rng) == 0) gone.push_back(i);
      }
      packed.erase(gone);
      for (auto it = gone.rbegin(); it != gone.rend(); ++it) {
        oracle.erase(oracle.begin() + static_cast<std::ptrdiff_t>(*it));
      }
      expect_same(packed, oracle);
      if (oracle.empty()) {
        EXPECT_EQ(packed.bytes(), 0u);
      }
    }
  }
}

TEST(Packed, ALargeBatchCountedFirstPacksAsOneByOne) {
  RandomConstraints random(7);
  std::vector<Constraint> cs;
  for (int k = 0; k < 5000; ++k) cs.push_back(random.next());  // past the counted size
  PackedConstraints batch, single;
  batch.append(std::span(cs).first(1));
  batch.append(std::span(cs).subspan(1));
  for (const Constraint& c : cs) single.append(std::span(&c, 1));
  EXPECT_EQ(batch.bytes(), single.bytes());
  expect_same(batch, cs);
}

TEST(Packed, RecordsHoldOnlyWhatDiffersFromTheDefaults) {
  Network net(2);
  const ObjectId a = net.add_object("A"), b = net.add_object("B");
  PackedConstraints packed;
  auto append_one = [&](const Constraint& c) { packed.append(std::span(&c, 1)); };
  // A head byte, two ids, and per axis the relation and a mask.
  append_one(
      {BoxRelation{a, b, {AxisRelation::of(Atom::b), AxisRelation::of(Atom::o)}}, std::nullopt});
  EXPECT_EQ(packed.bytes(), 1u + 2 * 8 + 3 * 3);
  // A head byte, the id, a mask, and four ranges of two 9-byte limits.
  const Range r = Range::closed(Fixed(1), Fixed(2));
  append_one({AtConstraint{a, {r, r}, {r, r}}, std::nullopt});
  EXPECT_EQ(packed.bytes(), 26u + 1 + 8 + 1 + 4 * 18);
  // A source: the file's index, line, column, the text's length and bytes.
  append_one({SizeConstraint{b, {}}, SourceLocation{"x.ara", 3, 4, "B Size[*, *]"}});
  EXPECT_EQ(packed.bytes(), 108u + 1 + 4 + 8 + 8 + 8 + 12 + 8 + 1);
  EXPECT_EQ(packed[2].source->text, "B Size[*, *]");
}

}  // namespace
}  // namespace araplus::detail
