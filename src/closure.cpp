// SPDX-License-Identifier: MIT
#include "araplus/closure.h"

#include <immintrin.h>

#include <algorithm>
#include <atomic>
#include <barrier>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <thread>
#include <vector>

#include "araplus/edges.h"

namespace araplus {
namespace {

// Inside the tiled kernel infinity is the finite stand-in kBig, so that the inner
// loops add without testing. Finite entries are simple-path sums within
// [-2^60, 2^60] (the magnitude guard, edges.h); an entry reached only
// through a stand-in is at least kBig - 2^60. So every sum of two entries
// stays below 2 kBig < 2^63, and anything at or above kThreshold is infinite.
constexpr std::int64_t kBig = std::int64_t{3} << 60;
constexpr std::int64_t kThreshold = std::int64_t{3} << 59;

constexpr int kB = 32;                 // tile side
constexpr std::size_t kTiledMin = 64;  // smaller matrices are closed in one block (close_small)
constexpr std::size_t kThreadMin = 256;

// Vector types of the three levels (GCC vector extensions; the compiler lowers
// them to the instructions of the function's target).
typedef std::int64_t s2 __attribute__((vector_size(16)));
typedef std::uint64_t u2 __attribute__((vector_size(16)));
typedef std::int64_t s4 __attribute__((vector_size(32)));
typedef std::uint64_t u4 __attribute__((vector_size(32)));
typedef std::int64_t s8 __attribute__((vector_size(64)));
typedef std::uint64_t u8 __attribute__((vector_size(64)));

struct Lanes2 {
  using S = s2;
  using U = u2;
  static constexpr int W = 2;
};
struct Lanes4 {
  using S = s4;
  using U = u4;
  static constexpr int W = 4;
};
struct Lanes8 {
  using S = s8;
  using U = u8;
  static constexpr int W = 8;
};

#define ARAPLUS_INLINE [[gnu::always_inline]] inline

// Every lane of `out` set to `x` (through a reference: no vector crosses a call).
template <class L>
ARAPLUS_INLINE void splat(typename L::U& out, std::int64_t x) {
  // Lane 0, then a shuffle: GCC 12 lowers this to one broadcast, while `U{} + x`
  // becomes one masked broadcast per lane.
#if defined(__clang__)
  // Clang has no __builtin_shuffle, and lowers the scalar form to one broadcast.
  out = typename L::U{} + static_cast<std::uint64_t>(x);
#else
  typename L::U v{};
  v[0] = static_cast<std::uint64_t>(x);
  out = __builtin_shuffle(v, typename L::U{});
#endif
}

// x ⊕ y for every lane of y: with `even = x & ~1` and `mask = x | ~1`,
// `(y & mask) + even` is `x + y - ((x | y) & 1)`. Unsigned, so that the lanes
// holding INT64_MAX (masked by the caller) wrap instead of overflowing.
template <class L>
ARAPLUS_INLINE void relax_row_impl(std::int64_t* row, const std::int64_t* through, std::int64_t via,
                                   std::size_t n) {
  using S = typename L::S;
  using U = typename L::U;
  constexpr int W = L::W;
  U even;
  splat<L>(even, via & ~std::int64_t{1});
  U mask;
  splat<L>(mask, via | ~std::int64_t{1});
  U inf;
  splat<L>(inf, kRawInf);
  std::size_t j = 0;
  for (; j + W <= n; j += W) {
    U t;
    S c;
    std::memcpy(&t, through + j, sizeof t);
    std::memcpy(&c, row + j, sizeof c);
    const S s = reinterpret_cast<S>((t & mask) + even);
    c = ((t != inf) & (s < c)) ? s : c;
    std::memcpy(row + j, &c, sizeof c);
  }
  for (; j < n; ++j) {
    if (through[j] == kRawInf) continue;
    const std::int64_t s = add_raw(via, through[j]);
    if (s < row[j]) row[j] = s;
  }
}

// The scalar loop of relax_row, logging each lowered entry (column, old value).
ARAPLUS_INLINE std::size_t relax_log_scalar(std::int64_t* row, const std::int64_t* through,
                                            std::int64_t via, std::size_t j, std::size_t n,
                                            std::uint32_t* columns, std::int64_t* old,
                                            std::size_t k) {
  for (; j < n; ++j) {
    if (through[j] == kRawInf) continue;
    const std::int64_t s = add_raw(via, through[j]);
    if (s < row[j]) {
      columns[k] = static_cast<std::uint32_t>(j);
      old[k++] = row[j];
      row[j] = s;
    }
  }
  return k;
}

// C = min(C, A ⊗ B) on kB x kB tiles (row-major, kB wide), stand-in infinities.
// C may alias A or B: an entry read after its update is still a valid bound,
// and the min-plus product with a closed diagonal tile needs no order.
template <class L, int R>
ARAPLUS_INLINE void minplus_impl(std::int64_t* c, const std::int64_t* a, const std::int64_t* b) {
  using S = typename L::S;
  using U = typename L::U;
  constexpr int W = L::W;
  constexpr int NV = kB / W;
  for (int i0 = 0; i0 < kB; i0 += R) {
    S acc[R][NV];
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r) {
#pragma GCC unroll 16
      for (int v = 0; v < NV; ++v) std::memcpy(&acc[r][v], c + (i0 + r) * kB + v * W, sizeof(S));
    }
    for (int k = 0; k < kB; ++k) {
#pragma GCC unroll 16
      for (int r = 0; r < R; ++r) {
        const std::int64_t x = a[(i0 + r) * kB + k];
        U even, mask;
        splat<L>(even, x & ~std::int64_t{1});
        splat<L>(mask, x | ~std::int64_t{1});
#pragma GCC unroll 16
        for (int v = 0; v < NV; ++v) {
          U t;
          std::memcpy(&t, b + k * kB + v * W, sizeof t);
          const S s = reinterpret_cast<S>((t & mask) + even);
          acc[r][v] = s < acc[r][v] ? s : acc[r][v];
        }
      }
    }
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r) {
#pragma GCC unroll 16
      for (int v = 0; v < NV; ++v) std::memcpy(c + (i0 + r) * kB + v * W, &acc[r][v], sizeof(S));
    }
  }
}

