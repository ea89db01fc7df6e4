/* This machine's clock and floating-point peak, measured, for the "fraction of peak" figures of
 * bench_rhs. Prints one Markdown table (or `--tiny`: a very short run for the smoke test).
 *
 * - Clock: a chain of dependent integer additions (one cycle each on every x86-64 core) timed
 *   against CLOCK_MONOTONIC, so a boosted or throttled clock is what is measured.
 * - Peak of the code this project builds: the release build targets plain x86-64 (SSE2,
 *   2 doubles per register, no FMA): independent multiply and add chains on 2-wide vectors.
 * - Peak of the hardware: AVX-512 fused multiply-adds on 8-wide vectors (compiled for that
 *   target only inside one function and run only when the CPU has AVX-512F).
 * Each kernel uses enough independent accumulators to cover the latency (12 registers), one
 * core, best of several repeats (the machine is shared). */
#include <stdio.h>
#include <string.h>
#include <time.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HAVE_X86 1
#else
#define HAVE_X86 0
#endif

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* cycles per second from 16 dependent adds per iteration */
static double clock_hz(long iters)
{
#if HAVE_X86
    unsigned long x = 0;
    const double t0 = now();
    for (long i = 0; i < iters; i++) {
        __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                         "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                         "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                         "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
                         : "+r"(x));
    }
    const double t = now() - t0;
    return x == 16ul * (unsigned long)iters ? 16.0 * (double)iters / t : 0.0;
#else
    (void)iters;
    return 0.0;
#endif
}

typedef double v2d __attribute__((vector_size(16)));

/* 12 independent chains x = x * a + b (one multiply and one add, 2 doubles each): 48 flops
 * per iteration in the default SSE2 code generation. */
static double sse2_gflops(long iters)
{
    v2d x[12];
    const v2d a = {0.999999, 0.999999}, b = {1e-7, 1e-7};
    for (int k = 0; k < 12; k++) x[k] = (v2d){1.0 + k, 2.0 + k};
    const double t0 = now();
    for (long i = 0; i < iters; i++)
        for (int k = 0; k < 12; k++) x[k] = x[k] * a + b;
    const double t = now() - t0;
    volatile double sink = 0.0;
    for (int k = 0; k < 12; k++) sink += x[k][0] + x[k][1];
    (void)sink;
    return 48.0 * (double)iters / t * 1e-9;
}

#if HAVE_X86
/* 12 independent 8-wide FMA chains: 192 flops per iteration. */
__attribute__((target("avx512f,fma"))) static double avx512_gflops(long iters)
{
    __m512d x[12];
    const __m512d a = _mm512_set1_pd(0.999999), b = _mm512_set1_pd(1e-7);
    for (int k = 0; k < 12; k++) x[k] = _mm512_set1_pd(1.0 + k);
    const double t0 = now();
    for (long i = 0; i < iters; i++)
        for (int k = 0; k < 12; k++) x[k] = _mm512_fmadd_pd(x[k], a, b);
    const double t = now() - t0;
    double s = 0.0;
    for (int k = 0; k < 12; k++) s += _mm512_reduce_add_pd(x[k]);
    volatile double sink = s;
    (void)sink;
    return 192.0 * (double)iters / t * 1e-9;
}
#endif

static double best_of(double (*f)(long), long iters, int reps)
{
    double b = 0.0;
    for (int r = 0; r < reps; r++) {
        const double v = f(iters);
        if (v > b) b = v;
    }
    return b;
}

int main(int argc, char **argv)
{
    const int tiny = argc > 1 && strcmp(argv[1], "--tiny") == 0;
    const long it = tiny ? 10000 : 20000000;
    const int reps = tiny ? 1 : 7;
    const double hz = best_of(clock_hz, it, reps);
    const double sse2 = best_of(sse2_gflops, it, reps);
    printf("| quantity | measured (one core) | per cycle |\n|---|---|---|\n");
    printf("| clock | %.3f GHz | |\n", hz * 1e-9);
    printf("| SSE2 multiply + add, 2-wide (what the release build emits) | %.2f GFLOP/s | %.2f flops |\n", sse2,
           hz > 0 ? sse2 * 1e9 / hz : 0.0);
    double avx = 0.0;
#if HAVE_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) {
        avx = best_of(avx512_gflops, it, reps);
        printf("| AVX-512 FMA, 8-wide (the hardware's peak) | %.2f GFLOP/s | %.2f flops |\n", avx,
               hz > 0 ? avx * 1e9 / hz : 0.0);
    } else {
        printf("| AVX-512 FMA | not available on this CPU | |\n");
    }
#else
    printf("| AVX-512 FMA | not available on this CPU | |\n");
#endif
    printf("\nPEAK clock_ghz=%.4f sse2_gflops=%.3f avx512_gflops=%.3f\n", hz * 1e-9, sse2, avx);
    return 0;
}
