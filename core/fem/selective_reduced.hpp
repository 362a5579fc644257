#pragma once
// The selectively reduced hexahedron (LS-DYNA ELFORM 2): the deviatoric
// stress lives at the 2x2x2 Gauss points, each with its own material state,
// while the volume change is the element's mean (the B-bar of Hughes 1980
// with the mean dilatation of Nagtegaal, Parks and Rice 1974). A trilinear
// hexahedron integrated at eight points has no zero-energy modes, so the
// element needs no hourglass control: the material itself resists every
// deformation mode. The mean dilatation keeps a nearly incompressible flow
// (the plastic flow of steel, the crushed concrete under the nose) from
// locking.
//
// The mean dilatation is that of the one-point element: Σ_g w_g J_g ∇N_I(ξ_g)
// = ∫ ∇N_I dV = B_I = ∂V/∂x_I exactly (the integrand is at most quadratic in
// each natural coordinate, which two-point Gauss integrates exactly), so
// the pressure, the bulk viscosity and the stable step are the one-point
// element's; only the deviator is resolved inside the element.
//
// Kernels, used by calc_stress_and_force_for_elems in place of the
// one-point material update, stress force and hourglass control:
//   calc_selective_reduced_update_for_elems  the eight points' Jaumann rotation and
//                                             material update; the element averages
//   calc_selective_reduced_force_for_elems   corner forces −Σ_g w_g J_g (dev σ_g)·∇N_I
//                                             − (σ̄_m − q) B_I
// and the hourglass control over the elements that fell back to one point.
#include <algorithm>
#include <cmath>

#include "base/tensor.hpp"
#include "fem/element_kernels.hpp"
#include "fem/hex_geometry.hpp"
#include "materials/material_point.hpp"
#include "state/domain.hpp"

namespace crater {

// The shape functions' natural derivatives at the eight Gauss points
// (±1/√3 along ξ, η, ζ; weight 1 each). Point g sits in the octant of
// corner g, whose natural coordinates are kCornerSigns[.][g].
struct GaussPointTables {
  static constexpr double kCornerSigns[3][8] = {{-1, 1, 1, -1, -1, 1, 1, -1},
                                                {-1, -1, 1, 1, -1, -1, 1, 1},
                                                {-1, -1, -1, -1, 1, 1, 1, 1}};
  double dn[8][3][8];  // [point][natural direction][corner]

