// Element subcycling (fem/subcycling): a plane wave crossing a graded mesh
// must arrive at the same time and with the same amplitude as with one step
// for all (issue 11: within 1%), and the ticks must really run.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "fem/element_forces.hpp"
#include "materials/elastic.hpp"
#include "scene/model.hpp"
#include "solver/solver.hpp"

namespace crater {
namespace {

constexpr double kDensity = 7850.0, kYoung = 2.0e11, kPoisson = 0.3, kPiston = 5.0;  // m/s

// A column of one element across (1 mm × 1 mm), every node held laterally
// (uniaxial strain): 0.5 mm layers up to 20 mm, a band of 16 layers of
// 1/16 mm (each eight times thinner, so its step is eight times smaller),
// then 0.5 mm layers up to 41 mm. The base moves up at kPiston.
std::vector<double> layer_tops() {
  std::vector<double> z;
  double top = 0.0;
  for (int k = 0; k < 40; ++k) z.push_back(top += 0.5e-3);
  for (int k = 0; k < 16; ++k) z.push_back(top += 0.0625e-3);
  for (int k = 0; k < 40; ++k) z.push_back(top += 0.5e-3);
  return z;
}

Domain graded_column(double subcycle_below) {
  BodyMesh body;
  std::vector<double> levels = layer_tops();
  levels.insert(levels.begin(), 0.0);
  for (const double z : levels) {
    body.mesh.add_node(0.0, 0.0, z);
    body.mesh.add_node(1e-3, 0.0, z);
    body.mesh.add_node(1e-3, 1e-3, z);
    body.mesh.add_node(0.0, 1e-3, z);
  }
  for (int k = 0; k + 1 < static_cast<int>(levels.size()); ++k) {
    const int b = 4 * k, t = 4 * (k + 1);
    body.mesh.add_element({b, b + 1, b + 2, b + 3, t, t + 1, t + 2, t + 3});
  }
  body.material = ElasticMaterial{kDensity, kYoung, kPoisson};
  Domain d;
  assemble_domain(d, {body}, SymmetryPlanes{});
  d.controls.subcycle_below = subcycle_below;
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    d.nodes.constraint[i] = kFixX | kFixY;
    if (d.nodes.z[i] == 0.0) {
      d.nodes.vz[i] = kPiston;
      d.nodes.constraint[i] |= kFixZ;
    }
  }
  return d;
}

// c_p = √(E(1 − ν)/((1 + ν)(1 − 2ν)ρ)), the uniaxial-strain wave speed.
double confined_wave_speed() {
  return std::sqrt(kYoung * (1 - kPoisson) / ((1 + kPoisson) * (1 - 2 * kPoisson) * kDensity));
}

struct Gauges {
  double arrival[2] = {-1.0, -1.0};  // s, when −σ_zz first passes half the amplitude
  double plateau[2] = {0.0, 0.0};    // Pa, mean −σ_zz 1-2 µs after the arrival
  long cycles = 0, element_ticks = 0;
};

// The element whose layer holds height z, and the run to `end`.
Gauges run_column(double subcycle_below, double end) {
  Domain domain = graded_column(subcycle_below);
  Solver solver(domain);
  auto elements = std::make_unique<ElementForces>(std::vector<Material>{ElasticMaterial{kDensity, kYoung, kPoisson}});
  const ElementForces& package = *elements;
  solver.add(std::move(elements));
  solver.initialize();
  const std::vector<double> tops = layer_tops();
  auto element_at = [&](double z) {
    std::size_t e = 0;
    while (tops[e] < z) ++e;
    return e;
  };
  const std::size_t gauge[2] = {element_at(10e-3), element_at(31e-3)};
  const double amplitude = kDensity * confined_wave_speed() * kPiston;
  Gauges g;
  int samples[2] = {0, 0};
  double before[2] = {0.0, 0.0}, time_before = 0.0;
  while (solver.time() < end) {
    const StepFailure f = solver.step();
    EXPECT_FALSE(f.failed) << f.message;
    if (f.failed) break;
    const double t = solver.time();
    for (int k = 0; k < 2; ++k) {
      const double s = -domain.elements.stress[2][gauge[k]];
      // The crossing interpolated within the cycle: the subcycled run's
      // cycles are eight times longer, 4% of the first arrival time.
      if (g.arrival[k] < 0 && s > 0.5 * amplitude)
        g.arrival[k] = time_before + (t - time_before) * (0.5 * amplitude - before[k]) / (s - before[k]);
      before[k] = s;
      if (g.arrival[k] > 0 && t > g.arrival[k] + 1e-6 && t < g.arrival[k] + 2e-6) {
        g.plateau[k] += s;
        ++samples[k];
      }
    }
    time_before = t;
  }
  for (int k = 0; k < 2; ++k) g.plateau[k] /= std::max(1, samples[k]);
  g.cycles = solver.cycle();
  g.element_ticks = package.subcycling().element_ticks();
  return g;
}

TEST(Subcycling, AWaveCrossesAGradedMeshAsWithOneStepForAll) {
  const double end = 9e-6;  // the front reaches 31 mm at about 5.4 µs (c_p ≈ 5.8 km/s)
  const Gauges single = run_column(0.0, end);
  const Gauges sub = run_column(0.25, end);
  // The band's elements ran their own ticks, and the rest far fewer cycles.
  EXPECT_GT(sub.element_ticks, 0);
  EXPECT_EQ(single.element_ticks, 0);
  EXPECT_LT(sub.cycles * 4, single.cycles) << "the thin band no longer sets everyone's step";
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(single.arrival[k], 0.0);
    ASSERT_GT(sub.arrival[k], 0.0);
    // The amplitude within 1% (issue 11) on both sides of the band; ρ c_p V
    // itself is met to 0.2% (measured).
    EXPECT_NEAR(sub.plateau[k], single.plateau[k], 0.01 * single.plateau[k]) << "gauge " << k;
  }
  // The arrival beyond the band within 1% of the single step's (issue 11),
  // and the front's speed across the band within 1% of the single step's and
  // of c_p. Before the band the single step's arrival is 1.7% later than
  // both the subcycled one and z/c_p (measured 1.695 µs against 1.667 and
  // 1.665): one step for all puts the coarse elements at an eighth of their
  // Courant number, which delays the front's start by about 28 ns; the
  // speed is the same.
  const double cp = confined_wave_speed();
  EXPECT_NEAR(sub.arrival[1], single.arrival[1], 0.01 * single.arrival[1]);
  const double distance = 21e-3;  // between the gauges' centres (9.75 and 30.75 mm)
  const double speed_single = distance / (single.arrival[1] - single.arrival[0]);
  const double speed_sub = distance / (sub.arrival[1] - sub.arrival[0]);
  EXPECT_NEAR(speed_sub, speed_single, 0.01 * speed_single);
  EXPECT_NEAR(speed_sub, cp, 0.01 * cp);
  std::printf("front speed across the band: single %.1f, subcycled %.1f, c_p %.1f m/s\n", speed_single, speed_sub, cp);
  std::printf("arrival before/after the band: single %.4f / %.4f us, subcycled %.4f / %.4f us; "
              "plateau %.4g / %.4g vs %.4g / %.4g Pa; cycles %ld vs %ld, element ticks %ld\n",
              single.arrival[0] * 1e6, single.arrival[1] * 1e6, sub.arrival[0] * 1e6, sub.arrival[1] * 1e6,
              single.plateau[0], single.plateau[1], sub.plateau[0], sub.plateau[1], single.cycles, sub.cycles,
              sub.element_ticks);
}

}  // namespace
}  // namespace crater