// Floyd-Warshall on the n x w row-major matrix `d` (w a whole number of
// vectors; the columns from n on, stand-ins, are carried along unread), with
// stand-in infinities and the plain loop's check of the diagonal after each k.
// False on a negative cycle.
template <class L>
ARAPLUS_INLINE bool close_rows_impl(std::int64_t* d, std::size_t n, std::size_t w) {
  using S = typename L::S;
  using U = typename L::U;
  constexpr int W = L::W;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t* bk = d + k * w;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t x = d[i * w + k];
      if (x >= kThreshold) continue;
      U even;
      splat<L>(even, x & ~std::int64_t{1});
      U mask;
      splat<L>(mask, x | ~std::int64_t{1});
      std::int64_t* ci = d + i * w;
#pragma GCC unroll 16
      for (std::size_t j = 0; j < w; j += W) {
        U t;
        S cv;
        std::memcpy(&t, bk + j, sizeof t);
        std::memcpy(&cv, ci + j, sizeof cv);
        const S s = reinterpret_cast<S>((t & mask) + even);
        cv = s < cv ? s : cv;
        std::memcpy(ci + j, &cv, sizeof cv);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (d[i * w + i] < kRawZero) return false;
    }
  }
  return true;
}

// A matrix of fewer than kTiledMin points, closed in one padded block on the
// stack with stand-ins for infinity: one call into the kernel for the whole
// closure, where a call per row (or the plain loop's tests per entry) cost more
// than the arithmetic at these sizes. The rows are copied in and out a vector at
// a time, the last vector of a row overlapping the one before (so that no access
// leaves the row), and the kernel's row width is fixed for 8 and 16 columns.
template <class L>
ARAPLUS_INLINE bool close_small_impl(const std::int64_t* in, std::int64_t* out, std::size_t n,
                                     std::size_t stride) {
  using S = typename L::S;
  using U = typename L::U;
  constexpr std::size_t W = L::W;
  constexpr std::size_t kLanes = 8;  // a multiple of every level's lanes
  const std::size_t w = (n + kLanes - 1) / kLanes * kLanes;
  alignas(64) std::int64_t d[kTiledMin * kTiledMin];
  U inf_u, big_u, threshold_u;
  splat<L>(inf_u, kRawInf);
  splat<L>(big_u, kBig);
  splat<L>(threshold_u, kThreshold);
  const S inf = reinterpret_cast<S>(inf_u), big = reinterpret_cast<S>(big_u),
          threshold = reinterpret_cast<S>(threshold_u);
  auto copy_in = [&](const std::int64_t* src, std::int64_t* dst) {
    S v;
    std::memcpy(&v, src, sizeof v);
    v = v == inf ? big : v;
    std::memcpy(dst, &v, sizeof v);
  };
  auto copy_out = [&](const std::int64_t* src, std::int64_t* dst) {
    S v;
    std::memcpy(&v, src, sizeof v);
    v = v >= threshold ? inf : v;
    std::memcpy(dst, &v, sizeof v);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t* src = in + i * stride;
    std::int64_t* dst = d + i * w;
    for (std::size_t j = n / W * W; j < w; j += W) std::memcpy(dst + j, &big, sizeof big);
    if (n < W) {
      for (std::size_t j = 0; j < n; ++j) dst[j] = src[j] == kRawInf ? kBig : src[j];
      continue;
    }
    std::size_t j = 0;
    for (; j + W <= n; j += W) copy_in(src + j, dst + j);
    if (j < n) copy_in(src + n - W, dst + n - W);
  }
  const bool ok = w == 8    ? close_rows_impl<L>(d, n, 8)
                  : w == 16 ? close_rows_impl<L>(d, n, 16)
                            : close_rows_impl<L>(d, n, w);
  if (!ok) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t* src = d + i * w;
    std::int64_t* dst = out + i * stride;
    if (n < W) {
      for (std::size_t j = 0; j < n; ++j) dst[j] = src[j] >= kThreshold ? kRawInf : src[j];
      continue;
    }
    std::size_t j = 0;
    for (; j + W <= n; j += W) copy_out(src + j, dst + j);
    if (j < n) copy_out(src + n - W, dst + n - W);
  }
  return true;
}

