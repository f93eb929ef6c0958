#pragma once

// HPS_SIMD_CLONES before a function compiles it three times, for AVX-512,
// AVX2 and the x86-64 baseline; the loader picks the widest the CPU has. For
// the few loops over 10^5–10^7 doubles (the surrogate analysis) that GCC
// vectorizes well. Only for loops whose result does not depend on the
// vector width: lane-wise arithmetic, comparisons, minima and maxima, sums
// of integers, never a floating-point sum whose order would change with it.
//
// The clones are chosen by an ifunc resolver while the program is loaded,
// before a sanitizer's runtime is set up: sanitized builds use one version.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define HPS_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HPS_SIMD_CLONES
#endif
