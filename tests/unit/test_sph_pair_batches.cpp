// The SPH pair loop runs kLanes neighbours at a time (sph_detail::
// for_each_pair_batch). Each lane must do exactly the arithmetic of one pair
// and the sums must take the pairs in list order, so the batched forces must
// equal, bit for bit, a pair-by-pair evaluation of the formulas of
// sph_forces.hpp written out here in the same operation order. The lists
// have every length modulo kLanes, partners beyond the support (the
// search's skin), approaching and receding pairs, bound partners and mirror
// images. The bound particles' forces, summed from their active partners'
// terms, must equal the same formulas evaluated from the bound side against
// every active particle and image (brute force), to summation rounding.
#include <gtest/gtest.h>

#include <cmath>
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

// The fields of one point of a pair, as the SPH sums see them (σ/ρ²).
struct Point {
  double x, y, z, vx, vy, vz, mass, density, h, sound_speed, s[6];
};

Point entry_point(const SphEntries& e, std::size_t i) {
  Point q{e.x[i], e.y[i], e.z[i], e.vx[i], e.vy[i], e.vz[i], e.mass[i], e.density[i], e.h[i], e.sound_speed[i], {}};
  for (int k = 0; k < 6; ++k) q.s[k] = e.stress_over_rho2[k][i];
  return q;
}

// Particle a, or its image across the planes in `mirror`, from the
// particle arrays (the reflection written out here, not gather_entries').
Point particle_point(const ParticleArrays& p, std::size_t a, int mirror) {
  const double sx = (mirror & kMirrorX) ? -1.0 : 1.0, sy = (mirror & kMirrorY) ? -1.0 : 1.0;
  const double inv = 1.0 / (p.density[a] * p.density[a]);
  return {sx * p.x[a], sy * p.y[a], p.z[a], sx * p.vx[a], sy * p.vy[a], p.vz[a], p.mass[a], p.density[a], p.h[a],
          p.sound_speed[a],
          {p.stress[0][a] * inv, p.stress[1][a] * inv, p.stress[2][a] * inv, sx * sy * p.stress[3][a] * inv,
           sy * p.stress[4][a] * inv, sx * p.stress[5][a] * inv}};
}

struct PairTerm {
  bool inside = false, approaching = false;
  double t[3] = {0.0, 0.0, 0.0};  // (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij
  double dot = 0.0;               // (v_j − v_i)·t
};

// One pair's terms, the formulas of sph_forces.hpp in their operation order.
PairTerm pair_term(const Point& i, const Point& j, const SphControls& c) {
  PairTerm out;
  const double dx = i.x - j.x, dy = i.y - j.y, dz = i.z - j.z;
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double hij = 0.5 * (i.h + j.h);
  if (r2 >= 4.0 * hij * hij) return out;
  out.inside = true;
  const double f = sph_kernel::gradient_factor_pair(r2, hij);
  const double gx = f * dx, gy = f * dy, gz = f * dz;
  const double approach = (i.vx - j.vx) * dx + (i.vy - j.vy) * dy + (i.vz - j.vz) * dz;
  double pi = 0.0;
  if (approach < 0.0) {
    out.approaching = true;
    const double mu = hij * approach / (r2 + c.epsilon * hij * hij);
    pi = 2.0 * (-c.alpha * 0.5 * (i.sound_speed + j.sound_speed) * mu + c.beta * mu * mu) / (i.density + j.density);
  }
  double a[6];
  for (int k = 0; k < 6; ++k) a[k] = i.s[k] + j.s[k] - (k < 3 ? pi : 0.0);
  out.t[0] = a[0] * gx + a[3] * gy + a[5] * gz;
  out.t[1] = a[3] * gx + a[1] * gy + a[4] * gz;
  out.t[2] = a[5] * gx + a[4] * gy + a[2] * gz;
  out.dot = (j.vx - i.vx) * out.t[0] + (j.vy - i.vy) * out.t[1] + (j.vz - i.vz) * out.t[2];
  return out;
}

struct PairByPair {
  double f[3] = {0.0, 0.0, 0.0};  // m_i Σ_j m_j t_ij
  double energy_rate = 0.0;       // ½ Σ_j m_j (v_j − v_i)·t_ij
  int inside = 0, beyond = 0, approaching = 0;
};

// The pair forces of active entry i, one pair at a time in list order.
PairByPair pair_by_pair(const SphEntries& e, const NeighbourLists& lists, const SphControls& c, std::size_t i) {
  PairByPair out;
  double ax = 0.0, ay = 0.0, az = 0.0, power = 0.0;
  const Point pi = entry_point(e, i);
  for (int n = lists.begin(i); n < lists.end(i); ++n) {
    const std::size_t j = static_cast<std::size_t>(lists.neighbours[n]);
    const PairTerm term = pair_term(pi, entry_point(e, j), c);
    if (!term.inside) {
      ++out.beyond;
      continue;
    }
    ++out.inside;
    out.approaching += term.approaching ? 1 : 0;
    const double mj = e.mass[j];
    ax += mj * term.t[0];
    ay += mj * term.t[1];
    az += mj * term.t[2];
    power += mj * term.dot;
  }
  out.f[0] = e.mass[i] * ax;
  out.f[1] = e.mass[i] * ay;
  out.f[2] = e.mass[i] * az;
  out.energy_rate = 0.5 * power;
  return out;
}

