// SPDX-License-Identifier: MIT
#include "araplus/stn.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <new>

#include "araplus/closure.h"
#include "araplus/johnson.h"

namespace araplus {
namespace detail {

void* matrix_allocate(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{1} << 21;
  if (bytes < kHuge) {
    if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
    throw std::bad_alloc();
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, rounded);
  if (p == nullptr) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing
  return p;
}

void matrix_free(void* p) noexcept { std::free(p); }

}  // namespace detail

Stn::Stn() {
  grow(8);
  size_ = 1;
  at(0, 0) = kRawZero;
}

Stn::Stn(std::size_t points) {
  const std::size_t n = std::max<std::size_t>(points, 1);  // the origin at least
  grow(n);                                                 // all infinite
  size_ = n;
  for (std::size_t i = 0; i < size_; ++i) at(i, i) = kRawZero;
}

Stn::Stn(const Stn& other)
    : size_(other.size_),
      stride_(other.stride_),
      matrix_(other.matrix_),
      edges_(other.edges_),
      guard_(other.guard_),
      trail_(other.trail_),
      rows_(other.rows_),
      guard_trail_(other.guard_trail_),
      saved_(other.saved_),
      levels_(other.levels_) {}

Stn& Stn::operator=(const Stn& other) {
  if (this != &other) {
    size_ = other.size_;
    stride_ = other.stride_;
    matrix_ = other.matrix_;
    edges_ = other.edges_;
    guard_ = other.guard_;
    trail_ = other.trail_;
    rows_ = other.rows_;
    guard_trail_ = other.guard_trail_;
    saved_ = other.saved_;
    levels_ = other.levels_;
  }
  return *this;
}

void Stn::reserve(std::size_t points) {
  if (points <= stride_) return;
  spare_ = {};
  grow(points);
}

void Stn::grow(std::size_t capacity) {
  if (capacity <= stride_) return;
  Matrix grown(capacity * capacity, kRawInf);
  for (std::size_t i = 0; i < size_; ++i) {
    std::memcpy(&grown[i * capacity], &matrix_[i * stride_], size_ * sizeof(std::int64_t));
  }
  matrix_ = std::move(grown);
  stride_ = capacity;
}

PointId Stn::add_point() {
  if (size_ == stride_) {
    spare_ = {};  // sized for the old stride
    grow(2 * stride_);
  }
  const std::size_t p = size_++;
  for (std::size_t i = 0; i < size_; ++i) at(p, i) = at(i, p) = kRawInf;
  at(p, p) = kRawZero;
  if (!levels_.empty()) trail_.push_back(Change{kPointMark, 0, 0});
  return PointId::at(static_cast<std::uint32_t>(p));
}

void Stn::push_level() { levels_.push_back(mark()); }

void Stn::pop_level() {
  assert(!levels_.empty());
  rewind(levels_.back());
  levels_.pop_back();
  settle();
}

void Stn::commit_level() {
  assert(!levels_.empty());
  levels_.pop_back();
  settle();
}

void Stn::rewind(const Mark& m) {
  while (trail_.size() > m.trail) {
    const Change& c = trail_.back();
    if (c.i == kMatrixMark) {
      Saved& old = saved_.back();
      spare_ = std::move(matrix_);
      matrix_ = std::move(old.matrix);
      stride_ = old.stride;
      saved_.pop_back();
      if (spare_.size() != matrix_.size()) spare_ = {};
    } else if (c.i == kPointMark) {
      --size_;
    } else if (c.i == kRowMark) {
      const auto from = static_cast<std::size_t>(c.old);
      std::memcpy(&matrix_[c.j * stride_], &rows_[from], size_ * sizeof(std::int64_t));
      rows_.resize(from);
    } else {
      matrix_[c.i * stride_ + c.j] = c.old;
    }
    trail_.pop_back();
  }
  while (guard_trail_.size() > m.guard) {
    guard_.revert(guard_trail_.back());
    guard_trail_.pop_back();
  }
  edges_.erase(edges_.begin() + static_cast<std::ptrdiff_t>(m.edges), edges_.end());
}

void Stn::settle() {
  if (!levels_.empty()) return;
  trail_.clear();  // keeps its capacity
  rows_.clear();
  guard_trail_.clear();
  if (!saved_.empty()) {
    // The oldest replaced matrix becomes scratch for the next batch.
    if (saved_.front().stride == stride_) spare_ = std::move(saved_.front().matrix);
    saved_.clear();
  }
}

void Stn::count_magnitudes(std::span<const Edge> edges, const Mark& m) {
  for ([[maybe_unused]] const Edge& e : edges) {
    assert(e.from.index() < size_ && e.to.index() < size_);
  }
  try {
    guard_.count(edges_, edges, &guard_trail_);
  } catch (...) {
    rewind(m);
    throw;
  }
}

namespace {
// Makes room for `more` entries past the end of `v`, at least `first` in all:
// a trail that starts (its Stn is often a fresh copy) grows in one step rather
// than one entry, then one row, at a time.
template <class V>
void make_room(V& v, std::size_t more, std::size_t first) {
  if (v.capacity() - v.size() >= more) return;
  v.reserve(std::max({2 * v.capacity(), v.size() + more, first}));
}
}  // namespace

void Stn::save_row(std::size_t i) {
  // Room for a few rows per row, up to 64 rows (a matrix's worth when small).
  make_room(rows_, size_, size_ * std::min<std::size_t>(2 * size_, 64));
  make_room(trail_, 1, 4 * size_);
  const std::int64_t* row = &matrix_[i * stride_];
  trail_.push_back(
      Change{kRowMark, static_cast<std::uint32_t>(i), static_cast<std::int64_t>(rows_.size())});
  rows_.insert(rows_.end(), row, row + size_);
}

inline void Stn::relax_columns(std::size_t i, const std::int64_t* row, std::int64_t via,
                               std::span<const std::uint32_t> columns, bool log) {
  std::int64_t* row_i = &matrix_[i * stride_];
  if (log) make_room(trail_, columns.size(), 4 * size_);
  for (const std::uint32_t j : columns) {
    const std::int64_t s = add_raw(via, row[j]);
    if (s < row_i[j]) {
      if (log) trail_.push_back(Change{static_cast<std::uint32_t>(i), j, row_i[j]});
      row_i[j] = s;
    }
  }
}

bool Stn::propagate(const Edge& e, bool log) {
  const std::size_t u = e.from.index(), v = e.to.index();
  const std::int64_t w = e.bound.raw();
  if (w == kRawInf) return true;
  if (at(v, u) != kRawInf && add_raw(w, at(v, u)) < kRawZero) return false;
  if (w >= at(u, v)) return true;
  // Row v and column u cannot change (d_vu + w >= 0 was just checked), so they
  // are read unchanged throughout. An entry (i, j) improves only if
  // d_iu + w < d_iv (row i can change at all) and w + d_vj < d_uj (since the
  // matrix is closed, d_ij <= d_iu + d_uj): so only the columns j that improve in
  // row u are visited, in a list when they are few.
  const std::int64_t* row_u = &matrix_[u * stride_];
  const std::int64_t* row_v = &matrix_[v * stride_];
  // On the stack when few (a fresh copy of a small Stn then allocates nothing).
  std::array<std::uint32_t, 64> few;
  if (size_ > few.size() && columns_.size() < size_) columns_.resize(size_);
  std::uint32_t* const columns = size_ <= few.size() ? few.data() : columns_.data();
  std::size_t count = 0;
  for (std::size_t j = 0; j < size_; ++j) {
    columns[count] = static_cast<std::uint32_t>(j);  // kept only when it improves
    const bool improves = row_v[j] != kRawInf && add_raw(w, row_v[j]) < row_u[j];
    count += improves ? 1 : 0;
  }
  // Many columns: the whole row relaxed at once, kept whole first.
  const bool dense = count * 4 > size_;
  for (std::size_t i = 0; i < size_; ++i) {
    const std::int64_t d_iu = at(i, u);
    if (d_iu == kRawInf) continue;
    const std::int64_t via = add_raw(d_iu, w);  // the new bound on x_v - x_i
    if (via >= at(i, v)) continue;              // then no entry of row i improves
    std::int64_t* row_i = &matrix_[i * stride_];
    if (dense) {
      if (log) save_row(i);
      relax_row(row_i, row_v, via, size_);
      continue;
    }
    relax_columns(i, row_v, via, std::span(columns, count), log);
  }
  return true;
}

bool Stn::lower_ends(const Edge& e, std::int64_t* down, std::int64_t* up) const {
  const std::int64_t w = e.bound.raw();
  if (w == kRawInf) return true;
  const std::size_t n = size_;
  if (e.to.index() == 0) {
    // A path i -> p -> 0 that ran through the origin already is no shorter
    // than down[i] (up[p] + w >= 0), so the base row d(i, p) is enough.
    const std::size_t p = e.from.index();
    if (up[p] != kRawInf && add_raw(w, up[p]) < kRawZero) return false;
    if (w >= down[p]) return true;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t d_ip = matrix_[i * stride_ + p];
      if (d_ip != kRawInf) down[i] = std::min(down[i], add_raw(d_ip, w));
    }
    return true;
  }
  const std::size_t q = e.to.index();
  if (down[q] != kRawInf && add_raw(w, down[q]) < kRawZero) return false;
  if (w >= up[q]) return true;
  const std::int64_t* row_q = &matrix_[q * stride_];
  for (std::size_t j = 0; j < n; ++j) {
    if (row_q[j] != kRawInf) up[j] = std::min(up[j], add_raw(w, row_q[j]));
  }
  return true;
}

