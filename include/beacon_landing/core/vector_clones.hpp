#pragma once
/*! \file vector_clones.hpp
 *  BEACON_LANDING_VECTOR_CLONES marks a hot loop for GCC's function multi-versioning: the one
 *  source is compiled twice, for the generic x86-64 target (SSE2) and for AVX2, and the dynamic
 *  loader picks the clone the CPU can run. The detector's passes and the per-particle loops run
 *  a third faster on AVX2 (bench/benchmarks.cpp).
 *
 *  Why not -mavx2 for the whole library: it changes Eigen's alignment of fixed-size types, so
 *  the core would no longer share an ABI with code compiled without it, and the binary would not
 *  run on a CPU without AVX2. Marked functions are file-local and take no Eigen type whose
 *  layout depends on the target. The AVX2 target does not include FMA, so no multiply-add is
 *  contracted and both clones compute the same bits.
 *
 *  Elsewhere (clang, which does not clone templates, the sanitizer builds, other CPUs) the macro
 *  is empty and the code is compiled once for the target.
 */

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define BEACON_LANDING_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define BEACON_LANDING_VECTOR_CLONES
#endif
