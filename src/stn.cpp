// SPDX-License-Identifier: MIT
#include "araplus/stn.h"

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cstdlib>
#include <cstring>
#include <new>

#include "araplus/closure.h"
#include "araplus/sparse.h"

namespace araplus {
namespace {

constexpr std::int64_t kInf = Bound::infinity().raw();
constexpr std::int64_t kZero = Bound::zero().raw();
constexpr std::uint64_t kMaxTotal = std::uint64_t{1} << 60;

// The raw sum of two finite raw bounds; the magnitude invariant rules out overflow.
inline std::int64_t add_raw(std::int64_t x, std::int64_t y) { return x + y - ((x | y) & 1); }

std::uint64_t magnitude(Bound b) {
  if (b.is_infinite()) return 0;
  const std::int64_t r = b.raw();
  return r < 0 ? 0ull - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
}

}  // namespace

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
  at(0, 0) = kZero;
}

Stn::Stn(const Stn& other)
    : size_(other.size_),
      stride_(other.stride_),
      matrix_(other.matrix_),
      edges_(other.edges_),
      magnitude_(other.magnitude_),
      undo_(other.undo_),
      undo_edges_(other.undo_edges_),
      undo_magnitude_(other.undo_magnitude_),
      log_(other.log_) {
  if (undo_ == Undo::matrix) spare_ = other.spare_;
}

Stn& Stn::operator=(const Stn& other) {
  if (this != &other) {
    size_ = other.size_;
    stride_ = other.stride_;
    matrix_ = other.matrix_;
    edges_ = other.edges_;
    magnitude_ = other.magnitude_;
    undo_ = other.undo_;
    undo_edges_ = other.undo_edges_;
    undo_magnitude_ = other.undo_magnitude_;
    log_ = other.log_;
    if (undo_ == Undo::matrix) spare_ = other.spare_;
  }
  return *this;
}

void Stn::reserve(std::size_t points) {
  if (points <= stride_) return;
  clear_undo();
  spare_ = {};
  grow(points);
}

void Stn::grow(std::size_t capacity) {
  if (capacity <= stride_) return;
  Matrix grown(capacity * capacity, kInf);
  for (std::size_t i = 0; i < size_; ++i) {
    std::memcpy(&grown[i * capacity], &matrix_[i * stride_], size_ * sizeof(std::int64_t));
  }
  matrix_ = std::move(grown);
  stride_ = capacity;
}

PointId Stn::add_point() {
  clear_undo();
  if (size_ == stride_) {
    spare_ = {};  // sized for the old stride
    grow(2 * stride_);
  }
  const std::size_t p = size_++;
  for (std::size_t i = 0; i < size_; ++i) at(p, i) = at(i, p) = kInf;
  at(p, p) = kZero;
  return PointId(static_cast<std::uint32_t>(p));
}

void Stn::clear_undo() {
  undo_ = Undo::none;
  log_.clear();  // keeps its capacity; `spare_` stays allocated as scratch
}

void Stn::count_magnitudes(std::span<const Edge> edges) {
  std::uint64_t total = magnitude_;
  for (const Edge& e : edges) {
    assert(e.from.index() < size_ && e.to.index() < size_);
    total += magnitude(e.bound);
    if (total > kMaxTotal) {
      throw RangeError("the bounds of the network sum past the exact range (2^60 millionths)");
    }
  }
  magnitude_ = total;
}

