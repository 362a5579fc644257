// SPH pair forces and state update (core/sph/sph_forces, SphSystem):
// momentum conservation with bound particles, the tension-positive sign,
// energy conservation, mirror images against an explicit full model, and
// bitwise reproducibility across thread counts.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "materials/elastic.hpp"
#include "materials/hjc.hpp"
#include "scene/defaults.hpp"
#include "scene/model.hpp"
#include "sph/kernel.hpp"
#include "sph/sph_system.hpp"

namespace crater {
namespace {

const ElasticMaterial kSteel{7850.0, 2.0e11, 0.3};

void fill_particle(ParticleArrays& p, std::size_t i, double x, double y, double z, double h,
                   double density = 7850.0, double volume = 1e-9) {
  p.x[i] = x;
  p.y[i] = y;
  p.z[i] = z;
  p.h[i] = p.h0[i] = h;
  p.density[i] = density;
  p.mass[i] = density * volume;
  p.sound_speed[i] = kSteel.initial_sound_speed();
}

// A jittered lattice of n³ particles of spacing 1 mm, h = 1.2 mm, with
// random velocities (±vmax) and stresses (±smax); every `bound_every`-th
// particle bound, the rest active.
SphSystem jittered_block(int n, unsigned seed, double vmax, double smax, int bound_every,
                         SphControls controls = {}) {
  const std::size_t count = static_cast<std::size_t>(n) * n * n;
  SphSystem system(count, controls);
  ParticleArrays& p = system.particles();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.15e-3, 0.15e-3), u(-1.0, 1.0), rho(7500.0, 8200.0);
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++i) {
        fill_particle(p, i, (a + 0.5) * 1e-3 + jitter(random), (b + 0.5) * 1e-3 + jitter(random),
                      -(c + 0.5) * 1e-3 + jitter(random), 1.2e-3 * (1.0 + 0.1 * u(random)),
                      rho(random));
        p.vx[i] = vmax * u(random);
        p.vy[i] = vmax * u(random);
        p.vz[i] = vmax * u(random);
        for (auto& s : p.stress) s[i] = smax * u(random);
        if (bound_every > 0 && i % bound_every == 0) p.state[i] = ParticleState::bound;
        else system.activate(i);
      }
  return system;
}

TEST(SphForces, PairForcesAreEqualAndOppositeIncludingBoundParticles) {
  // Random stresses up to 100 MPa and velocities up to 50 m/s (viscosity
  // active for half the pairs); every 4th particle bound.
  SphSystem system = jittered_block(9, 3, 50.0, 1e8, 4);
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());  // lists only: dt = 0 changes nothing
  system.add_pair_forces();
  const ParticleArrays& p = system.particles();
  double total[3] = {}, magnitude = 0.0, on_bound = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    total[0] += p.fx[i];
    total[1] += p.fy[i];
    total[2] += p.fz[i];
    const double f = std::hypot(p.fx[i], p.fy[i], p.fz[i]);
    magnitude += f;
    if (p.state[i] == ParticleState::bound) on_bound += f;
  }
  ASSERT_GT(system.bound_participants().size(), 100u);
  EXPECT_GT(on_bound, 0.1 * magnitude) << "bound particles carry their share of the pair forces";
  // Each pair term is evaluated from both sides with exactly negated
  // factors; only the final m_i·Σ and the summation orders round: the
  // residue is a few ulp of the largest forces (measured 7e-18 of Σ|f|).
  // 1e-15 of Σ|f| allows ~100× that; one unpaired term would be ~1e-3.
  for (double t : total) EXPECT_LT(std::abs(t), 1e-15 * magnitude);
  std::printf("measured |sum f| / sum |f| = %.2e (limit 1e-15)\n",
              std::max({std::abs(total[0]), std::abs(total[1]), std::abs(total[2])}) / magnitude);

  // Over a step: the active particles' momentum changes by exactly minus
  // what the bound particles receive (the elements would take it).
  double before[3] = {}, after[3] = {}, bound_impulse[3] = {}, momentum_scale = 0.0;
  const double dt = 1e-8;
  for (int a : system.active_particles()) {
    momentum_scale += p.mass[a] * std::hypot(p.vx[a], p.vy[a], p.vz[a]);
    before[0] += p.mass[a] * p.vx[a];
    before[1] += p.mass[a] * p.vy[a];
    before[2] += p.mass[a] * p.vz[a];
  }
  for (int b : system.bound_participants()) {
    bound_impulse[0] += dt * p.fx[b];
    bound_impulse[1] += dt * p.fy[b];
    bound_impulse[2] += dt * p.fz[b];
  }
  system.integrate_active(dt, dt);
  for (int a : system.active_particles()) {
    after[0] += p.mass[a] * p.vx[a];
    after[1] += p.mass[a] * p.vy[a];
    after[2] += p.mass[a] * p.vz[a];
  }
  // Rounding: of the impulses (1e-14 of Σ|f|Δt, as above with room for the
  // integration) and of the two momentum sums (1e-15 of Σ m|v|, ~10 ulp).
  for (int c = 0; c < 3; ++c)
    EXPECT_LT(std::abs(after[c] - before[c] + bound_impulse[c]),
              1e-14 * magnitude * dt + 1e-15 * momentum_scale);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.fx[i], 0.0) << "forces zeroed";
}