void Stn::close_through_origin(const std::int64_t* down, const std::int64_t* up, bool log) {
  // Only the columns whose `up` fell can improve in a row whose `down` did not
  // (the matrix is closed: d(i, j) <= d(i, 0) + d(0, j)).
  std::array<std::uint32_t, 64> few;
  if (size_ > few.size() && columns_.size() < size_) columns_.resize(size_);
  std::uint32_t* const columns = size_ <= few.size() ? few.data() : columns_.data();
  std::size_t count = 0;
  for (std::size_t j = 0; j < size_; ++j) {
    columns[count] = static_cast<std::uint32_t>(j);  // kept only when it fell
    count += up[j] < at(0, j) ? 1 : 0;
  }
  for (std::size_t i = 0; i < size_; ++i) {
    const std::int64_t via = down[i];
    if (via == kRawInf) continue;
    std::int64_t* row_i = &matrix_[i * stride_];
    if (via < row_i[0]) {  // d(i, 0) itself falls: the row changes
      if (log) save_row(i);
      relax_row(row_i, up, via, size_);
      continue;
    }
    relax_columns(i, up, via, std::span(columns, count), log);
  }
}

Status Stn::add_anchored(std::span<const Edge> edges, const Mark& m) {
  // On the stack when few, as in propagate.
  std::array<std::int64_t, 2 * 64> few;
  if (size_ > 64 && ends_.size() < 2 * size_) ends_.resize(2 * size_);
  std::int64_t* const down = size_ <= 64 ? few.data() : ends_.data();
  std::int64_t* const up = down + size_;
  for (std::size_t i = 0; i < size_; ++i) down[i] = at(i, 0);
  std::memcpy(up, &matrix_[0], size_ * sizeof(std::int64_t));
  // The matrix is not touched until every edge has passed its cycle test, so a
  // refusal has only the guard to undo, and no level needs the changes kept
  // when none is open.
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (!lower_ends(edges[k], down, up)) {
      rewind(m);
      settle();
      return reject(edges.first(k + 1));
    }
  }
  close_through_origin(down, up, !levels_.empty());
  edges_.insert(edges_.end(), edges.begin(), edges.end());
  settle();
  return {};
}