bool Stn::propagate(const Edge& e) {
  const std::size_t u = e.from.index(), v = e.to.index();
  const std::int64_t w = e.bound.raw();
  if (w == kInf) return true;
  if (at(v, u) != kInf && add_raw(w, at(v, u)) < kZero) return false;
  if (w >= at(u, v)) return true;
  // Row v and column u cannot change (d_vu + w >= 0 was just checked), so they
  // are read unchanged throughout. An entry (i, j) improves only if
  // d_iu + w < d_iv (row i can change at all) and w + d_vj < d_uj (since the
  // matrix is closed, d_ij <= d_iu + d_uj): so only the columns j that improve in
  // row u are visited, in a list when they are few.
  const std::int64_t* row_u = &matrix_[u * stride_];
  const std::int64_t* row_v = &matrix_[v * stride_];
  thread_local std::vector<std::uint32_t> columns;
  columns.clear();
  for (std::size_t j = 0; j < size_; ++j) {
    if (row_v[j] != kInf && add_raw(w, row_v[j]) < row_u[j]) {
      columns.push_back(static_cast<std::uint32_t>(j));
    }
  }
  const bool dense = columns.size() * 4 > size_;
  thread_local std::vector<std::uint32_t> changed;
  thread_local std::vector<std::int64_t> old;
  if (dense && changed.size() < size_) {
    changed.resize(size_);
    old.resize(size_);
  }
  for (std::size_t i = 0; i < size_; ++i) {
    const std::int64_t d_iu = at(i, u);
    if (d_iu == kInf) continue;
    const std::int64_t via = add_raw(d_iu, w);  // the new bound on x_v - x_i
    if (via >= at(i, v)) continue;              // then no entry of row i improves
    const std::size_t base = i * stride_;
    std::int64_t* row_i = &matrix_[base];
    if (dense) {
      const std::size_t k = relax_row_log(row_i, row_v, via, size_, changed.data(), old.data());
      for (std::size_t t = 0; t < k; ++t) log_.push_back(Change{base + changed[t], old[t]});
    } else {
      for (const std::uint32_t j : columns) {
        const std::int64_t s = add_raw(via, row_v[j]);
        if (s < row_i[j]) {
          log_.push_back(Change{base + j, row_i[j]});
          row_i[j] = s;
        }
      }
    }
  }
  return true;
}

Status Stn::add(std::span<const Edge> edges) {
  clear_undo();
  undo_edges_ = edges_.size();
  undo_magnitude_ = magnitude_;
  count_magnitudes(edges);
  undo_ = Undo::log;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (!propagate(edges[k])) {
      undo();
      return reject(edges.first(k + 1));
    }
  }
  edges_.insert(edges_.end(), edges.begin(), edges.end());
  return {};
}

bool Stn::close() {
  // The blocked kernel (closure.h) stops at the stage where a negative cycle
  // first shows on the diagonal, as the plain loop does; that keeps every entry a
  // simple-path sum (no overflow, see the class doc).
  return close_matrix(matrix_.data(), size_, stride_);
}

Status Stn::add_batch(std::span<const Edge> edges) {
  clear_undo();
  undo_edges_ = edges_.size();
  undo_magnitude_ = magnitude_;
  count_magnitudes(edges);
  // The closure goes to `spare_`; `matrix_` stays as it was, for the undo.
  spare_.resize(matrix_.size());
  std::size_t finite = 0;
  for (const std::span<const Edge> part : {std::span<const Edge>(edges_), edges}) {
    for (const Edge& e : part) finite += e.bound.is_finite() ? 1 : 0;
  }
  bool ok;
  if (prefer_sparse_closure(size_, finite)) {
    ok = close_sparse(edges_, edges, size_, spare_.data(), stride_);
  } else {
    // The new edges go into `matrix_` for the copy-in only, logged and taken out again.
    for (const Edge& e : edges) {
      const std::size_t pos = e.from.index() * stride_ + e.to.index();
      if (e.bound.raw() < matrix_[pos]) {
        log_.push_back(Change{pos, matrix_[pos]});
        matrix_[pos] = e.bound.raw();
      }
    }
    ok = close_matrix(matrix_.data(), spare_.data(), size_, stride_);
    for (auto it = log_.rbegin(); it != log_.rend(); ++it) matrix_[it->position] = it->old;
    log_.clear();
  }
  if (!ok) {
    magnitude_ = undo_magnitude_;
    return reject(edges);
  }
  matrix_.swap(spare_);
  undo_ = Undo::matrix;
  edges_.insert(edges_.end(), edges.begin(), edges.end());
  return {};
}

void Stn::undo() {
  if (undo_ == Undo::matrix) {
    matrix_.swap(spare_);
  } else if (undo_ == Undo::log) {
    for (auto it = log_.rbegin(); it != log_.rend(); ++it) matrix_[it->position] = it->old;
  } else {
    return;
  }
  edges_.erase(edges_.begin() + static_cast<std::ptrdiff_t>(undo_edges_), edges_.end());
  magnitude_ = undo_magnitude_;
  clear_undo();
}