  GaussPointTables() {
    const double a = 1.0 / std::sqrt(3.0);
    for (int g = 0; g < 8; ++g) {
      const double xi[3] = {a * kCornerSigns[0][g], a * kCornerSigns[1][g], a * kCornerSigns[2][g]};
      for (int i = 0; i < 8; ++i) {
        double factor[3];
        for (int d = 0; d < 3; ++d) factor[d] = 1.0 + kCornerSigns[d][i] * xi[d];
        for (int d = 0; d < 3; ++d)
          dn[g][d][i] = 0.125 * kCornerSigns[d][i] * factor[(d + 1) % 3] * factor[(d + 2) % 3];
      }
    }
  }
  static const GaussPointTables& get() {
    static const GaussPointTables tables;
    return tables;
  }
};

// A field over the element (positions, velocities) as the trilinear map
// f(ξ,η,ζ) = Σ_k a_k m_k with the monomials m = 1, ξ, η, ζ, ξη, ηζ, ζξ, ξηζ:
// a_k = Σ_I m_k(ξ_I) f_I / 8, once per element. Its natural derivatives at
// any point then cost 9 products per component instead of 24.
struct TrilinearField {
  double a[8][3];  // [monomial][component]
};

inline void trilinear_field(const double* fx, const double* fy, const double* fz, TrilinearField& f) {
  const auto& s = GaussPointTables::kCornerSigns;
  const double* comps[3] = {fx, fy, fz};
  for (int r = 0; r < 3; ++r) {
    double a[8] = {};
    for (int i = 0; i < 8; ++i) {
      const double v = 0.125 * comps[r][i];
      const double xi = s[0][i], eta = s[1][i], zeta = s[2][i];
      a[0] += v;
      a[1] += xi * v;
      a[2] += eta * v;
      a[3] += zeta * v;
      a[4] += xi * eta * v;
      a[5] += eta * zeta * v;
      a[6] += zeta * xi * v;
      a[7] += xi * eta * zeta * v;
    }
    for (int k = 0; k < 8; ++k) f.a[k][r] = a[k];
  }
}

// ∂f_r/∂ξ_d at Gauss point g (for positions: the Jacobian J_rd).
inline void natural_derivative(const TrilinearField& f, int g, double (&j)[3][3]) {
  const double q = 1.0 / std::sqrt(3.0);
  const double xi = q * GaussPointTables::kCornerSigns[0][g], eta = q * GaussPointTables::kCornerSigns[1][g],
               zeta = q * GaussPointTables::kCornerSigns[2][g];
  for (int r = 0; r < 3; ++r) {
    const double* a[8] = {&f.a[0][r], &f.a[1][r], &f.a[2][r], &f.a[3][r],
                          &f.a[4][r], &f.a[5][r], &f.a[6][r], &f.a[7][r]};
    j[r][0] = *a[1] + *a[4] * eta + *a[6] * zeta + *a[7] * eta * zeta;
    j[r][1] = *a[2] + *a[4] * xi + *a[5] * zeta + *a[7] * zeta * xi;
    j[r][2] = *a[3] + *a[5] * eta + *a[6] * xi + *a[7] * xi * eta;
  }
}

// C = det(J)·J^{-T} (so ∇N_I = C ∂N_I/∂ξ / det J); returns det J.
inline double cofactor(const double (&j)[3][3], double (&c)[3][3]) {
  c[0][0] = j[1][1] * j[2][2] - j[1][2] * j[2][1];
  c[0][1] = j[1][2] * j[2][0] - j[1][0] * j[2][2];
  c[0][2] = j[1][0] * j[2][1] - j[1][1] * j[2][0];
  c[1][0] = j[0][2] * j[2][1] - j[0][1] * j[2][2];
  c[1][1] = j[0][0] * j[2][2] - j[0][2] * j[2][0];
  c[1][2] = j[0][1] * j[2][0] - j[0][0] * j[2][1];
  c[2][0] = j[0][1] * j[1][2] - j[0][2] * j[1][1];
  c[2][1] = j[0][2] * j[1][0] - j[0][0] * j[1][2];
  c[2][2] = j[0][0] * j[1][1] - j[0][1] * j[1][0];
  return j[0][0] * c[0][0] + j[0][1] * c[0][1] + j[0][2] * c[0][2];
}

// ∂N_I/∂x at one Gauss point and its weight w·det J (its share of the volume).
struct PointGradient {
  double bx[8], by[8], bz[8];
  double volume = 0.0;
};

// The gradient operator at point g, spelled out (the kernels use the
// trilinear fields directly; this is what they are checked against).
// Returns false where det J ≤ 0: the point is inverted.
inline bool gauss_point_gradient(const HexCoordinates& c, int g, PointGradient& out) {
  TrilinearField x;
  trilinear_field(c.x, c.y, c.z, x);
  double j[3][3], cof[3][3];
  natural_derivative(x, g, j);
  out.volume = cofactor(j, cof);  // weight 1
  if (!(out.volume > 0.0)) return false;
  const auto& dn = GaussPointTables::get().dn[g];
  double* grads[3] = {out.bx, out.by, out.bz};
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 8; ++i)
      grads[r][i] = (cof[r][0] * dn[0][i] + cof[r][1] * dn[1][i] + cof[r][2] * dn[2][i]) / out.volume;
  return true;
}