TEST(SphForces, TensionAttractsAndCompressionRepels) {
  for (const double sxx : {+1e6, -1e6}) {
    SphSystem system(2);
    ParticleArrays& p = system.particles();
    fill_particle(p, 0, 0.0, 0.0, 0.0, 1.2e-3);
    fill_particle(p, 1, 1e-3, 0.0, 0.0, 1.2e-3);
    for (std::size_t i = 0; i < 2; ++i) {
      p.stress[0][i] = sxx;  // uniaxial along the pair's axis
      system.activate(i);
    }
    ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
    system.add_pair_forces();
    // Particle 1 sits at +x: tension pulls 0 towards it, compression pushes away.
    if (sxx > 0.0) EXPECT_GT(p.fx[0], 0.0);
    else EXPECT_LT(p.fx[0], 0.0);
    EXPECT_EQ(p.fx[0], -p.fx[1]);
    EXPECT_EQ(p.fy[0], 0.0);
    // Magnitude: 2 m² (σ/ρ²) |W'(r, h)| exactly.
    const double expected = 2.0 * p.mass[0] * p.mass[1] * std::abs(sxx) / (7850.0 * 7850.0) *
                            std::abs(sph_kernel::derivative(1e-3, 1.2e-3));
    EXPECT_NEAR(std::abs(p.fx[0]), expected, 1e-12 * expected);
  }
}

