#pragma once
// The solver's hot loops are compiled twice on x86-64 with GCC: for the baseline instruction
// set and for x86-64-v3 (AVX2), the one chosen when the program starts (an ifunc), so the
// binary runs everywhere and uses the wider units where they exist. solve/cycle.cpp is compiled
// without contracting products and sums into FMA (src/CMakeLists.txt), so both compute the same
// roundings: results do not depend on the machine's instruction set. Measured on the
// 20,000-particle bonded benchmark, 2 threads: 7.1e6 particle-steps/s baseline, 7.6e6 with the
// clone (8.4e6 with FMA contractions, which change every chaotic realisation); x86-64-v4
// (AVX-512) was slower, 6.6e6, so it is not among the clones.
//
// A clone must not call into code compiled for the other set, so each cloned function is
// flattened: everything it calls that can be inlined is, and compiled with the clone's set.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RJ_BASELINE_ONLY)
#define RJ_HOT_LOOP [[gnu::target_clones("arch=x86-64-v3", "default"), gnu::flatten]]
#else
#define RJ_HOT_LOOP [[gnu::flatten]]
#endif
