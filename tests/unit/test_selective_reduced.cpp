// The selectively reduced hexahedron (ELEMENT_SELECTIVE_REDUCED) against
// exact integrals, the one-point element on the fields both represent
// exactly, and the strain energy of an hourglass field.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/element_pass.hpp"
#include "fem/selective_reduced.hpp"
#include "unit/single_element.hpp"

namespace crater {
namespace {

using testing::cube;
using testing::distorted_hex;
using testing::single_element_domain;

Domain selective_domain(const HexCoordinates& c, const Material& material) {
  Domain d = single_element_domain(c, material);
  d.controls.formulation = ElementFormulation::selective_reduced;
  d.elements.points.resize(d.elements.size());
  return d;
}

TEST(SelectiveReduced, GaussPointsIntegrateTheVolumeAndItsGradientExactly) {
  // Σ_g w_g det J_g = V and Σ_g w_g det J_g ∇N_I = ∂V/∂x_I (the FB closed
  // form): both integrands are of degree ≤ 2 in each natural coordinate, so
  // two-point Gauss is exact and only round-off (O(1) sums) remains.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const HexCoordinates c = distorted_hex(seed);
    HexGradient b;
    hex_volume_gradient(c, b);
    double volume = 0.0, sum[3][8] = {};
    for (int g = 0; g < 8; ++g) {
      PointGradient pg;
      ASSERT_TRUE(gauss_point_gradient(c, g, pg));
      volume += pg.volume;
      for (int i = 0; i < 8; ++i) {
        sum[0][i] += pg.volume * pg.bx[i];
        sum[1][i] += pg.volume * pg.by[i];
        sum[2][i] += pg.volume * pg.bz[i];
      }
    }
    EXPECT_NEAR(volume, hex_volume(c, b), 1e-13) << "seed " << seed;
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(sum[0][i], b.bx[i], 1e-13);
      EXPECT_NEAR(sum[1][i], b.by[i], 1e-13);
      EXPECT_NEAR(sum[2][i], b.bz[i], 1e-13);
    }
  }
}

TEST(SelectiveReduced, LinearVelocityGivesTheOnePointStressAndForces) {
  // A linear velocity field is represented exactly by both elements: every
  // Gauss point sees the same D (its trace included, which B-bar replaces by
  // the identical mean), so the stress and the corner forces must agree
  // with the one-point element's to round-off, on a distorted element.
  const ElasticMaterial steel{7850.0, 2e11, 0.3};
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const HexCoordinates c = distorted_hex(seed);
    Domain one = single_element_domain(c, steel), sri = selective_domain(c, steel);
    for (Domain* d : {&one, &sri})
      for (int i = 0; i < 8; ++i) {
        d->nodes.vx[i] = 0.3 * c.x[i] - 0.7 * c.y[i] + 0.2 * c.z[i];
        d->nodes.vy[i] = 0.5 * c.x[i] + 0.1 * c.y[i] - 0.4 * c.z[i];
        d->nodes.vz[i] = -0.6 * c.x[i] + 0.8 * c.y[i] - 0.2 * c.z[i];
      }
    ElementScratch s1(1), s2(1);
    calc_stress_and_force_for_elems(one, one.parts[0], steel, 1e-7, s1);
    calc_stress_and_force_for_elems(sri, sri.parts[0], steel, 1e-7, s2);
    const double stress_scale = 2e11 * 1e-7;  // E × |D| dt
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(sri.elements.stress[k][0], one.elements.stress[k][0], 1e-9 * stress_scale);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(sri.elements.corner_fx[i], one.elements.corner_fx[i], 1e-9 * stress_scale);
      EXPECT_NEAR(sri.elements.corner_fy[i], one.elements.corner_fy[i], 1e-9 * stress_scale);
      EXPECT_NEAR(sri.elements.corner_fz[i], one.elements.corner_fz[i], 1e-9 * stress_scale);
    }
    EXPECT_NEAR(sri.elements.internal_energy[0], one.elements.internal_energy[0],
                1e-9 * std::abs(one.elements.internal_energy[0]));
  }
}