TEST(SphForces, BoundParticlesKeepTheirStateAndActiveOnesFollowTheMaterial) {
  // Uniform compression v = −ε̇ x: the active particles' density rises and
  // their stress becomes compressive; the bound particles' fields are the
  // coupling code's and stay as written.
  SphSystem system = jittered_block(8, 5, 0.0, 0.0, 3);
  ParticleArrays& p = system.particles();
  const double rate = 1e3;  // 1/s
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = -rate * p.x[i];
    p.vy[i] = -rate * p.y[i];
    p.vz[i] = -rate * p.z[i];
  }
  const ParticleArrays before = p;
  const double dt = 1e-8;
  ASSERT_TRUE(system.update_state(dt, Material{kSteel}).ok());
  int interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.state[i] == ParticleState::bound) {
      EXPECT_EQ(p.density[i], before.density[i]);
      EXPECT_EQ(p.h[i], before.h[i]);
      EXPECT_EQ(p.stress[0][i], before.stress[0][i]);
      EXPECT_EQ(p.internal_energy[i], 0.0);
      continue;
    }
    EXPECT_GT(p.density[i], before.density[i]) << i;
    EXPECT_LT(p.h[i], before.h[i]) << i;
    // Interior particles (full support): dρ/dt = 3 ε̇ ρ within the jittered
    // lattice's consistency error; 15% covers the 0.15 mm jitter.
    const bool inside = p.x[i] > 3e-3 && p.x[i] < 5e-3 && p.y[i] > 3e-3 && p.y[i] < 5e-3 &&
                        p.z[i] < -3e-3 && p.z[i] > -5e-3;
    if (inside) {
      ++interior;
      const double expected = 3.0 * rate * before.density[i] * dt;
      EXPECT_NEAR(p.density[i] - before.density[i], expected, 0.15 * expected) << i;
      // σ = (3K)(ε̇ dt) hydrostatic: pressure K·3ε̇dt, same 15%.
      const double pressure = kSteel.bulk_modulus() * 3.0 * rate * dt;
      EXPECT_NEAR(p.pressure[i], pressure, 0.15 * pressure) << i;
      // dh/dt = h ∇·v / 3 = −ε̇ h, same 15%.
      const double dh = -rate * before.h[i] * dt;
      EXPECT_NEAR(p.h[i] - before.h[i], dh, 0.15 * std::abs(dh)) << i;
    }
  }
  EXPECT_GT(interior, 3);
}

TEST(SphForces, StableStepIsCourantOnSmoothingLengthOverSoundPlusParticleSpeed) {
  // A pair at rest relative to each other (no viscosity), moving at 300 m/s:
  // Δt = 0.3 h / (c + |v|) exactly (h does not change: ∇·v = 0).
  SphSystem system(2);
  ParticleArrays& p = system.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    fill_particle(p, i, 1e-3 * static_cast<double>(i), 0.0, 0.0, 1.2e-3);
    p.vx[i] = 300.0;
    system.activate(i);
  }
  SphStateResult r = system.update_state(1e-9, Material{kSteel});
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.stable_dt, 0.3 * 1.2e-3 / (kSteel.initial_sound_speed() + 300.0));
  // Approaching at 2w: the quadratic viscosity's signal speed 1.2 β μ joins,
  // μ = h w_ij·x_ij/(r² + ε h²) with the pair's h_ij.
  p.vx[0] = 50.0;
  p.vx[1] = -50.0;
  r = system.update_state(1e-12, Material{kSteel});
  ASSERT_TRUE(r.ok());
  const double h = p.h[0], mu = 1.2e-3 * 100.0 * 1e-3 / (1e-6 + 0.01 * 1.2e-3 * 1.2e-3);
  EXPECT_NEAR(r.stable_dt, 0.3 * h / (p.sound_speed[0] + 50.0 + 1.2 * 2.0 * mu), 1e-6 * r.stable_dt);
}

