#pragma once
// Internal: function multiversioning for the FMM's lane loops. The library is built for the
// baseline ISA; a function marked CLOG_SIMD_CLONES is compiled also for AVX2 and AVX-512 and the
// best version for the CPU is picked at load time (GCC on x86-64; elsewhere one version).

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define CLOG_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define CLOG_SIMD_CLONES
#endif
