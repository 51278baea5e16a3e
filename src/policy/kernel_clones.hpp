// SPSARL_KERNEL_CLONES: GCC compiles a kernel twice, for AVX2 and for the baseline ISA, and the
// loader picks one. This is the one place where a wider ISA is safe for reproducibility, and only
// for kernels in which every output element is its own fixed chain of IEEE operations (a row's
// multiplies and adds in column order, a coefficient-wise tanh): the vector width then changes how
// many elements run at once, never the order of an element's operations. FMA is not enabled and
// -ffp-contract=off forbids contraction, so AVX2 and SSE2 ranks produce the same bits
// (CTest policy.kernel_clones_agree builds the kernels both ways and compares digests).
#pragma once

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(SPSARL_NO_KERNEL_CLONES)
#define SPSARL_KERNEL_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SPSARL_KERNEL_CLONES
#endif
