// Patch tests of the uniform-strain hexahedron against exact kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/element_pass.hpp"
#include "fem/hex_geometry.hpp"
#include "unit/single_element.hpp"

namespace crater {
namespace {

using testing::cube;
using testing::distorted_hex;
using testing::single_element_domain;

// Volume by 2x2x2 Gauss quadrature of det J (exact: det J is of degree <= 2
// in each reference coordinate): an independent check of the closed form.
double gauss_volume(const HexCoordinates& c) {
  const double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double g = 1.0 / std::sqrt(3.0);
  double volume = 0.0;
  for (double xi : {-g, g})
    for (double eta : {-g, g})
      for (double zeta : {-g, g}) {
        double j[3][3] = {};
        for (int i = 0; i < 8; ++i) {
          const double dn[3] = {0.125 * s[i][0] * (1 + s[i][1] * eta) * (1 + s[i][2] * zeta),
                                0.125 * s[i][1] * (1 + s[i][0] * xi) * (1 + s[i][2] * zeta),
                                0.125 * s[i][2] * (1 + s[i][0] * xi) * (1 + s[i][1] * eta)};
          const double x[3] = {c.x[i], c.y[i], c.z[i]};
          for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) j[r][k] += x[r] * dn[k];
        }
        volume += j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1]) -
                  j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0]) +
                  j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
      }
  return volume;
}

TEST(HexGeometry, VolumeAndGradientAreExactOnDistortedElements) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    HexCoordinates c = distorted_hex(seed);
    HexGradient g;
    hex_volume_gradient(c, g);
    const double v = hex_volume(c, g);
    // Round-off only: both are sums of O(1) products.
    EXPECT_NEAR(v, gauss_volume(c), 1e-13) << "seed " << seed;
    // B_I = dV/dx_I: compare with central differences of the exact volume.
    for (int i = 0; i < 8; ++i) {
      const double h = 1e-6;
      HexCoordinates plus = c, minus = c;
      plus.x[i] += h;
      minus.x[i] -= h;
      EXPECT_NEAR(g.bx[i], (gauss_volume(plus) - gauss_volume(minus)) / (2 * h), 1e-8);
      plus = c;
      minus = c;
      plus.z[i] += h;
      minus.z[i] -= h;
      EXPECT_NEAR(g.bz[i], (gauss_volume(plus) - gauss_volume(minus)) / (2 * h), 1e-8);
    }
  }
}

TEST(HexPatch, LinearVelocityGivesExactUniformRateOfDeformation) {
  const double grad[3][3] = {{0.3, -0.7, 0.2}, {0.5, 0.1, -0.4}, {-0.6, 0.8, -0.2}};
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const HexCoordinates c = distorted_hex(seed);
    HexGradient g;
    hex_volume_gradient(c, g);
    double vx[8], vy[8], vz[8];
    for (int i = 0; i < 8; ++i) {
      const double x[3] = {c.x[i], c.y[i], c.z[i]};
      double* v[3] = {&vx[i], &vy[i], &vz[i]};
      for (int r = 0; r < 3; ++r) *v[r] = 1.0 + grad[r][0] * x[0] + grad[r][1] * x[1] + grad[r][2] * x[2];
    }
    const auto k = element_detail::velocity_gradient(g, hex_volume(c, g), vx, vy, vz);
    // Exact to round-off: Σ x_I ⊗ B_I = V·1 holds identically.
    const double tol = 1e-13;
    EXPECT_NEAR(k.d[0], grad[0][0], tol);
    EXPECT_NEAR(k.d[1], grad[1][1], tol);
    EXPECT_NEAR(k.d[2], grad[2][2], tol);
    EXPECT_NEAR(k.d[3], 0.5 * (grad[0][1] + grad[1][0]), tol);
    EXPECT_NEAR(k.d[4], 0.5 * (grad[1][2] + grad[2][1]), tol);
    EXPECT_NEAR(k.d[5], 0.5 * (grad[2][0] + grad[0][2]), tol);
    EXPECT_NEAR(k.w[0], 0.5 * (grad[0][1] - grad[1][0]), tol);
    EXPECT_NEAR(k.w[1], 0.5 * (grad[1][2] - grad[2][1]), tol);
    EXPECT_NEAR(k.w[2], 0.5 * (grad[2][0] - grad[0][2]), tol);
  }
}

TEST(HexPatch, LinearFieldExcitesNoHourglassForce) {
  // A uniform stress and a linear velocity field: corner forces sum to zero
  // and the hourglass energy stays zero (the γ vectors are orthogonal to
  // linear fields).
  const HexCoordinates c = distorted_hex(7);
  const ElasticMaterial steel{7850.0, 2e11, 0.3};
  Domain d = single_element_domain(c, steel);
  for (int i = 0; i < 8; ++i) {
    d.nodes.vx[i] = 0.01 * d.nodes.y[i];
    d.nodes.vy[i] = -0.02 * d.nodes.z[i];
    d.nodes.vz[i] = 0.03 * d.nodes.x[i];
  }
  ElementScratch scratch(d.elements.size());
  calc_stress_and_force_for_elems(d, d.parts[0], steel, 1e-7, scratch);
  double sum[3] = {0, 0, 0};
  for (int i = 0; i < 8; ++i) {
    sum[0] += d.elements.corner_fx[i];
    sum[1] += d.elements.corner_fy[i];
    sum[2] += d.elements.corner_fz[i];
  }
  EXPECT_NEAR(sum[0], 0.0, 1e-6);
  EXPECT_NEAR(sum[1], 0.0, 1e-6);
  EXPECT_NEAR(sum[2], 0.0, 1e-6);
  EXPECT_NEAR(d.elements.hourglass_energy[0], 0.0, 1e-20);
}

