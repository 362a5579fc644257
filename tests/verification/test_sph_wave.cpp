// An elastic compression wave in a column of SPH particles travels at the
// dilatational speed c = sqrt((K + 4G/3)/ρ) and carries σ = ρ c V
// (DESIGN §8: 1-D elastic wave speed and stress).
//
// The column is laterally confined so the problem is exactly uniaxial
// strain: a quarter cross-section of 2×2 particles (spacing Δ = 1 mm,
// h = 1.2 Δ) between the symmetry planes x = 0, y = 0 (mirror images of
// the system) and the planes x = W, y = W (W = 2Δ), where the test writes
// mirror images as bound particles every cycle, exactly as the FEM
// coupling writes bound particles. 200 layers along z; the upper half moves
// at −V, the lower at +V: two compression fronts run from the middle.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "materials/elastic.hpp"
#include "sph/sph_system.hpp"

namespace crater {
namespace {

struct Image {
  int particle, source;
  bool flip_x, flip_y;  // reflected across x = W, y = W
};

constexpr double kSpacing = 1e-3, kWidth = 2e-3, kVelocity = 1.0;
constexpr int kSide = 2, kLayers = 200;

void write_images(ParticleArrays& p, const std::vector<Image>& images) {
  for (const Image& im : images) {
    const std::size_t b = static_cast<std::size_t>(im.particle), s = static_cast<std::size_t>(im.source);
    const double sx = im.flip_x ? -1.0 : 1.0, sy = im.flip_y ? -1.0 : 1.0;
    p.x[b] = im.flip_x ? 2.0 * kWidth - p.x[s] : p.x[s];
    p.y[b] = im.flip_y ? 2.0 * kWidth - p.y[s] : p.y[s];
    p.z[b] = p.z[s];
    p.vx[b] = sx * p.vx[s];
    p.vy[b] = sy * p.vy[s];
    p.vz[b] = p.vz[s];
    p.density[b] = p.density[s];
    p.mass[b] = p.mass[s];
    p.h[b] = p.h[s];
    p.sound_speed[b] = p.sound_speed[s];
    for (int c = 0; c < 3; ++c) p.stress[c][b] = p.stress[c][s];
    p.stress[3][b] = sx * sy * p.stress[3][s];
    p.stress[4][b] = sy * p.stress[4][s];
    p.stress[5][b] = sx * p.stress[5][s];
  }
}

// Distance from the middle of the column to where the layer-mean |σzz|
// falls through half the plateau value, for the upper and the lower front.
double front_distance(const ParticleArrays& p, double half_level, bool upper) {
  std::vector<double> mean(kLayers, 0.0);
  for (int k = 0; k < kLayers; ++k)
    for (int q = 0; q < kSide * kSide; ++q) mean[k] -= p.stress[2][k * kSide * kSide + q] / 4.0;
  const int middle = kLayers / 2;
  if (upper) {
    for (int k = kLayers - 1; k > middle; --k)
      if (mean[k - 1] >= half_level && mean[k] < half_level) {
        const double f = (mean[k - 1] - half_level) / (mean[k - 1] - mean[k]);
        return (k - 1 + f + 0.5) * kSpacing - middle * kSpacing;
      }
  } else {
    for (int k = 0; k < middle - 1; ++k)
      if (mean[k + 1] >= half_level && mean[k] < half_level) {
        const double f = (mean[k + 1] - half_level) / (mean[k + 1] - mean[k]);
        return middle * kSpacing - (k + 1 - f + 0.5) * kSpacing;
      }
  }
  return std::nan("");
}

// One thread: ~260 cycles of small parallel regions cost 10× more than the
// work when the CI cores are shared; the thread-count independence of
// these kernels is SphForces.OneAndTwoThreadsGiveBitwiseIdenticalResults.
struct SingleThread {
  int saved = omp_get_max_threads();
  SingleThread() { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(saved); }
};

TEST(SphWave, ElasticCompressionFrontTravelsAtTheDilatationalSpeed) {
  const SingleThread single_thread;
  const ElasticMaterial steel{7850.0, 2.0e11, 0.3};
  const double c = steel.initial_sound_speed();  // dilatational: uniaxial strain
  const int reals = kLayers * kSide * kSide;
  const int images_per_layer = 3 * kSide * kSide;
  SphControls controls;
  controls.symmetry = SymmetryPlanes{true, true};
  SphSystem system(static_cast<std::size_t>(reals + kLayers * images_per_layer), controls);
  ParticleArrays& p = system.particles();
  std::vector<Image> images;
  for (int k = 0; k < kLayers; ++k)
    for (int i = 0; i < kSide; ++i)
      for (int j = 0; j < kSide; ++j) {
        const std::size_t n = static_cast<std::size_t>((k * kSide + i) * kSide + j);
        p.x[n] = (i + 0.5) * kSpacing;
        p.y[n] = (j + 0.5) * kSpacing;
        p.z[n] = (k + 0.5) * kSpacing;
        p.vz[n] = k < kLayers / 2 ? kVelocity : -kVelocity;
        p.density[n] = steel.density;
        p.mass[n] = steel.density * kSpacing * kSpacing * kSpacing;
        p.h[n] = p.h0[n] = 1.2 * kSpacing;
        p.sound_speed[n] = c;
        system.activate(n);
        int next = reals + static_cast<int>(images.size());
        for (const auto& [fx, fy] : {std::pair{true, false}, {false, true}, {true, true}}) {
          images.push_back({next, static_cast<int>(n), fx, fy});
          p.state[static_cast<std::size_t>(next)] = ParticleState::bound;
          ++next;
        }
      }
  write_images(p, images);
  SphStateResult state = system.update_state(0.0, Material{steel});
  ASSERT_TRUE(state.ok());

  // Leapfrog with the particle stable step, as the solver cycle runs it.
  const double plateau = steel.density * c * kVelocity;  // Pa, σ = ρ c V
  const double t1 = 4e-6, t2 = 14e-6;  // fronts 23 mm and 82 mm from the middle (ends at 100 mm)
  double time = 0.0, dt = state.stable_dt, previous_dt = dt;
  double upper1 = 0.0, lower1 = 0.0, upper2 = 0.0, lower2 = 0.0, plateau_measured = 0.0;
  bool first_done = false;
  while (time < t2) {
    system.add_pair_forces();
    ASSERT_EQ(system.integrate_active(0.5 * (previous_dt + dt), dt), -1);
    time += dt;
    write_images(p, images);
    state = system.update_state(dt, Material{steel});
    ASSERT_TRUE(state.ok()) << state.message;
    previous_dt = dt;
    dt = std::min(state.stable_dt, 1.2 * dt);
    if (!first_done && time >= t1) {
      upper1 = front_distance(p, 0.5 * plateau, true) - c * (time - t1);
      lower1 = front_distance(p, 0.5 * plateau, false) - c * (time - t1);
      first_done = true;
    }
  }
  upper2 = front_distance(p, 0.5 * plateau, true) - c * (time - t2);
  lower2 = front_distance(p, 0.5 * plateau, false) - c * (time - t2);
  // Plateau: mean −σzz of the 20 layers around the middle (at rest,
  // behind both fronts).
  for (int k = kLayers / 2 - 10; k < kLayers / 2 + 10; ++k)
    for (int q = 0; q < 4; ++q) plateau_measured -= p.stress[2][k * 4 + q] / 80.0;

  const double speed_upper = (upper2 - upper1) / (t2 - t1);
  const double speed_lower = (lower2 - lower1) / (t2 - t1);
  // 5%: the wave speed of SPH on a regular lattice at h = 1.2 Δ differs
  // from c by the kernel's lattice consistency error (the 1.8% of
  // SphKernel.LatticeSumsAreConsistentInTheInterior) plus the front's
  // smearing by the artificial viscosity, which shifts both measurements
  // alike and so cancels in the difference.
  EXPECT_NEAR(speed_upper, c, 0.05 * c) << "upper front";
  EXPECT_NEAR(speed_lower, c, 0.05 * c) << "lower front";
  // The stress behind the front: momentum balance across a front moving at
  // U gives σ = ρ U V, and U is within the lattice's 1.85% of c; 2%.
  EXPECT_NEAR(plateau_measured, plateau, 0.02 * plateau);
  RecordProperty("speed_upper", std::to_string(speed_upper));
  RecordProperty("speed_lower", std::to_string(speed_lower));
  std::printf("measured front speeds %.1f and %.1f m/s vs c = %.1f m/s (%+.2f%%); plateau %+.2f%% of rho c V\n",
              speed_upper, speed_lower, c, 100.0 * (0.5 * (speed_upper + speed_lower) / c - 1.0),
              100.0 * (plateau_measured / plateau - 1.0));
}

}  // namespace
}  // namespace crater