namespace selective_detail {

// Whether every point of the element is of positive det J.
inline bool no_point_inverted(const TrilinearField& x) {
  for (int g = 0; g < 8; ++g) {
    double j[3][3], cof[3][3];
    natural_derivative(x, g, j);
    if (!(cofactor(j, cof) > 0.0)) return false;
  }
  return true;
}

// The rates at point g: L = (∂v/∂ξ) J^{-1} = (∂v/∂ξ) Cᵀ / det J, then the
// B-bar rate, the point's own deviator with the element's mean volume rate
// `mean_trace`. Returns the point's det J (≤ 0: inverted, rates not set).
inline double point_rates(const TrilinearField& x, const TrilinearField& v, int g, double mean_trace,
                          double (&d)[6], double (&w)[3]) {
  double j[3][3], cof[3][3], dv[3][3];
  natural_derivative(x, g, j);
  const double det = cofactor(j, cof);
  if (!(det > 0.0)) return det;
  natural_derivative(v, g, dv);
  double l[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) l[r][c] = dv[r][0] * cof[c][0] + dv[r][1] * cof[c][1] + dv[r][2] * cof[c][2];
  split_velocity_gradient(l, 1.0 / det, d, w);
  const double shift = (mean_trace - (d[0] + d[1] + d[2])) / 3.0;
  for (int c = 0; c < 3; ++c) d[c] += shift;
  return det;
}

// What the eight points add up to for their element.
struct PointSums {
  double volume = 0.0, stress[6] = {}, plastic_strain = 0.0, damage = 0.0, mu_max = 0.0, mu_p = 0.0;
  double pressure = 0.0, damage_strength = 0.0, sound_speed = 0.0;
  double power = 0.0, mean_stress = 0.0;  // ∫ of the step's mean σ:D and mean σ_m
  void add(double v, const PointState& s, const PointResponse& r, double power_density, double mean) {
    volume += v;
    for (int c = 0; c < 6; ++c) stress[c] += v * s.stress[c];
    plastic_strain += v * s.plastic_strain;
    damage += v * s.damage;
    mu_max += v * s.volumetric_strain_max;
    mu_p += v * s.plastic_volumetric_strain;
    pressure += v * r.pressure;
    damage_strength += v * r.damage_strength;
    sound_speed = std::max(sound_speed, r.sound_speed);
    power += v * power_density;
    mean_stress += v * mean;
  }
  // The element's arrays take the points' volume averages (the largest
  // sound speed, for the step): what erosion, conversion to particles and
  // the field output read. An element so erodes once its mean D_s is gone.
  void store(ElementArrays& el, long e) const {
    const double inv = 1.0 / volume;
    for (int c = 0; c < 6; ++c) el.stress[c][e] = inv * stress[c];
    el.plastic_strain[e] = inv * plastic_strain;
    el.damage[e] = inv * damage;
    el.volumetric_strain_max[e] = inv * mu_max;
    el.plastic_volumetric_strain[e] = inv * mu_p;
    el.pressure[e] = inv * pressure;
    el.damage_strength[e] = inv * damage_strength;
    el.sound_speed[e] = sound_speed;
  }
};

inline void load_point(const GaussPointArrays& p, std::size_t k, PointState& state) {
  for (int c = 0; c < 6; ++c) state.stress[c] = p.stress[c][k];
  load_history(p, k, state);
}

inline void store_point_state(GaussPointArrays& p, std::size_t k, const PointState& state) {
  for (int c = 0; c < 6; ++c) p.stress[c][k] = state.stress[c];
  p.plastic_strain[k] = state.plastic_strain;
  p.damage[k] = state.damage;
  p.volumetric_strain_max[k] = state.volumetric_strain_max;
  p.plastic_volumetric_strain[k] = state.plastic_volumetric_strain;
}

}  // namespace selective_detail

namespace selective_detail {

// One element's eight points: each stress rotated by its own spin and
// updated by the part's material with its B-bar D Δt at the element's
// density; then the element's averages, stress power and budget work.
// Returns false, leaving the element's arrays untouched, where a point is
// inverted at the mid-step or current geometry.
template <class MaterialModel>
bool update_element_at_points(ElementArrays& el, ElementScratch& s, const NodeArrays& nd, long e,
                              const MaterialModel& material, double dt) {
  HexCoordinates now, mid;
  double vx[8], vy[8], vz[8];
  element_detail::gather_step_geometry(nd, &el.connectivity[8 * e], dt, now, mid, vx, vy, vz);
  TrilinearField x_now, x_mid, v;
  trilinear_field(now.x, now.y, now.z, x_now);
  if (!no_point_inverted(x_now)) return false;
  trilinear_field(mid.x, mid.y, mid.z, x_mid);
  trilinear_field(vx, vy, vz, v);
  const double mean_trace = s.strain_rate[0][e] + s.strain_rate[1][e] + s.strain_rate[2][e];
  const double density = el.mass[e] / el.volume[e];
  PointSums sums;
  for (int g = 0; g < 8; ++g) {
    double d[6], w[3];
    const double point_volume = point_rates(x_mid, v, g, mean_trace, d, w);
    if (!(point_volume > 0.0)) return false;
    const std::size_t k = 8 * static_cast<std::size_t>(e) + static_cast<std::size_t>(g);
    PointState state;
    load_point(el.points, k, state);
    double old_stress[6];
    for (int c = 0; c < 6; ++c) old_stress[c] = state.stress[c];
    PointResponse response;
    rotate_and_update(material, state, d, w, dt, density, response);
    store_point_state(el.points, k, state);
    const double power = 0.5 * (stress_power_density(old_stress, d) + stress_power_density(state.stress, d));
    const double mean = (old_stress[0] + old_stress[1] + old_stress[2] + state.stress[0] + state.stress[1] +
                         state.stress[2]) / 6.0;
    sums.add(point_volume, state, response, power, mean);
  }
  sums.store(el, e);
  el.density[e] = density;
  // The integrals are over the mid-step geometry, whose volume the points
  // share; the internal energy takes V_mid × this density (bulk viscosity kernel).
  s.stress_power[e] = sums.power / sums.volume;
  const double volumetric = dt * s.volume_mid[e] * (sums.mean_stress / sums.volume) * mean_trace;
  el.volumetric_work[e] += volumetric;
  el.deviatoric_work[e] += dt * s.volume_mid[e] * s.stress_power[e] - volumetric;
  return true;
}

}  // namespace selective_detail