// One diagonal tile of the tiled kernel.
template <class L>
ARAPLUS_INLINE bool close_tile_impl(std::int64_t* d) {
  return close_rows_impl<L>(d, kB, kB);
}

struct Kernels {
  void (*relax_row)(std::int64_t*, const std::int64_t*, std::int64_t, std::size_t);
  std::size_t (*relax_row_log)(std::int64_t*, const std::int64_t*, std::int64_t, std::size_t,
                               std::uint32_t*, std::int64_t*);
  void (*minplus)(std::int64_t*, const std::int64_t*, const std::int64_t*);
  bool (*close_tile)(std::int64_t*);
  bool (*close_small)(const std::int64_t*, std::int64_t*, std::size_t, std::size_t);
  const char* name;
};

[[gnu::target("arch=x86-64-v4")]] void relax_row_v4(std::int64_t* r, const std::int64_t* t,
                                                    std::int64_t v, std::size_t n) {
  relax_row_impl<Lanes8>(r, t, v, n);
}
// relax_row with a log of what it lowers. Intrinsics here, since GCC
// scalarises the vector-extension form of the mask test.
[[gnu::target("arch=x86-64-v4")]] std::size_t relax_row_log_v4(std::int64_t* row,
                                                               const std::int64_t* through,
                                                               std::int64_t via, std::size_t n,
                                                               std::uint32_t* columns,
                                                               std::int64_t* old) {
  const __m512i even = _mm512_set1_epi64(via & ~std::int64_t{1});
  const __m512i mask = _mm512_set1_epi64(via | ~std::int64_t{1});
  const __m512i inf = _mm512_set1_epi64(kRawInf);
  std::size_t j = 0, k = 0;
  for (; j + 8 <= n; j += 8) {
    const __m512i t = _mm512_loadu_si512(through + j);
    const __m512i c = _mm512_loadu_si512(row + j);
    const __m512i s = _mm512_add_epi64(_mm512_and_si512(t, mask), even);
    unsigned lower = _mm512_mask_cmplt_epi64_mask(_mm512_cmpneq_epi64_mask(t, inf), s, c);
    if (lower == 0) continue;
    const __mmask8 m = static_cast<__mmask8>(lower);
    while (lower != 0) {
      const int l = __builtin_ctz(lower);
      lower &= lower - 1;
      columns[k] = static_cast<std::uint32_t>(j + l);
      old[k++] = row[j + l];
    }
    _mm512_mask_storeu_epi64(row + j, m, s);
  }
  return relax_log_scalar(row, through, via, j, n, columns, old, k);
}
[[gnu::target("arch=x86-64-v3")]] std::size_t relax_row_log_v3(std::int64_t* row,
                                                               const std::int64_t* through,
                                                               std::int64_t via, std::size_t n,
                                                               std::uint32_t* columns,
                                                               std::int64_t* old) {
  const __m256i even = _mm256_set1_epi64x(via & ~std::int64_t{1});
  const __m256i mask = _mm256_set1_epi64x(via | ~std::int64_t{1});
  const __m256i inf = _mm256_set1_epi64x(kRawInf);
  std::size_t j = 0, k = 0;
  for (; j + 4 <= n; j += 4) {
    const __m256i t = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(through + j));
    const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + j));
    const __m256i s = _mm256_add_epi64(_mm256_and_si256(t, mask), even);
    const __m256i upd = _mm256_andnot_si256(_mm256_cmpeq_epi64(t, inf), _mm256_cmpgt_epi64(c, s));
    unsigned lower = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(upd)));
    if (lower == 0) continue;
    while (lower != 0) {
      const int l = __builtin_ctz(lower);
      lower &= lower - 1;
      columns[k] = static_cast<std::uint32_t>(j + l);
      old[k++] = row[j + l];
    }
    _mm256_maskstore_epi64(reinterpret_cast<long long*>(row + j), upd, s);
  }
  return relax_log_scalar(row, through, via, j, n, columns, old, k);
}
std::size_t relax_row_log_base(std::int64_t* row, const std::int64_t* through, std::int64_t via,
                               std::size_t n, std::uint32_t* columns, std::int64_t* old) {
  return relax_log_scalar(row, through, via, 0, n, columns, old, 0);
}
[[gnu::target("arch=x86-64-v4")]] void minplus_v4(std::int64_t* c, const std::int64_t* a,
                                                  const std::int64_t* b) {
  minplus_impl<Lanes8, 4>(c, a, b);
}
[[gnu::target("arch=x86-64-v4")]] bool close_tile_v4(std::int64_t* d) {
  return close_tile_impl<Lanes8>(d);
}
[[gnu::target("arch=x86-64-v4")]] bool close_small_v4(const std::int64_t* in, std::int64_t* out,
                                                      std::size_t n, std::size_t stride) {
  return close_small_impl<Lanes8>(in, out, n, stride);
}
[[gnu::target("arch=x86-64-v3")]] void relax_row_v3(std::int64_t* r, const std::int64_t* t,
                                                    std::int64_t v, std::size_t n) {
  relax_row_impl<Lanes4>(r, t, v, n);
}
[[gnu::target("arch=x86-64-v3")]] void minplus_v3(std::int64_t* c, const std::int64_t* a,
                                                  const std::int64_t* b) {
  minplus_impl<Lanes4, 1>(c, a, b);
}
[[gnu::target("arch=x86-64-v3")]] bool close_tile_v3(std::int64_t* d) {
  return close_tile_impl<Lanes4>(d);
}
[[gnu::target("arch=x86-64-v3")]] bool close_small_v3(const std::int64_t* in, std::int64_t* out,
                                                      std::size_t n, std::size_t stride) {
  return close_small_impl<Lanes4>(in, out, n, stride);
}
void relax_row_base(std::int64_t* r, const std::int64_t* t, std::int64_t v, std::size_t n) {
  relax_row_impl<Lanes2>(r, t, v, n);
}
void minplus_base(std::int64_t* c, const std::int64_t* a, const std::int64_t* b) {
  minplus_impl<Lanes2, 1>(c, a, b);
}
bool close_tile_base(std::int64_t* d) { return close_tile_impl<Lanes2>(d); }
bool close_small_base(const std::int64_t* in, std::int64_t* out, std::size_t n,
                      std::size_t stride) {
  return close_small_impl<Lanes2>(in, out, n, stride);
}