TEST(SphForces, AParticleWithANonFiniteStateIsNamedWithItsState) {
  // An infinite stress on one of two receding particles: the update fails
  // and names the particle, its density and where it is.
  SphSystem system(2);
  ParticleArrays& p = system.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    fill_particle(p, i, 1e-3 * static_cast<double>(i), 0.0, 0.0, 1.2e-3);
    p.vx[i] = i == 0 ? -1000.0 : 1000.0;
    system.activate(i);
  }
  p.stress[0][0] = std::numeric_limits<double>::infinity();
  const SphStateResult r = system.update_state(1e-9, Material{kSteel});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.first_bad_particle, 0);
  EXPECT_NE(r.message.find("SPH particle 0 (element -1): density 78"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("pressure -inf Pa"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("speed 1000 m/s at (0, 0, 0) m"), std::string::npos) << r.message;
}

TEST(SphForces, ADensityFollowsAHomogeneousExpansionWhateverItsNeighboursDensity) {
  // A 9³ lattice (1 mm, h = 1.2 mm) in ballistic homogeneous expansion,
  // x(t) = x0 (1 + ε̇t). Continuity is linear in ρ along a particle's path,
  // so every particle's density falls by the same ratio, (1 + ε̇t)^−3 = 0.510
  // at 1.252, whatever its density beside its neighbours'. The centre one is
  // dilated (0.7 of their density, same mass), as a fragment that has begun
  // to separate. Both it and its neighbour must keep the analytic ratio within
  // 3%. What SPH itself owes: the kernel's first moment on this lattice,
  // κ = −Σ_j V_j W'_ij/r_ij x_ij² = 0.982 (computed below), leaves the
  // divergence 1.8% short of 3ε̇ (+1.2% on the ratio), its feedback through
  // the neighbours' volumes m/ρ adds 0.5%, and the dilated particle's larger
  // volume in its neighbours' sums about 1% more (measured: centre 0.523,
  // neighbour 0.517). The mass-weighted form dρ_i/dt = Σ m_j v_ij·∇W takes
  // the denser neighbours' rate: it left the centre at 0.318 of its start, 38%
  // off, and passes zero soon after.
  constexpr int n = 9;
  constexpr double spacing = 1e-3, h0 = 1.2 * spacing, rate = 1e4, dt = 4e-7, centre = 4 * spacing;
  SphSystem system(n * n * n);
  ParticleArrays& p = system.particles();
  std::size_t i = 0, middle = 0;
  double kappa = 0.0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++i) {
        fill_particle(p, i, a * spacing, b * spacing, c * spacing, h0);
        if (a == 4 && b == 4 && c == 4) middle = i, p.density[i] *= 0.7;
        p.vx[i] = rate * (p.x[i] - centre);
        p.vy[i] = rate * (p.y[i] - centre);
        p.vz[i] = rate * (p.z[i] - centre);
        system.activate(i);
        const double dx = p.x[i] - centre, dy = p.y[i] - centre, dz = p.z[i] - centre;
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 > 0.0 && r2 < 4.0 * h0 * h0)
          kappa -= spacing * spacing * spacing * sph_kernel::gradient_factor_pair(r2, h0) * dx * dx;
      }
  const std::size_t beside = middle + 1;
  const double start_middle = p.density[middle], start_beside = p.density[beside];
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  const int steps = 63;  // ε̇t = 0.252
  for (int s = 0; s < steps; ++s) {
    for (std::size_t k = 0; k < p.size(); ++k) p.x[k] += dt * p.vx[k], p.y[k] += dt * p.vy[k], p.z[k] += dt * p.vz[k];
    const SphStateResult r = system.update_state(dt, Material{kSteel});
    ASSERT_TRUE(r.ok()) << r.message;
  }
  EXPECT_NEAR(kappa, 0.982, 0.001);
  const double expected = std::pow(1.0 + rate * dt * steps, -3.0);
  EXPECT_NEAR(p.density[middle] / start_middle, expected, 0.03 * expected);
  EXPECT_NEAR(p.density[beside] / start_beside, expected, 0.03 * expected);
}

// Runs `steps` full cycles (forces, integration, state) at a fixed step.
template <class MaterialModel>
void run_cycles(SphSystem& system, const MaterialModel& material, int steps, double dt) {
  ASSERT_TRUE(system.update_state_with(0.0, material).ok());
  for (int s = 0; s < steps; ++s) {
    system.add_pair_forces();
    ASSERT_EQ(system.integrate_active(dt, dt), -1);
    const SphStateResult r = system.update_state_with(dt, material);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_GT(r.stable_dt, dt);
  }
}