// The elements' update at their eight points. An element with an inverted
// point falls back to the one-point update, for good: its points' state is
// then out of date, and its arrays hold their last averages, which is where
// the one-point element starts. That keeps a run going, as the one-point
// element would, through the folding a fully integrated element cannot
// represent (LS-DYNA's ELFORM 2 stops there with a negative volume).
template <class MaterialModel>
void calc_selective_reduced_update_for_elems(Domain& domain, const Part& part, const MaterialModel& material,
                                             double dt, ElementScratch& s) {
  ElementArrays& el = domain.elements;
  std::vector<std::uint8_t>& one_point = el.points.one_point;
  const long first = static_cast<long>(part.first_element), last = static_cast<long>(part.last_element);
#pragma omp parallel for schedule(static, kMaterialChunk) if (last - first > kParallelThreshold)
  for (long e = first; e < last; ++e) {
    if (!s.sound[e]) continue;
    if (!one_point[e] && !selective_detail::update_element_at_points(el, s, domain.nodes, e, material, dt))
      one_point[e] = 1;
    if (one_point[e]) update_element_at_centre(el, s, e, material, dt);
  }
}

// Corner forces at the current geometry: each point's deviator on its own
// gradient, the mean stress (minus q) on the element's B_I; an element that
// fell back to one point takes the one-point force.
inline void calc_selective_reduced_force_for_elems(Domain& domain, const Part& part, const ElementScratch& s) {
  using namespace element_detail;
  ElementArrays& el = domain.elements;
  const GaussPointArrays& points = el.points;
  const NodeArrays& nd = domain.nodes;
  const long first = static_cast<long>(part.first_element), last = static_cast<long>(part.last_element);
#pragma omp parallel for schedule(static) if (last - first > kParallelThreshold)
  for (long e = first; e < last; ++e) {
    if (!s.sound[e]) continue;
    if (points.one_point[e]) {
      centre_stress_force(el, s, e);
      continue;
    }
    HexCoordinates now;
    gather_coordinates(nd, &el.connectivity[8 * e], now);
    TrilinearField x;
    trilinear_field(now.x, now.y, now.z, x);
    const auto& tables = GaussPointTables::get();
    double fx[8] = {}, fy[8] = {}, fz[8] = {}, mean_sum = 0.0, volume = 0.0;
    for (int g = 0; g < 8; ++g) {
      // V_g dev σ_g·∇N_I = (dev σ_g C_g) ∂N_I/∂ξ: no inverse needed.
      double j[3][3], cof[3][3];
      natural_derivative(x, g, j);
      const double v = cofactor(j, cof);  // > 0: the update kernel fell back otherwise
      const std::size_t k = 8 * static_cast<std::size_t>(e) + static_cast<std::size_t>(g);
      const double mean = (points.stress[0][k] + points.stress[1][k] + points.stress[2][k]) / 3.0;
      const double dev[3][3] = {{points.stress[0][k] - mean, points.stress[3][k], points.stress[5][k]},
                                {points.stress[3][k], points.stress[1][k] - mean, points.stress[4][k]},
                                {points.stress[5][k], points.stress[4][k], points.stress[2][k] - mean}};
      double a[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a[r][c] = dev[r][0] * cof[0][c] + dev[r][1] * cof[1][c] + dev[r][2] * cof[2][c];
      const auto& dn = tables.dn[g];
      for (int i = 0; i < 8; ++i) {
        fx[i] -= a[0][0] * dn[0][i] + a[0][1] * dn[1][i] + a[0][2] * dn[2][i];
        fy[i] -= a[1][0] * dn[0][i] + a[1][1] * dn[1][i] + a[1][2] * dn[2][i];
        fz[i] -= a[2][0] * dn[0][i] + a[2][1] * dn[1][i] + a[2][2] * dn[2][i];
      }
      mean_sum += v * mean;
      volume += v;
    }
    const HexGradient grad = s.element_gradient(e);
    const double pressure_part = mean_sum / volume - s.q[e];
    for (int i = 0; i < 8; ++i) {
      el.corner_fx[8 * e + i] = fx[i] - pressure_part * grad.bx[i];
      el.corner_fy[8 * e + i] = fy[i] - pressure_part * grad.by[i];
      el.corner_fz[8 * e + i] = fz[i] - pressure_part * grad.bz[i];
    }
  }
}

}  // namespace crater
