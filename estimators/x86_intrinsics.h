// SPDX-License-Identifier: Apache-2.0
// The compiler's x86 vector intrinsics, for the files that hold a loop's
// runtime-dispatched paths (simd_path.h): DRIFTLAB_X86_PATHS is defined
// where they exist. Each path's function carries its own target attribute,
// so the rest of the build stays baseline x86-64.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12's AVX-512 conversions start from an undefined register and then
// warn that it may be used uninitialized; it is not.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define DRIFTLAB_X86_PATHS 1
#endif