Status Stn::reject(std::span<const Edge> added) {
  std::vector<Edge> all(edges_);
  all.insert(all.end(), added.begin(), added.end());
  return Status::inconsistent(negative_cycle(all, size_));
}

void Stn::remove(std::uint32_t tag) {
  clear_undo();
  std::erase_if(edges_, [tag](const Edge& e) { return e.tag == tag; });
  magnitude_ = 0;
  for (const Edge& e : edges_) magnitude_ += magnitude(e.bound);
  std::fill(matrix_.begin(), matrix_.end(), kInf);
  for (std::size_t i = 0; i < size_; ++i) at(i, i) = kZero;
  for (const Edge& e : edges_) {
    std::int64_t& d = at(e.from.index(), e.to.index());
    d = std::min(d, e.bound.raw());
  }
  [[maybe_unused]] const bool ok = close();  // a subset of consistent edges stays consistent
  assert(ok);
}

std::vector<std::uint32_t> Stn::negative_cycle(std::span<const Edge> edges, std::size_t points) {
  // Path weight: (sum of values, number of strict edges), ordered so that more
  // strict edges is lighter at equal sum. Values are summed in 128 bits because
  // a path around a negative cycle keeps growing.
  __extension__ using Wide = __int128;
  struct Weight {
    Wide sum = 0;
    std::int64_t strict = 0;
    bool operator<(const Weight& o) const {
      return sum < o.sum || (sum == o.sum && strict > o.strict);
    }
  };
  std::vector<Weight> dist(points);  // a virtual source at distance 0 from every point
  std::vector<std::int64_t> parent(points, -1);
  std::size_t last = points;
  for (std::size_t round = 0; round <= points; ++round) {
    last = points;
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const Edge& e = edges[k];
      if (e.bound.is_infinite()) continue;
      const Weight& from = dist[e.from.index()];
      Weight cand{from.sum + e.bound.value().millionths(),
                  from.strict + (e.bound.strict() ? 1 : 0)};
      if (cand < dist[e.to.index()]) {
        dist[e.to.index()] = cand;
        parent[e.to.index()] = static_cast<std::int64_t>(k);
        last = e.to.index();
      }
    }
    if (last == points) return {};  // converged: no negative cycle
  }
  // `last` was relaxed in round points + 1; walking back `points` parents lands on the cycle.
  std::size_t x = last;
  for (std::size_t k = 0; k < points; ++k) x = edges[parent[x]].from.index();
  std::vector<std::uint32_t> tags;
  std::size_t y = x;
  do {
    const Edge& e = edges[parent[y]];
    if (e.tag != kInternal) tags.push_back(e.tag);
    y = e.from.index();
  } while (y != x);
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

std::vector<std::uint32_t> Stn::irreducible(std::vector<std::uint32_t> conflict,
                                            std::span<const std::vector<Edge>> axes,
                                            std::size_t points, int& axis) {
  std::vector<Edge> edges;  // reused by every trial
  auto cycle_among = [&](const std::vector<std::uint32_t>& tags) {
    for (std::size_t b = 0; b < axes.size(); ++b) {
      edges.clear();
      for (const Edge& e : axes[b]) {
        if (e.tag == kInternal || std::binary_search(tags.begin(), tags.end(), e.tag)) {
          edges.push_back(e);
        }
      }
      std::vector<std::uint32_t> cycle = negative_cycle(edges, points);
      if (!cycle.empty()) {
        axis = static_cast<int>(b);
        return cycle;
      }
    }
    return std::vector<std::uint32_t>{};
  };
  // A tag whose removal leaves the rest consistent is needed, and stays needed
  // in every inconsistent subset; any other one goes.
  std::vector<std::uint32_t> needed;
  for (;;) {
    auto next = std::find_if(conflict.begin(), conflict.end(), [&](std::uint32_t t) {
      return std::find(needed.begin(), needed.end(), t) == needed.end();
    });
    if (next == conflict.end()) return conflict;
    std::vector<std::uint32_t> trial = conflict;
    trial.erase(trial.begin() + (next - conflict.begin()));
    std::vector<std::uint32_t> smaller = cycle_among(trial);
    if (smaller.empty()) {
      needed.push_back(*next);
    } else {
      conflict = std::move(smaller);
    }
  }
}

}  // namespace araplus
