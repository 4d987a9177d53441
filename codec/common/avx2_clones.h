#pragma once
// LTMC_AVX2_CLONES before a function builds it twice, for AVX2 and for the baseline, and picks one
// when the library loads, by what the processor has. For the decoder's loops over every vertex or
// every entry of the factor: AVX2's 256-bit vectors do four doubles in one instruction where SSE2
// does two. Never with FMA (which AVX2 alone does not enable): every product and sum is rounded
// as in the baseline, so the frames are bit for bit the same on any processor.
//
// Only with GCC on x86-64 Linux, and not under GCC's ThreadSanitizer: it instruments the clones'
// resolver, which the dynamic loader runs while it relocates libltmc (an IRELATIVE relocation),
// before the sanitizer has started, and its __tsan_func_entry then reads a thread state that does
// not exist yet: every program linking the library crashed while it loaded.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__gnu_linux__) && \
    !defined(__SANITIZE_THREAD__)
#define LTMC_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define LTMC_AVX2_CLONES
#endif