TEST(SphForces, KineticPlusInternalEnergyIsConserved) {
  // An isolated elastic steel block (512 particles, all active, zero
  // stress) with a converging velocity field v = −ε̇ (x − x_c), ε̇ = 5000/s:
  // it compresses, rebounds and rings while kinetic energy turns into
  // strain energy and viscous heat and back. Over 200 steps at half the
  // stable step, kinetic + internal must stay at its initial value. The
  // second half of each step's internal-energy booking is evaluated at
  // x_{n+1} with the viscosity of v_{n+1/2} rather than with the exact
  // force of the step (sph_forces.hpp): an O(Δt²) mismatch, measured at
  // 0.58% at most and bounded (no drift). 1% of the initial energy catches
  // a lost half pair term (50%) or the single-sided booking (22% here).
  SphSystem system = jittered_block(8, 9, 0.0, 0.0, 0);
  ParticleArrays& p = system.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = -5e3 * (p.x[i] - 4e-3);
    p.vy[i] = -5e3 * (p.y[i] - 4e-3);
    p.vz[i] = -5e3 * (p.z[i] + 4e-3);
  }
  const double dt = 0.5 * 0.3 * 1.0e-3 / kSteel.initial_sound_speed();
  const double initial = system.active_kinetic_energy();
  double min_kinetic = initial, worst = 0.0;
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  for (int s = 0; s < 200; ++s) {
    system.add_pair_forces();
    system.integrate_active(dt, dt);
    ASSERT_TRUE(system.update_state(dt, Material{kSteel}).ok());
    min_kinetic = std::min(min_kinetic, system.active_kinetic_energy());
    const double total = system.active_kinetic_energy() + system.active_internal_energy();
    ASSERT_NEAR(total, initial, 0.01 * initial) << "step " << s;
    worst = std::max(worst, std::abs(total / initial - 1.0));
  }
  std::printf("measured energy error %.2e of the initial energy (limit 1e-2)\n", worst);
  EXPECT_LT(min_kinetic, 0.8 * initial) << "energy was actually exchanged";
}

// The full model of a half (or quarter) block: every particle and its
// images across x = 0 (and y = 0), as explicit particles.
SphSystem explicit_full_model(const SphSystem& half, bool mirror_y) {
  const ParticleArrays& h = half.particles();
  const int copies = mirror_y ? 4 : 2;
  SphSystem full(h.size() * copies);
  ParticleArrays& f = full.particles();
  for (int copy = 0; copy < copies; ++copy) {
    const double sx = (copy & 1) ? -1.0 : 1.0, sy = (copy & 2) ? -1.0 : 1.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const std::size_t k = copy * h.size() + i;
      fill_particle(f, k, sx * h.x[i], sy * h.y[i], h.z[i], h.h[i], h.density[i],
                    h.mass[i] / h.density[i]);
      f.vx[k] = sx * h.vx[i];
      f.vy[k] = sy * h.vy[i];
      f.vz[k] = h.vz[i];
      for (int c = 0; c < 3; ++c) f.stress[c][k] = h.stress[c][i];
      f.stress[3][k] = sx * sy * h.stress[3][i];
      f.stress[4][k] = sy * h.stress[4][i];
      f.stress[5][k] = sx * h.stress[5][i];
      if (h.state[i] == ParticleState::active) full.activate(k);
      else f.state[k] = h.state[i];
    }
  }
  return full;
}