TEST(SelectiveReduced, HourglassModeStoresTheStrainEnergyOfItsField) {
  // A cube of side 2a moved in the ξη mode along x, u_x = q ξη (ξ = x/a,
  // η = y/a from the centre): ε_xx = qη/a, ε_xy = qξ/(2a). Its mean volume
  // change is zero, so the B-bar strain is the deviator: (2/3, −1/3, −1/3)
  // qη/a on the diagonal. With σ = 2Gε the stored energy is
  // G ∫ ε:ε dV = G q²/a² ∫ (2/3 η² + ½ ξ²) dV = (7/18)·8a·G q².
  // The one-point element sees no strain at all in this mode (its energy 0,
  // hence the hourglass control it needs); this one must store exactly that.
  const double a = 0.5e-3, young = 3e10, poisson = 0.2, shear = young / (2.0 * (1.0 + poisson));
  const ElasticMaterial elastic{2400.0, young, poisson};
  const HexCoordinates c = cube(2.0 * a);
  Domain sri = selective_domain(c, elastic), one = single_element_domain(c, elastic);
  const double dt = 1e-9, u = 1e-3;  // q = u dt = 1e-12 m: geometric terms 1e-9 of the linear ones
  for (Domain* d : {&sri, &one})
    for (int i = 0; i < 8; ++i)
      d->nodes.vx[i] = u * GaussPointTables::kCornerSigns[0][i] * GaussPointTables::kCornerSigns[1][i];
  ElementScratch s1(1), s2(1);
  calc_stress_and_force_for_elems(sri, sri.parts[0], elastic, dt, s1);
  calc_stress_and_force_for_elems(one, one.parts[0], elastic, dt, s2);
  const double q = u * dt, energy = 7.0 / 18.0 * 8.0 * a * shear * q * q;
  // The internal energy books ½(σ_n + σ_{n+1}):D dt V = ½ σ:ε V from rest.
  EXPECT_NEAR(sri.elements.internal_energy[0], energy, 1e-6 * energy);
  EXPECT_NEAR(one.elements.internal_energy[0], 0.0, 1e-12 * energy);
  // The corner forces are −K u, so their work on the displacement is 2W.
  double work = 0.0;
  for (int i = 0; i < 8; ++i) work -= sri.elements.corner_fx[i] * (sri.nodes.vx[i] * dt);
  EXPECT_NEAR(work, 2.0 * energy, 1e-6 * energy);
  EXPECT_DOUBLE_EQ(sri.elements.hourglass_energy[0], 0.0);
}

TEST(SelectiveReduced, InvertedGaussPointFallsBackToTheOnePointElement) {
  // Corner 6 of a unit cube pushed to (0.3, 0.3, 0.3): the element's volume
  // is still 0.475 but det J at the Gauss point beside that corner is −0.038.
  // The one-point element cannot see it; this one must notice and go on as
  // the one-point element does, with the same stress and forces.
  const ElasticMaterial steel{7850.0, 2e11, 0.3};
  HexCoordinates c = cube(1.0);
  c.x[6] = c.y[6] = c.z[6] = 0.3;
  HexGradient b;
  hex_volume_gradient(c, b);
  ASSERT_NEAR(hex_volume(c, b), 0.475, 1e-12);
  Domain one = single_element_domain(c, steel), sri = selective_domain(c, steel);
  for (Domain* d : {&one, &sri})
    for (int i = 0; i < 8; ++i) d->nodes.vz[i] = 0.1 * kHourglassBase[1][i] + 0.05 * c.x[i];
  ElementScratch s1(1), s2(1);
  const auto r1 = calc_stress_and_force_for_elems(one, one.parts[0], steel, 1e-9, s1);
  const auto r2 = calc_stress_and_force_for_elems(sri, sri.parts[0], steel, 1e-9, s2);
  EXPECT_EQ(r2.first_bad_element, r1.first_bad_element);
  EXPECT_EQ(sri.elements.points.one_point[0], 1);
  EXPECT_EQ(r2.min_stable_dt, r1.min_stable_dt);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(sri.elements.stress[k][0], one.elements.stress[k][0]);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(sri.elements.corner_fz[i], one.elements.corner_fz[i]);
}

}  // namespace
}  // namespace crater