constexpr Kernels kV4{relax_row_v4,  relax_row_log_v4, minplus_v4,
                      close_tile_v4, close_small_v4,   "x86-64-v4"};
constexpr Kernels kV3{relax_row_v3,  relax_row_log_v3, minplus_v3,
                      close_tile_v3, close_small_v3,   "x86-64-v3"};
constexpr Kernels kBase{relax_row_base,  relax_row_log_base, minplus_base,
                        close_tile_base, close_small_base,   "baseline"};

bool supports(const char* isa) {
  __builtin_cpu_init();
  if (std::strcmp(isa, "x86-64-v4") == 0) {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
           supports("x86-64-v3");
  }
  if (std::strcmp(isa, "x86-64-v3") == 0) {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2") &&
           __builtin_cpu_supports("fma") && __builtin_cpu_supports("popcnt") &&
           __builtin_cpu_supports("sse4.2");
  }
  return std::strcmp(isa, "baseline") == 0;
}

const Kernels* best() {
  if (supports("x86-64-v4")) return &kV4;
  if (supports("x86-64-v3")) return &kV3;
  return &kBase;
}

std::atomic<const Kernels*>& current() {
  static std::atomic<const Kernels*> k{best()};
  return k;
}

const Kernels& kernels() { return *current().load(std::memory_order_relaxed); }

