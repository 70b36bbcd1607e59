// SPDX-License-Identifier: GPL-2.0-or-later
// Counting heap allocations for the no-allocation tests: the glibc malloc family itself is
// replaced (ViSP's vpArray2D allocates with malloc/realloc, and operator new ends in malloc),
// forwarding to glibc's __libc_* entry points. Include in exactly one source file of a test
// binary. Under AddressSanitizer the malloc family belongs to the sanitizer's runtime: the hook is
// then compiled out (VPPROX_NO_MALLOC_HOOK, set by CMake) and VPPROX_REQUIRE_MALLOC_HOOK() skips
// the test that needs it.
#pragma once

#include <atomic>
#include <cstddef>

#include <gtest/gtest.h>

namespace vpprox_test
{
inline std::atomic<long> g_allocs{0};  //!< allocations by the malloc family since the start
}  // namespace vpprox_test

#ifdef VPPROX_NO_MALLOC_HOOK
#define VPPROX_REQUIRE_MALLOC_HOOK() GTEST_SKIP() << "malloc counting hook disabled under sanitizers"
#else
#define VPPROX_REQUIRE_MALLOC_HOOK() (void)0
extern "C" {
void *__libc_malloc(std::size_t);
void *__libc_calloc(std::size_t, std::size_t);
void *__libc_realloc(void *, std::size_t);
void *malloc(std::size_t n)
{
  ++vpprox_test::g_allocs;
  return __libc_malloc(n);
}
void *calloc(std::size_t n, std::size_t m)
{
  ++vpprox_test::g_allocs;
  return __libc_calloc(n, m);
}
void *realloc(void *p, std::size_t n)
{
  ++vpprox_test::g_allocs;
  return __libc_realloc(p, n);
}
}
#endif
