// SPDX-License-Identifier: MIT
// The memory policy of the `ara` process (never of the library, nor of the
// Python bindings, which live in someone else's process).
#pragma once

#include <cstddef>
#include <string>

namespace ara {

/// Prepares the heap for a run that reads `file` (- for standard input): every
/// block from one heap that is not given back mid-run, the first part of it
/// (about 64 bytes per byte of input, from 64 MB to 1 GiB, of address space only)
/// advised to the kernel for huge pages.
///
/// Why: a check touches fresh memory as fast as it computes, and a page fault
/// costs microseconds on a virtual machine. At 4 KB a page, the faults were 40%
/// of `ara check` on a 100 KB file; at 2 MB they are a few hundred in all. Does
/// nothing where the kernel or the C library does not take the advice.
void prepare_heap(const std::string& file);

}  // namespace ara