struct AlignedFree {
  void operator()(std::int64_t* p) const { ::operator delete[](p, std::align_val_t{64}); }
};

// The matrix as nb x nb tiles of kB x kB, padded with isolated points. The
// storage is kept per thread and reused, so that repeated closures of the same
// size touch no fresh pages (page faults cost more than the copy itself).
class Tiles {
 public:
  explicit Tiles(std::size_t n) : nb_((n + kB - 1) / kB) {
    thread_local std::unique_ptr<std::int64_t[], AlignedFree> storage;
    thread_local std::size_t capacity = 0;
    const std::size_t count = nb_ * nb_ * kB * kB;
    if (count > capacity) {
      storage.reset();
      storage.reset(static_cast<std::int64_t*>(
          ::operator new[](count * sizeof(std::int64_t), std::align_val_t{64})));
      capacity = count;
    }
    data_ = storage.get();
  }
  std::size_t blocks() const { return nb_; }
  std::int64_t* tile(std::size_t ib, std::size_t jb) const {
    return data_ + (ib * nb_ + jb) * kB * kB;
  }

 private:
  std::size_t nb_;
  std::int64_t* data_;
};

bool all_infinite(const std::int64_t* t) {
  for (int i = 0; i < kB * kB; ++i) {
    if (t[i] < kThreshold) return false;
  }
  return true;
}

// Blocked Floyd-Warshall: per stage kb, close the diagonal tile (phase 1), then
// its tile row and column against it (phase 2), then every other tile through
// them (phase 3). A negative cycle first shows on a diagonal at the stage of its
// highest block, in phase 1; stopping there keeps every entry bounded.
bool close_tiled(Tiles& t, unsigned threads) {
  const Kernels& ker = kernels();
  const std::size_t nb = t.blocks();
  std::vector<char> row_inf(nb), col_inf(nb);
  // Two flags, since a thread may read the end-of-stage one after another thread
  // has gone on to the next stage's phase 1; each is read only after the barrier
  // that follows its writes, and written again only after every thread has read it.
  std::atomic<bool> tile_failed{false}, stage_failed{false};
  std::barrier sync(static_cast<std::ptrdiff_t>(threads));
  auto work = [&](unsigned self) {
    auto wait = [&] {
      if (threads > 1) sync.arrive_and_wait();
    };
    for (std::size_t kb = 0; kb < nb; ++kb) {
      if (self == 0 && !ker.close_tile(t.tile(kb, kb))) tile_failed.store(true);
      wait();
      if (tile_failed.load()) return;
      const std::int64_t* d = t.tile(kb, kb);
      for (std::size_t q = self; q < 2 * nb; q += threads) {
        const std::size_t b = q / 2;
        if (b == kb) continue;
        if (q % 2 == 0) {
          std::int64_t* c = t.tile(kb, b);
          ker.minplus(c, d, c);
          row_inf[b] = all_infinite(c);
        } else {
          std::int64_t* c = t.tile(b, kb);
          ker.minplus(c, c, d);
          col_inf[b] = all_infinite(c);
        }
      }
      wait();
      for (std::size_t ib = self; ib < nb; ib += threads) {
        if (ib == kb || col_inf[ib]) continue;
        const std::int64_t* a = t.tile(ib, kb);
        for (std::size_t jb = 0; jb < nb; ++jb) {
          if (jb == kb || row_inf[jb]) continue;
          ker.minplus(t.tile(ib, jb), a, t.tile(kb, jb));
        }
        const std::int64_t* diag = t.tile(ib, ib);
        for (int i = 0; i < kB; ++i) {
          if (diag[i * kB + i] < kRawZero) stage_failed.store(true);
        }
      }
      wait();
      if (stage_failed.load()) return;
    }
  };
  std::vector<std::jthread> pool;
  for (unsigned s = 1; s < threads; ++s) pool.emplace_back(work, s);
  work(0);
  pool.clear();  // joins
  return !tile_failed.load() && !stage_failed.load();
}

}  // namespace

