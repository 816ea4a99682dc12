// Throughput of the instructions the operations' kernels are made of, on one core: what bounds a
// kernel that keeps its rows in the first-level cache (docs/operations.md, "Why these steps cost
// what they cost here"). Each benchmark issues 8 or 12 independent instructions per loop turn,
// written in assembly so that the compiler can neither fold nor reorder them, and reports them
// per second (the "instructions" counter). x86-64 with AVX-512 only; elsewhere it has nothing to
// run.
#include <benchmark/benchmark.h>

namespace {

#if defined(__x86_64__) && defined(__AVX512F__)

#define FATHOM_CLOBBERS                                                                                         \
  "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", "xmm11", "xmm16", \
      "memory"

// Runs `body` (count instructions) once per turn and reports instructions per second.
#define FATHOM_THROUGHPUT(name, count, body)                                  \
  void name(benchmark::State& state) {                                        \
    alignas(64) float buffer[64];                                             \
    for (float& value : buffer) value = 1.0f;                                 \
    /* the operand: 1.0, no subnormals, no early-out square roots */          \
    asm volatile("vbroadcastss (%0), %%zmm16" : : "r"(buffer) : "xmm16");     \
    for (auto _ : state) {                                                    \
      for (int turn = 0; turn < 1000; ++turn)                                 \
        asm volatile(body : : "r"(buffer) : FATHOM_CLOBBERS);                 \
    }                                                                         \
    state.counters["instructions"] = benchmark::Counter(                      \
        double(state.iterations()) * 1000 * count, benchmark::Counter::kIsRate); \
  }                                                                           \
  BENCHMARK(name)

#define TWELVE(op)                                                                                       \
  op " %%zmm16, %%zmm0, %%zmm0\n" op " %%zmm16, %%zmm1, %%zmm1\n" op " %%zmm16, %%zmm2, %%zmm2\n" op     \
     " %%zmm16, %%zmm3, %%zmm3\n" op " %%zmm16, %%zmm4, %%zmm4\n" op " %%zmm16, %%zmm5, %%zmm5\n" op     \
     " %%zmm16, %%zmm6, %%zmm6\n" op " %%zmm16, %%zmm7, %%zmm7\n" op " %%zmm16, %%zmm8, %%zmm8\n" op     \
     " %%zmm16, %%zmm9, %%zmm9\n" op " %%zmm16, %%zmm10, %%zmm10\n" op " %%zmm16, %%zmm11, %%zmm11\n"
#define EIGHT_FROM(op, source, width)                                                                     \
  op " %%" source ", %%" width "0\n" op " %%" source ", %%" width "1\n" op " %%" source ", %%" width "2\n" op \
     " %%" source ", %%" width "3\n" op " %%" source ", %%" width "4\n" op " %%" source ", %%" width "5\n" op \
     " %%" source ", %%" width "6\n" op " %%" source ", %%" width "7\n"

FATHOM_THROUGHPUT(add_double_512, 12, TWELVE("vaddpd"));
FATHOM_THROUGHPUT(multiply_double_512, 12, TWELVE("vmulpd"));
FATHOM_THROUGHPUT(fused_multiply_add_float_512, 12, TWELVE("vfmadd231ps"));
FATHOM_THROUGHPUT(widen_float_to_double_512, 8, EIGHT_FROM("vcvtps2pd", "ymm16", "zmm"));
FATHOM_THROUGHPUT(widen_float_to_double_256, 8, EIGHT_FROM("vcvtps2pd", "xmm16", "ymm"));
FATHOM_THROUGHPUT(narrow_double_to_float_512, 8, EIGHT_FROM("vcvtpd2ps", "zmm16", "ymm"));
FATHOM_THROUGHPUT(square_root_float_512, 8, EIGHT_FROM("vsqrtps", "zmm16", "zmm"));
FATHOM_THROUGHPUT(store_512, 8,
                  "vmovups %%zmm16, (%0)\n vmovups %%zmm16, 64(%0)\n vmovups %%zmm16, 128(%0)\n"
                  " vmovups %%zmm16, 192(%0)\n vmovups %%zmm16, (%0)\n vmovups %%zmm16, 64(%0)\n"
                  " vmovups %%zmm16, 128(%0)\n vmovups %%zmm16, 192(%0)\n");

#endif

}  // namespace

BENCHMARK_MAIN();