TEST(HexPatch, RigidRotationGivesZeroStrainAndObjectiveStress) {
  // A pre-stressed element spun rigidly about z by 90 degrees in many small
  // steps: no strain accumulates and the stress rotates with the body, so
  // σ_xx and σ_yy swap and σ_xy changes sign.
  const double corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  HexCoordinates c;
  for (int i = 0; i < 8; ++i) {
    c.x[i] = 1e-3 * (corners[i][0] - 0.5);
    c.y[i] = 1e-3 * (corners[i][1] - 0.5);
    c.z[i] = 1e-3 * corners[i][2];
  }
  const ElasticMaterial steel{7850.0, 2e11, 0.3};
  Domain d = single_element_domain(c, steel);
  const double sxx = 3e8, syy = -1e8, sxy = 5e7;
  d.elements.stress[0][0] = sxx;
  d.elements.stress[1][0] = syy;
  d.elements.stress[3][0] = sxy;
  const double omega = 1000.0;  // rad/s
  const int steps = 20000;
  const double dt = (M_PI / 2.0) / omega / steps;
  const auto& material = steel;
  double x0[8], y0[8];
  for (int i = 0; i < 8; ++i) {
    x0[i] = d.nodes.x[i];
    y0[i] = d.nodes.y[i];
  }
  ElementScratch scratch(d.elements.size());
  for (int s = 1; s <= steps; ++s) {
    // Exact rotation of the positions; the velocity is the mid-step one.
    const double angle = omega * dt * s, mid = omega * dt * (s - 0.5);
    for (int i = 0; i < 8; ++i) {
      d.nodes.x[i] = std::cos(angle) * x0[i] - std::sin(angle) * y0[i];
      d.nodes.y[i] = std::sin(angle) * x0[i] + std::cos(angle) * y0[i];
      const double xm = std::cos(mid) * x0[i] - std::sin(mid) * y0[i];
      const double ym = std::sin(mid) * x0[i] + std::cos(mid) * y0[i];
      d.nodes.vx[i] = -omega * ym;
      d.nodes.vy[i] = omega * xm;
      d.nodes.vz[i] = 0.0;
    }
    calc_stress_and_force_for_elems(d, d.parts[0], material, dt, scratch);
  }
  // The explicit Jaumann update grows the stress norm by O(Δθ²) per step,
  // θ·Δθ = (π/2)(π/2/2e4) = 1.2e-4 relative in all; 2e-4 of σ_xx allows that
  // drift and nothing else (a wrong sign or missing rotation is 100% off).
  const double tol = 2e-4 * sxx;
  EXPECT_NEAR(d.elements.stress[0][0], syy, tol);
  EXPECT_NEAR(d.elements.stress[1][0], sxx, tol);
  EXPECT_NEAR(d.elements.stress[3][0], -sxy, tol);
  EXPECT_NEAR(d.elements.stress[2][0], 0.0, tol);
  // Volume unchanged: no strain was imposed.
  EXPECT_NEAR(d.elements.volume[0], 1e-9, 1e-21);
}

TEST(HexHourglass, ViscousFormOnARegularElementIsFlanaganBelytschkos) {
  // The cap on the viscous coefficient (folded elements, see
  // element_kernels.hpp) must leave a sound element as FB wrote it: a 1 mm
  // cube moving in the ξη mode at u = 10 m/s (v_z = u h_0, so q_0 = 8u and
  // the other modes are zero) dissipates QH ρ c a²/4 · (8u)² per second.
  const double a = 1e-3, rho = 2400.0, young = 3e10, poisson = 0.2, u = 10.0;
  const HexCoordinates c = cube(a);
  const ElasticMaterial elastic{rho, young, poisson};
  Domain d = single_element_domain(c, elastic);
  for (int i = 0; i < 8; ++i) d.nodes.vz[i] = u * kHourglassBase[0][i];
  const double dt = 1e-12;  // no geometry change to speak of
  ElementScratch scratch(d.elements.size());
  calc_stress_and_force_for_elems(d, d.parts[0], elastic, dt, scratch);
  const double bulk = young / (3.0 * (1.0 - 2.0 * poisson)), shear = young / (2.0 * (1.0 + poisson));
  const double sound = std::sqrt((bulk + 4.0 / 3.0 * shear) / rho);
  const double power = 0.1 * rho * sound * a * a / 4.0 * (8.0 * u) * (8.0 * u);
  // The mid-step geometry moves by dt·u = 1e-11 m: 1e-8 of a, far below 1e-6.
  EXPECT_NEAR(d.elements.hourglass_energy[0] / dt, power, 1e-6 * power);
}

}  // namespace
}  // namespace crater