void expect_mirror_equals_full(bool mirror_y) {
  SphControls controls;
  controls.symmetry.x = true;
  controls.symmetry.y = mirror_y;
  SphSystem half = jittered_block(6, 13, 30.0, 5e7, 5, controls);
  SphSystem full = explicit_full_model(half, mirror_y);
  const double dt = 2e-8;
  for (SphSystem* s : {&half, &full}) {
    ASSERT_TRUE(s->update_state(dt, Material{kSteel}).ok());
    s->add_pair_forces();
  }
  const ParticleArrays& h = half.particles();
  const ParticleArrays& f = full.particles();
  double scale = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) scale = std::max(scale, std::hypot(h.fx[i], h.fy[i], h.fz[i]));
  ASSERT_GT(scale, 0.0);
  int near_plane = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    worst = std::max({worst, std::abs(h.fx[i] - f.fx[i]), std::abs(h.fy[i] - f.fy[i]),
                      std::abs(h.fz[i] - f.fz[i])});
    // Same pair terms, summed in a different order: rounding only (measured
    // 2e-16 of the largest force). 1e-14 allows 50× that and is far below
    // any missing or mis-signed image (the plain block differs by > 1%).
    EXPECT_NEAR(h.fx[i], f.fx[i], 1e-14 * scale) << i;
    EXPECT_NEAR(h.fy[i], f.fy[i], 1e-14 * scale) << i;
    EXPECT_NEAR(h.fz[i], f.fz[i], 1e-14 * scale) << i;
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(h.stress[c][i], f.stress[c][i], 1e-12 * 5e7) << i;
    EXPECT_NEAR(h.density[i], f.density[i], 1e-12 * h.density[i]) << i;
    if (h.x[i] < 1e-3 || (mirror_y && h.y[i] < 1e-3)) ++near_plane;
  }
  EXPECT_GT(near_plane, 20);
  std::printf("measured max force difference %.2e of the largest force (limit 1e-14)\n",
              worst / scale);
  // The images matter: without them the plane particles' forces differ.
  SphSystem plain = jittered_block(6, 13, 30.0, 5e7, 5);
  ASSERT_TRUE(plain.update_state(dt, Material{kSteel}).ok());
  plain.add_pair_forces();
  double difference = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i)
    difference = std::max(difference, std::abs(plain.particles().fx[i] - h.fx[i]));
  EXPECT_GT(difference, 0.01 * scale);
}

// The bound particles' half of the pair work, ½Δt_v Σ_b m_b de_b/dt, by
// brute force over every bound particle and every active one and its
// mirror images, from the momentum equation's pair terms written out here
// (sph_forces.hpp: de_i/dt = ½ Σ_j m_j (v_j − v_i)·(σ_i/ρ_i² + σ_j/ρ_j² −
// Π_ij I)·∇_i W_ij), with the state the search saw.
double bound_share_by_brute_force(const ParticleArrays& p, const SphControls& c, double half_dt) {
  double sum = 0.0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (p.state[b] != ParticleState::bound) continue;
    double rate = 0.0;
    for (std::size_t a = 0; a < p.size(); ++a) {
      if (p.state[a] != ParticleState::active) continue;
      for (int mirror = 0; mirror < 4; ++mirror) {
        if (((mirror & 1) && !c.symmetry.x) || ((mirror & 2) && !c.symmetry.y)) continue;
        const double sx = (mirror & 1) ? -1.0 : 1.0, sy = (mirror & 2) ? -1.0 : 1.0;
        const double xa[3] = {sx * p.x[a], sy * p.y[a], p.z[a]}, va[3] = {sx * p.vx[a], sy * p.vy[a], p.vz[a]};
        const double d[3] = {p.x[b] - xa[0], p.y[b] - xa[1], p.z[b] - xa[2]};
        const double w[3] = {va[0] - p.vx[b], va[1] - p.vy[b], va[2] - p.vz[b]};  // v_a − v_b
        const double h = 0.5 * (p.h[a] + p.h[b]), r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (!(r2 < 4.0 * h * h)) continue;
        double g[3];
        sph_kernel::gradient(d, h, g);
        const double approach = -(w[0] * d[0] + w[1] * d[1] + w[2] * d[2]);  // (v_b − v_a)·(x_b − x_a)
        const double mu = h * approach / (r2 + c.epsilon * h * h);
        const double pi = approach < 0.0 ? (-c.alpha * 0.5 * (p.sound_speed[a] + p.sound_speed[b]) * mu +
                                            c.beta * mu * mu) / (0.5 * (p.density[a] + p.density[b]))
                                         : 0.0;
        // σ_a/ρ_a² + σ_b/ρ_b² − Π I, the image's shear components reflected.
        const double flip[6] = {1.0, 1.0, 1.0, sx * sy, sy, sx};
        double t[6];
        for (int k = 0; k < 6; ++k)
          t[k] = flip[k] * p.stress[k][a] / (p.density[a] * p.density[a]) +
                 p.stress[k][b] / (p.density[b] * p.density[b]) - (k < 3 ? pi : 0.0);
        const double traction[3] = {t[0] * g[0] + t[3] * g[1] + t[5] * g[2], t[3] * g[0] + t[1] * g[1] + t[4] * g[2],
                                    t[5] * g[0] + t[4] * g[1] + t[2] * g[2]};
        rate += 0.5 * p.mass[a] * (w[0] * traction[0] + w[1] * traction[1] + w[2] * traction[2]);
      }
    }
    sum += half_dt * p.mass[b] * rate;
  }
  return sum;
}

