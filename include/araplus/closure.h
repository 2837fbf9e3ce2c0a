// SPDX-License-Identifier: MIT
// The all-pairs closure kernels behind Stn: Floyd-Warshall on a dense matrix of
// raw bounds (`2c + weak`, infinity = INT64_MAX), fast and plain, and the row
// relaxation of incremental propagation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace araplus {

/// How `close_matrix` may run: `threads == 0` lets it choose (both cores for large
/// matrices); 1 keeps it on the calling thread.
struct ClosureOptions {
  unsigned threads = 0;
};

/// The one thread rule of the kernels (dense and Johnson): `opt.threads` when
/// given, else every core for `n >= 256` points and one below; then at least 1
/// and at most `units` (the kernel's parallel work items) and 64.
unsigned kernel_threads(ClosureOptions opt, std::size_t n, std::size_t units);

/// Closes the `n x n` matrix at `m` (row `i` at `m + i * stride`) in place: every
/// entry becomes the tightest bound implied by the matrix, exactly (integers).
///
/// Precondition: the diagonal is `Bound::zero()` (raw 1) or tighter, and the
/// finite entries obey the magnitude invariant of Stn (the sum of their |raw| is
/// at most 2^60), so that no sum formed can overflow. Returns true when the matrix
/// has no negative cycle; the result is then identical, bit for bit, to
/// `close_matrix_plain`. Returns false on a negative cycle, detected at the block
/// stage that closes it (entries stay simple-path bounded, as in the plain loop);
/// the matrix then holds unspecified bounds (the caller restores it).
///
/// Cache-blocked (32 x 32 tiles in a padded copy), vectorised for the best of
/// x86-64-v4 (AVX-512), v3 (AVX2) and the baseline that the processor runs,
/// chosen once at run time, and threaded by tile rows for large matrices (n >= 256
/// with `threads == 0`). The padded copy is kept per calling thread and reused
/// (about 8 (n + 31)^2 bytes, freed when the thread ends).
bool close_matrix(std::int64_t* m, std::size_t n, std::size_t stride, ClosureOptions opt = {});

/// Like `close_matrix`, but reads the open matrix at `in` and writes the closure
/// to `out` (both `n x n`, row `i` at `+ i * stride`), leaving `in` unchanged;
/// `in == out` is allowed and is `close_matrix`. On false `out` holds unspecified
/// bounds and `in` is still unchanged. Lets a caller keep the old matrix for an
/// undo without copying it.
bool close_matrix(const std::int64_t* in, std::int64_t* out, std::size_t n, std::size_t stride,
                  ClosureOptions opt = {});

/// The plain triple loop (k, i, j), skipping infinite entries, with a negative
/// cycle check on the diagonal after each k; the reference for `close_matrix`.
/// Same precondition; on false the matrix holds the state at that stage.
bool close_matrix_plain(std::int64_t* m, std::size_t n, std::size_t stride);

/// `row[j] = min(row[j], via + through[j])` for every finite `through[j]`, `j < n`
/// (raw bound addition: strict when either is). Precondition: `via` finite and the
/// sums within range (the magnitude invariant). Vectorised like `close_matrix`.
void relax_row(std::int64_t* row, const std::int64_t* through, std::int64_t via, std::size_t n);

/// `relax_row`, recording what it changes: for each entry `row[j]` it lowers,
/// `columns[k] = j` and `old[k]` = the value before, in increasing `j`. Returns
/// the number of entries changed. Precondition: as `relax_row`, and `columns` and
/// `old` have room for `n` entries. Used for the undo log of incremental addition.
std::size_t relax_row_log(std::int64_t* row, const std::int64_t* through, std::int64_t via,
                          std::size_t n, std::uint32_t* columns, std::int64_t* old);

/// The name of the instruction level the kernels run at: "x86-64-v4",
/// "x86-64-v3" or "baseline".
const char* closure_isa();

/// Makes the kernels run at `isa` ("x86-64-v4", "x86-64-v3" or "baseline") from
/// now on, for tests and benchmarks; all levels give identical results. Returns
/// false, changing nothing, when the processor lacks the level or the name is
/// unknown. Not to be called while a closure runs on another thread.
bool set_closure_isa(const char* isa);

}  // namespace araplus
