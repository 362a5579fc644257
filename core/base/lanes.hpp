#pragma once
// A batch of doubles, one per element, for the element kernels that run the
// same arithmetic over several elements at once (SIMD across elements, the
// way LULESH-class codes vectorize). `Lanes` is a GCC/Clang vector type: + − ×
// ÷ act lane by lane, and a double operand is broadcast. The build keeps
// -ffp-contract=off, so each lane computes exactly what the scalar code does
// for that element: batching changes the speed, never a bit of a result.
//
// Geometry helpers written once as templates take T = double (one element)
// or T = Lanes (kLanes elements); the lane_* functions below are the few
// operations C++ does not overload for vectors.
#include <algorithm>
#include <cmath>

#include <immintrin.h>

namespace crater {

#if defined(__AVX512F__)
inline constexpr int kLanes = 8;  // one 512-bit register
#elif defined(__AVX__)
inline constexpr int kLanes = 4;  // one 256-bit register
#else
inline constexpr int kLanes = 2;  // one SSE2 register: no wider type leaks into the ABI
#endif
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));

inline Lanes lanes_of(double value) {
  Lanes v;
  for (int l = 0; l < kLanes; ++l) v[l] = value;
  return v;
}

// f on each lane (a lane has no address, hence the copies into scalars).
template <class F>
inline Lanes lanewise(Lanes a, F f) {
  for (int l = 0; l < kLanes; ++l) {
    const double x = a[l];
    a[l] = f(x);
  }
  return a;
}
template <class F>
inline Lanes lanewise(Lanes a, Lanes b, F f) {
  for (int l = 0; l < kLanes; ++l) {
    const double x = a[l], y = b[l];
    a[l] = f(x, y);
  }
  return a;
}

// std::max / std::min with their NaN behaviour (the first argument wins an
// unordered comparison), std::abs, std::sqrt and std::cbrt, per lane.
inline double lane_max(double a, double b) { return std::max(a, b); }
inline Lanes lane_max(Lanes a, Lanes b) { return lanewise(a, b, [](double x, double y) { return std::max(x, y); }); }
inline double lane_min(double a, double b) { return std::min(a, b); }
inline Lanes lane_min(Lanes a, Lanes b) { return lanewise(a, b, [](double x, double y) { return std::min(x, y); }); }
inline double lane_abs(double a) { return std::abs(a); }
inline Lanes lane_abs(Lanes a) { return lanewise(a, [](double x) { return std::abs(x); }); }
inline double lane_sqrt(double a) { return std::sqrt(a); }
// The packed square root (correctly rounded, as std::sqrt is): lane by lane,
// std::sqrt compiles to a scalar root and an errno check per lane.
inline Lanes lane_sqrt(Lanes a) {
#if defined(__AVX512F__)
  return _mm512_sqrt_pd(a);
#elif defined(__AVX__)
  return _mm256_sqrt_pd(a);
#else
  return _mm_sqrt_pd(a);
#endif
}
inline double lane_cbrt(double a) { return std::cbrt(a); }
inline Lanes lane_cbrt(Lanes a) { return lanewise(a, [](double x) { return std::cbrt(x); }); }

}  // namespace crater
