// CHOREO_SIMD_CLONES: compile a hot loop twice, for AVX2 and for baseline x86-64, and pick one
// at load time (GCC/Clang function multi-versioning). AVX2 without FMA: the arithmetic is the
// same IEEE operations in the same order, so both versions give identical results; the loops it
// marks vectorise across frames, never across a reduction.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CHOREO_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
// The same, plus an AVX-512 clone, for compute-bound kernels where wider lanes pay (the
// full-rate CQT's filter spectra and its halfband filter). Still no FMA, so every clone agrees.
#define CHOREO_SIMD_CLONES_WIDE __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define CHOREO_SIMD_CLONES
#define CHOREO_SIMD_CLONES_WIDE
#endif