Status Stn::add(std::span<const Edge> edges) {
  const Mark m = mark();
  count_magnitudes(edges, m);
  const auto at_origin = [](const Edge& e) { return e.from.index() == 0 || e.to.index() == 0; };
  // The pass through the origin costs O(N^2) once where propagate costs about
  // O(N) per row an edge changes: it pays for edges enough for the points.
  if (edges.size() > 1 && 4 * edges.size() >= size_ &&
      std::all_of(edges.begin(), edges.end(), at_origin)) {
    return add_anchored(edges, m);
  }
  // With no level open only a later edge's cycle can undo an edge's changes.
  const bool keep_all = !levels_.empty();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (!propagate(edges[k], keep_all || k + 1 < edges.size())) {
      rewind(m);
      settle();
      return reject(edges.first(k + 1));
    }
  }
  edges_.insert(edges_.end(), edges.begin(), edges.end());
  settle();
  return {};
}

bool Stn::close() {
  // The blocked kernel (closure.h) stops at the stage where a negative cycle
  // first shows on the diagonal, as the plain loop does; that keeps every entry a
  // simple-path sum (no overflow, see the class doc).
  return close_matrix(matrix_.data(), size_, stride_);
}

bool Stn::close_fresh(std::span<const Edge> edges) {
  assert(edges_.empty() && levels_.empty());
  for (const Edge& e : edges) {
    std::int64_t& d = at(e.from.index(), e.to.index());
    d = std::min(d, e.bound.raw());
  }
  if (close()) return true;
  // No edge before: the matrix was the identity.
  for (std::size_t i = 0; i < size_; ++i) {
    std::fill_n(&at(i, 0), size_, kRawInf);
    at(i, i) = kRawZero;
  }
  return false;
}