TEST(SphForces, TheBoundParticlesShareOfThePairWorkIsTheirOwnPairTerms) {
  // It is booked from the active side (each active particle's terms with its
  // bound partners, times its mass): the same sum as the bound particles'
  // own terms, in another order. Random velocities, stresses and smoothing
  // lengths, a bound particle in five, both mirror planes.
  SphControls controls;
  controls.symmetry.x = controls.symmetry.y = true;
  SphSystem system = jittered_block(6, 23, 40.0, 5e7, 5, controls);
  const double dt = 2e-8;
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  system.add_pair_forces();
  ASSERT_EQ(system.integrate_active(dt, dt), -1);
  const double before = system.coupling_energy();
  const ParticleArrays searched = system.particles();  // what update_state's search gathers
  ASSERT_TRUE(system.update_state(dt, Material{kSteel}).ok());
  const double expected = bound_share_by_brute_force(searched, controls, 0.5 * dt);
  // Rounding only: the same terms in another order and factored as m_a·(…)
  // (measured below 1e-14 relative); a dropped image or a wrong partner
  // changes it by far more than 1e-10.
  ASSERT_GT(std::abs(expected), 0.0);
  EXPECT_NEAR(system.coupling_energy() - before, expected, 1e-10 * std::abs(expected));
  std::printf("measured relative difference %.2e (limit 1e-10)\n",
              std::abs((system.coupling_energy() - before) / expected - 1.0));
}

TEST(SphForces, MirrorPlaneXEqualsTheExplicitFullModel) { expect_mirror_equals_full(false); }
TEST(SphForces, MirrorPlanesXAndYEqualTheExplicitQuarterModel) { expect_mirror_equals_full(true); }

std::vector<double> run_with_threads(int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  // 10 648 particles (every loop goes parallel, the copy loops too:
  // kParallelCopyThreshold = 8192; the bound-candidate scan has 3 blocks),
  // HJC concrete, converging velocities so that pressure, damage and
  // viscosity all act.
  SphControls controls;
  controls.symmetry.x = true;  // mirror images in the parallel loops too
  SphSystem system = jittered_block(22, 17, 0.0, 1e6, 6, controls);
  ParticleArrays& p = system.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.density[i] = 2400.0;
    p.mass[i] = 2400.0 * 1e-9;
    p.vx[i] = -3e4 * (p.x[i] - 11e-3);
    p.vy[i] = -3e4 * (p.y[i] - 11e-3);
    p.vz[i] = -3e4 * (p.z[i] + 11e-3);
  }
  const HjcMaterial concrete = std::get<HjcMaterial>(to_material(defaults::table1_concrete()));
  for (std::size_t i = 0; i < p.size(); ++i) p.sound_speed[i] = concrete.initial_sound_speed();
  run_cycles(system, concrete, 8, 2e-8);
  std::vector<double> out;
  for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.density, &p.h, &p.damage,
                        &p.internal_energy, &p.stress[0], &p.stress[3]})
    out.insert(out.end(), a->begin(), a->end());
  out.push_back(system.coupling_energy());
  omp_set_num_threads(saved);
  return out;
}

TEST(SphForces, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  const std::vector<double> one = run_with_threads(1);
  const std::vector<double> two = run_with_threads(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
  double damage = 0.0;
  for (double v : one) damage = std::max(damage, std::isfinite(v) ? 0.0 : 1.0);
  EXPECT_EQ(damage, 0.0) << "all finite";
}

}  // namespace
}  // namespace crater