unsigned kernel_threads(ClosureOptions opt, std::size_t n, std::size_t units) {
  unsigned threads = opt.threads;
  if (threads == 0) {
    threads = n >= kThreadMin ? std::max(1u, std::thread::hardware_concurrency()) : 1u;
  }
  return static_cast<unsigned>(
      std::clamp<std::size_t>(threads, 1, std::min<std::size_t>(units, 64)));
}

bool close_matrix(std::int64_t* m, std::size_t n, std::size_t stride, ClosureOptions opt) {
  return close_matrix(m, m, n, stride, opt);
}

bool close_matrix(const std::int64_t* in, std::int64_t* out, std::size_t n, std::size_t stride,
                  ClosureOptions opt) {
  if (n < kTiledMin) return kernels().close_small(in, out, n, stride);
  const std::int64_t* m = in;
  Tiles t(n);
  const std::size_t nb = t.blocks();
  for (std::size_t i = 0; i < nb * kB; ++i) {
    const std::size_t ib = i / kB, r = i % kB;
    for (std::size_t jb = 0; jb < nb; ++jb) {
      std::int64_t* dst = t.tile(ib, jb) + r * kB;
      for (int c = 0; c < kB; ++c) {
        const std::size_t j = jb * kB + c;
        std::int64_t v;
        if (i < n && j < n) {
          v = m[i * stride + j];
          if (v == kRawInf) v = kBig;
        } else {
          v = i == j ? kRawZero : kBig;
        }
        dst[c] = v;
      }
    }
  }
  const unsigned threads = kernel_threads(opt, n, nb);
  if (!close_tiled(t, threads)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ib = i / kB, r = i % kB;
    for (std::size_t j = 0; j < n; ++j) {
      const std::int64_t v = t.tile(ib, j / kB)[r * kB + j % kB];
      out[i * stride + j] = v >= kThreshold ? kRawInf : v;
    }
  }
  return true;
}

bool close_matrix_plain(std::int64_t* m, std::size_t n, std::size_t stride) {
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t* row_k = m + k * stride;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t d_ik = m[i * stride + k];
      if (d_ik == kRawInf) continue;
      std::int64_t* row_i = m + i * stride;
      for (std::size_t j = 0; j < n; ++j) {
        if (row_k[j] == kRawInf) continue;
        const std::int64_t s = add_raw(d_ik, row_k[j]);
        if (s < row_i[j]) row_i[j] = s;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (m[i * stride + i] < kRawZero) return false;
    }
  }
  return true;
}

void relax_row(std::int64_t* row, const std::int64_t* through, std::int64_t via, std::size_t n) {
  kernels().relax_row(row, through, via, n);
}

std::size_t relax_row_log(std::int64_t* row, const std::int64_t* through, std::int64_t via,
                          std::size_t n, std::uint32_t* columns, std::int64_t* old) {
  return kernels().relax_row_log(row, through, via, n, columns, old);
}

const char* closure_isa() { return kernels().name; }

bool set_closure_isa(const char* isa) {
  if (!supports(isa)) return false;
  current().store(std::strcmp(isa, "x86-64-v4") == 0   ? &kV4
                  : std::strcmp(isa, "x86-64-v3") == 0 ? &kV3
                                                       : &kBase);
  return true;
}

}  // namespace araplus
