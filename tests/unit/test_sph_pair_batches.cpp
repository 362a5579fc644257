// The SPH pair loop runs kLanes neighbours at a time (sph_detail::
// for_each_pair_batch). Each lane must do exactly the arithmetic of one pair
// and the sums must take the pairs in list order, so the batched forces must
// equal, bit for bit, a pair-by-pair evaluation of the formulas of
// sph_forces.hpp written out here in the same operation order. The lists
// have every length modulo kLanes, partners beyond the support (the
// search's skin), approaching and receding pairs, bound partners and mirror
// images.
#include <gtest/gtest.h>

#include <random>

#include "materials/elastic.hpp"
#include "sph/kernel.hpp"
#include "sph/sph_system.hpp"

namespace crater {
namespace {

const ElasticMaterial kSteel{7850.0, 2.0e11, 0.3};

// A jittered 8³ lattice against the planes x = 0 and y = 0 (mirrored),
// random velocities, stresses, densities and h; every third particle bound.
SphSystem mirrored_block() {
  SphControls controls;
  controls.symmetry.x = controls.symmetry.y = true;
  const int n = 8;
  SphSystem system(static_cast<std::size_t>(n * n * n), controls);
  ParticleArrays& p = system.particles();
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++i) {
        p.x[i] = (a + 0.5 + 0.2 * u(random)) * 1e-3;
        p.y[i] = (b + 0.5 + 0.2 * u(random)) * 1e-3;
        p.z[i] = -(c + 0.5 + 0.2 * u(random)) * 1e-3;
        p.h[i] = p.h0[i] = 1.2e-3 * (1.0 + 0.15 * u(random));
        p.density[i] = 7850.0 * (1.0 + 0.05 * u(random));
        p.mass[i] = p.density[i] * 1e-9;
        p.sound_speed[i] = kSteel.initial_sound_speed() * (1.0 + 0.1 * u(random));
        p.vx[i] = 80.0 * u(random);
        p.vy[i] = 80.0 * u(random);
        p.vz[i] = 80.0 * u(random);
        for (auto& s : p.stress) s[i] = 2e8 * u(random);
        if (i % 3 == 0) p.state[i] = ParticleState::bound;
        else system.activate(i);
      }
  return system;
}

struct PairByPair {
  double f[3] = {0.0, 0.0, 0.0};  // m_i Σ_j m_j t_ij
  double energy_rate = 0.0;       // ½ Σ_j m_j (v_j − v_i)·t_ij
  int inside = 0, beyond = 0, approaching = 0;
};

// The pair forces of entry i, one pair at a time.
PairByPair pair_by_pair(const SphEntries& e, const NeighbourLists& lists, const SphControls& c, std::size_t i) {
  PairByPair out;
  double ax = 0.0, ay = 0.0, az = 0.0, power = 0.0;
  for (int n = lists.begin(i); n < lists.end(i); ++n) {
    const std::size_t j = static_cast<std::size_t>(lists.neighbours[n]);
    const double dx = e.x[i] - e.x[j], dy = e.y[i] - e.y[j], dz = e.z[i] - e.z[j];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double hij = 0.5 * (e.h[i] + e.h[j]);
    if (r2 >= 4.0 * hij * hij) {
      ++out.beyond;
      continue;
    }
    ++out.inside;
    const double f = sph_kernel::gradient_factor_pair(r2, hij);
    const double gx = f * dx, gy = f * dy, gz = f * dz;
    const double approach = (e.vx[i] - e.vx[j]) * dx + (e.vy[i] - e.vy[j]) * dy + (e.vz[i] - e.vz[j]) * dz;
    double pi = 0.0;
    if (approach < 0.0) {
      ++out.approaching;
      const double mu = hij * approach / (r2 + c.epsilon * hij * hij);
      pi = 2.0 * (-c.alpha * 0.5 * (e.sound_speed[i] + e.sound_speed[j]) * mu + c.beta * mu * mu) /
           (e.density[i] + e.density[j]);
    }
    double a[6];
    for (int k = 0; k < 6; ++k) a[k] = e.stress_over_rho2[k][i] + e.stress_over_rho2[k][j] - (k < 3 ? pi : 0.0);
    const double tx = a[0] * gx + a[3] * gy + a[5] * gz;
    const double ty = a[3] * gx + a[1] * gy + a[4] * gz;
    const double tz = a[5] * gx + a[4] * gy + a[2] * gz;
    const double mj = e.mass[j];
    ax += mj * tx;
    ay += mj * ty;
    az += mj * tz;
    power += mj * ((e.vx[j] - e.vx[i]) * tx + (e.vy[j] - e.vy[i]) * ty + (e.vz[j] - e.vz[i]) * tz);
  }
  out.f[0] = e.mass[i] * ax;
  out.f[1] = e.mass[i] * ay;
  out.f[2] = e.mass[i] * az;
  out.energy_rate = 0.5 * power;
  return out;
}

TEST(SphPairBatches, BatchedPairForcesEqualThePairByPairFormulasBitwise) {
  SphSystem system = mirrored_block();
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());  // lists only: dt = 0 changes nothing
  system.add_pair_forces();  // onto zeroed forces: f = 0 + m_i Σ, exactly m_i Σ
  const SphEntries& e = system.entries();
  const NeighbourLists& lists = system.neighbour_lists();
  const ParticleArrays& p = system.particles();

  int checked = 0, bound_checked = 0, inside = 0, beyond = 0, approaching = 0, images = 0;
  bool remainders[kLanes] = {};
  for (std::size_t i = 0; i < e.size(); ++i) {
    images += e.real[i] ? 0 : 1;
    if (!e.real[i] || lists.begin(i) == lists.end(i)) continue;
    remainders[(lists.end(i) - lists.begin(i)) % kLanes] = true;
    const PairByPair expected = pair_by_pair(e, lists, system.controls(), i);
    const std::size_t a = static_cast<std::size_t>(e.source[i]);
    EXPECT_EQ(p.fx[a], expected.f[0]) << "entry " << i;
    EXPECT_EQ(p.fy[a], expected.f[1]) << "entry " << i;
    EXPECT_EQ(p.fz[a], expected.f[2]) << "entry " << i;
    EXPECT_EQ(e.energy_rate[i], expected.energy_rate) << "entry " << i;
    ++checked;
    bound_checked += e.bound[i];
    inside += expected.inside;
    beyond += expected.beyond;
    approaching += expected.approaching;
  }
  // The comparison covers what the batches mask and pad.
  EXPECT_GT(bound_checked, 50);
  EXPECT_GT(images, 100);
  EXPECT_GT(beyond, 100) << "partners beyond the support are masked out";
  EXPECT_GT(approaching, inside / 4);
  EXPECT_LT(approaching, 3 * inside / 4);
  for (int r = 0; r < kLanes; ++r) EXPECT_TRUE(remainders[r]) << "a list of length " << r << " mod kLanes";
  EXPECT_GT(checked, 300);
}

}  // namespace
}  // namespace crater