Status Stn::add_batch(std::span<const Edge> edges) {
  const Mark m = mark();
  count_magnitudes(edges, m);
  std::size_t finite = 0;
  for (const std::span<const Edge> part : {std::span<const Edge>(edges_), edges}) {
    for (const Edge& e : part) finite += e.bound.is_finite() ? 1 : 0;
  }
  bool ok;
  const bool sparse = prefer_sparse_closure(size_, finite);
  if (!sparse && edges_.empty() && levels_.empty()) {
    if (!close_fresh(edges)) {
      rewind(m);
      settle();
      return reject(edges);
    }
    edges_.insert(edges_.end(), edges.begin(), edges.end());
    settle();
    return {};
  }
  // The closure goes to `spare_`; `matrix_` stays as it was, to be kept whole on
  // the trail (or reused as scratch when no level needs it).
  spare_.resize(matrix_.size());
  if (sparse) {
    ok = close_sparse(edges_, edges, size_, spare_.data(), stride_);
  } else {
    // The new edges go into `matrix_` for the copy-in only, and out again.
    scratch_.clear();
    for (const Edge& e : edges) {
      std::int64_t& d = at(e.from.index(), e.to.index());
      if (e.bound.raw() < d) {
        scratch_.push_back(Change{e.from.index(), e.to.index(), d});
        d = e.bound.raw();
      }
    }
    ok = close_matrix(matrix_.data(), spare_.data(), size_, stride_);
    for (auto it = scratch_.rbegin(); it != scratch_.rend(); ++it) at(it->i, it->j) = it->old;
  }
  if (!ok) {
    rewind(m);
    settle();
    return reject(edges);
  }
  matrix_.swap(spare_);
  if (!levels_.empty()) {
    saved_.push_back(Saved{std::move(spare_), stride_});
    spare_ = {};
    trail_.push_back(Change{kMatrixMark, 0, 0});
  }
  edges_.insert(edges_.end(), edges.begin(), edges.end());
  settle();
  return {};
}

Status Stn::reject(std::span<const Edge> added) const {
  std::vector<Edge> all(edges_);
  all.insert(all.end(), added.begin(), added.end());
  return Status::inconsistent(negative_cycle(all, size_));
}

void Stn::remove(std::uint32_t tag) {
  assert(levels_.empty());
  std::vector<Edge> rest;
  std::copy_if(edges_.begin(), edges_.end(), std::back_inserter(rest),
               [tag](const Edge& e) { return e.tag != tag; });
  // Counted aside first: a pair that loses its tightest edge counts its next,
  // which may be larger in magnitude, so the rest can pass the exact range;
  // then the removal throws having changed nothing.
  TrailedMagnitudeGuard guard;
  guard.count({}, rest, nullptr);
  edges_ = std::move(rest);
  guard_ = std::move(guard);
  guard_trail_.clear();
  std::fill(matrix_.begin(), matrix_.end(), kRawInf);
  for (std::size_t i = 0; i < size_; ++i) at(i, i) = kRawZero;
  for (const Edge& e : edges_) {
    std::int64_t& d = at(e.from.index(), e.to.index());
    d = std::min(d, e.bound.raw());
  }
  [[maybe_unused]] const bool ok = close();  // a subset of consistent edges stays consistent
  assert(ok);
}

}  // namespace araplus
