// Whether the machine's two vCPUs are separate cores or hyperthread siblings
// (session 22, issue 11): 16 independent 4-wide FMA chains per thread
// saturate one core's FMA ports, so two threads on sibling hyperthreads
// would share them (about 1x the one-thread rate), on separate cores get 2x.
// Not part of the build (tests/benchmark globs only its own folder):
//   g++ -O3 -march=native -fopenmp tests/benchmark/experiments/saturated_fma.cpp -o /tmp/fma && /tmp/fma
#include <immintrin.h>
#include <omp.h>

#include <cstdio>
#include <initializer_list>

int main() {
  constexpr int kChains = 16;
  for (int threads : {1, 2, 1, 2}) {
    const double t0 = omp_get_wtime();
    double sink = 0;
    const long iters = 400000000L / kChains;
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      __m256d a[kChains];
      for (int k = 0; k < kChains; ++k) a[k] = _mm256_set1_pd(1.0 + k * 1e-9);
      const __m256d m = _mm256_set1_pd(0.999999999), c = _mm256_set1_pd(1e-9);
      for (long i = 0; i < iters; ++i)
        for (int k = 0; k < kChains; ++k) a[k] = _mm256_fmadd_pd(a[k], m, c);
      double s = 0;
      for (int k = 0; k < kChains; ++k) {
        double v[4];
        _mm256_storeu_pd(v, a[k]);
        s += v[0] + v[1] + v[2] + v[3];
      }
      sink += s;
    }
    const double t = omp_get_wtime() - t0;
    std::printf("%d thread(s): %.2f Gflop/s in all (%.3f s; checksum %g)\n", threads,
                threads * 2.0 * 4 * kChains * iters / t / 1e9, t, sink);
  }
}