// A bound particle's pair forces from its own side, by testing every
// active particle and image: m_b Σ m_a t_ba, and Σ |m_b m_a t_ba| per axis
// (the scale of its rounding).
struct BoundSide {
  double f[3] = {0.0, 0.0, 0.0}, scale[3] = {0.0, 0.0, 0.0};
  double energy_rate = 0.0, energy_scale = 0.0;
  int pairs = 0, image_pairs = 0;
};
BoundSide bound_side(const SphSystem& system, std::size_t b) {
  const ParticleArrays& p = system.particles();
  const SphControls& c = system.controls();
  BoundSide out;
  const Point own = particle_point(p, b, 0);
  for (const int a : system.active_particles())
    for (int mirror = 0; mirror < 4; ++mirror) {
      if (((mirror & kMirrorX) && !c.symmetry.x) || ((mirror & kMirrorY) && !c.symmetry.y)) continue;
      const PairTerm term = pair_term(own, particle_point(p, static_cast<std::size_t>(a), mirror), c);
      if (!term.inside) continue;
      ++out.pairs;
      out.image_pairs += mirror ? 1 : 0;
      for (int k = 0; k < 3; ++k) {
        out.f[k] += p.mass[b] * p.mass[a] * term.t[k];
        out.scale[k] += std::abs(p.mass[b] * p.mass[a] * term.t[k]);
      }
      out.energy_rate += 0.5 * p.mass[a] * term.dot;
      out.energy_scale += std::abs(0.5 * p.mass[a] * term.dot);
    }
  return out;
}

TEST(SphPairBatches, BatchedPairForcesEqualThePairByPairFormulasBitwise) {
  SphSystem system = mirrored_block();
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());  // lists only: dt = 0 changes nothing
  system.add_pair_forces();  // onto zeroed forces: f = 0 + m_i Σ, exactly m_i Σ
  const SphEntries& e = system.entries();
  const NeighbourLists& lists = system.neighbour_lists();
  const ParticleArrays& p = system.particles();

  int checked = 0, bound_checked = 0, bound_images = 0, inside = 0, beyond = 0, approaching = 0, images = 0;
  bool remainders[kLanes] = {};
  for (std::size_t i = 0; i < e.size(); ++i) {
    images += e.real[i] ? 0 : 1;
    if (!e.real[i]) continue;
    if (e.bound[i]) {
      // Summed from the active side in another order: equal up to the
      // summation's rounding, at most (n − 1) ulp of Σ|terms| for n terms
      // (n < 100 here, so 1e-14 of the scale; a single missing or unmirrored
      // term would be of the order of the scale itself).
      const BoundSide expected = bound_side(system, static_cast<std::size_t>(e.source[i]));
      if (expected.pairs == 0) continue;
      const std::size_t b = static_cast<std::size_t>(e.source[i]);
      const double f[3] = {p.fx[b], p.fy[b], p.fz[b]};
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(f[k] - expected.f[k]), 1e-14 * expected.scale[k]) << "entry " << i;
      EXPECT_LE(std::abs(e.energy_rate[i] - expected.energy_rate), 1e-14 * expected.energy_scale) << "entry " << i;
      ++bound_checked;
      bound_images += expected.image_pairs > 0 ? 1 : 0;
      continue;
    }
    if (lists.begin(i) == lists.end(i)) continue;
    remainders[(lists.end(i) - lists.begin(i)) % kLanes] = true;
    const PairByPair expected = pair_by_pair(e, lists, system.controls(), i);
    const std::size_t a = static_cast<std::size_t>(e.source[i]);
    EXPECT_EQ(p.fx[a], expected.f[0]) << "entry " << i;
    EXPECT_EQ(p.fy[a], expected.f[1]) << "entry " << i;
    EXPECT_EQ(p.fz[a], expected.f[2]) << "entry " << i;
    EXPECT_EQ(e.energy_rate[i], expected.energy_rate) << "entry " << i;
    ++checked;
    inside += expected.inside;
    beyond += expected.beyond;
    approaching += expected.approaching;
  }
  // The comparison covers what the batches mask and pad.
  EXPECT_GT(bound_checked, 50);
  EXPECT_GT(bound_images, 10) << "bound particles with pairs across a mirror plane";
  EXPECT_GT(images, 100);
  EXPECT_GT(beyond, 100) << "partners beyond the support are masked out";
  EXPECT_GT(approaching, inside / 4);
  EXPECT_LT(approaching, 3 * inside / 4);
  for (int r = 0; r < kLanes; ++r) EXPECT_TRUE(remainders[r]) << "a list of length " << r << " mod kLanes";
  EXPECT_GT(checked, 300);
}

}  // namespace
}  // namespace crater
