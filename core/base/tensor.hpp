#pragma once
#include <cmath>
// Small symmetric-tensor operations shared by the element and particle
// material updates. Order xx yy zz xy yz zx, tensor (not engineering) shear.
namespace crater {

// σ ← σ + Δt (W σ − σ W): the Jaumann rotation of one step, with the spin
// given as (w_xy, w_yz, w_zx).
inline void rotate_stress(double* s, const double* w, double dt) {
  const double wxy = w[0] * dt, wyz = w[1] * dt, wzx = w[2] * dt;
  // W = [[0, wxy, -wzx], [-wxy, 0, wyz], [wzx, -wyz, 0]]
  const double sxx = s[0], syy = s[1], szz = s[2], sxy = s[3], syz = s[4], szx = s[5];
  s[0] = sxx + 2.0 * (wxy * sxy - wzx * szx);
  s[1] = syy + 2.0 * (-wxy * sxy + wyz * syz);
  s[2] = szz + 2.0 * (wzx * szx - wyz * syz);
  s[3] = sxy + wxy * (syy - sxx) + wyz * szx - wzx * syz;
  s[4] = syz + wyz * (szz - syy) - wxy * szx + wzx * sxy;
  s[5] = szx + wzx * (sxx - szz) + wxy * syz - wyz * sxy;
}

// L·scale → D = sym, W = skew (w_xy, w_yz, w_zx): the one split of a
// velocity gradient, for elements (scale 1/V of a volume integral) and
// particles (scale 1).
template <class T>  // double, or Lanes (base/lanes.hpp)
inline void split_velocity_gradient(const T (&l)[3][3], T scale, T* d, T* w) {
  d[0] = l[0][0] * scale;
  d[1] = l[1][1] * scale;
  d[2] = l[2][2] * scale;
  d[3] = 0.5 * (l[0][1] + l[1][0]) * scale;
  d[4] = 0.5 * (l[1][2] + l[2][1]) * scale;
  d[5] = 0.5 * (l[2][0] + l[0][2]) * scale;
  w[0] = 0.5 * (l[0][1] - l[1][0]) * scale;
  w[1] = 0.5 * (l[1][2] - l[2][1]) * scale;
  w[2] = 0.5 * (l[2][0] - l[0][2]) * scale;
}

// σ : D per unit volume.
inline double stress_power_density(const double* s, const double* d) {
  return s[0] * d[0] + s[1] * d[1] + s[2] * d[2] + 2.0 * (s[3] * d[3] + s[4] * d[4] + s[5] * d[5]);
}

// √(3 J2) of a stress (order xx yy zz xy yz zx), Pa.
inline double von_mises(const double* s) {
  const double p = (s[0] + s[1] + s[2]) / 3.0;
  const double sx = s[0] - p, sy = s[1] - p, sz = s[2] - p;
  const double j2 = 0.5 * (sx * sx + sy * sy + sz * sz) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
  return std::sqrt(3.0 * j2);
}

}  // namespace crater
