// HOURGLASS_PHYSICAL against beam theory: a cantilever one element deep has
// no bending stiffness at one-point integration except through its
// hourglass control, so its first bending frequency measures that control
// directly. With the physical form at QH = 1 it must be Euler–Bernoulli's;
// the FB forms give a coefficient-made answer (checked here to be far off,
// so the comparison can fail).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fem/element_forces.hpp"
#include "fem/hex_geometry.hpp"
#include "scene/model.hpp"
#include "solver/solver.hpp"

namespace crater {
namespace {

constexpr double kLength = 0.1, kDepth = 0.01, kYoung = 2.0e11, kPoisson = 0.3, kDensity = 7850.0;

// ω₁ = 1.8751² √(EI / (ρ A L⁴)) with I = d⁴/12, A = d².
double euler_bernoulli_period() {
  const double omega = 1.8751 * 1.8751 * std::sqrt(kYoung * kDepth * kDepth / (12.0 * kDensity)) /
                       (kLength * kLength);
  return 2.0 * M_PI / omega;
}

// The period of the first-mode motion of a clamped 10 × 1 × 1 cube
// cantilever started in (nearly) that mode, from its first two downward
// zero crossings; 0 if it never swings back.
double cantilever_period(HourglassKind form, double coefficient) {
  BodyMesh body;
  body.mesh = make_box_mesh(uniform_axis(0, kLength, 10), uniform_axis(0, kDepth, 1), uniform_axis(0, kDepth, 1));
  body.material = ElasticMaterial{kDensity, kYoung, kPoisson};
  Domain domain;
  std::vector<Material> materials = assemble_domain(domain, {body}, SymmetryPlanes{});
  domain.controls.hourglass = form;
  domain.controls.hourglass_coefficient = coefficient;
  // A beam one element deep has free corner nodes with an eighth of an
  // element's mass: at the default 0.9 its tip element goes unstable within
  // 40 cycles with every hourglass form (measured); 0.8 is stable with all.
  domain.controls.time_step_scale = 0.8;
  NodeArrays& n = domain.nodes;
  // The static tip-load deflection shape, close to the first mode; 1 mm/s
  // keeps the motion linear (tip amplitude ~ 0.2 µm).
  std::vector<double> shape(n.size()), z0(n.z);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double s = n.x[i] / kLength;
    if (n.x[i] == 0.0) n.constraint[i] = kFixX | kFixY | kFixZ;
    shape[i] = s * s * (3.0 - s) / 2.0;
    n.vz[i] = 1e-3 * shape[i];
  }
  // The deflection projected on that shape (mass-weighted): the first
  // mode's coordinate, free of the higher modes' ringing.
  auto modal = [&] {
    double sum = 0.0;
    for (std::size_t i = 0; i < n.size(); ++i) sum += n.mass[i] * shape[i] * (n.z[i] - z0[i]);
    return sum;
  };
  Solver solver(domain);
  solver.add(std::make_unique<ElementForces>(std::move(materials)));
  solver.initialize();
  const double expected = euler_bernoulli_period();
  double previous = 0.0, first = -1.0;
  while (solver.time() < 3.0 * expected) {
    const StepFailure failure = solver.step();
    if (failure.failed) {
      std::printf("step failed: %s\n", failure.message.c_str());
      return 0.0;
    }
    const double w = modal();
    if (previous > 0.0 && w <= 0.0) {
      const double crossing = solver.time() - solver.dt() * w / (w - previous);
      if (first < 0.0) {
        first = crossing;
      } else {
        return crossing - first;
      }
    }
    previous = w;
  }
  return 0.0;
}

TEST(PhysicalHourglass, CantileverOneElementDeepBendsAtTheEulerBernoulliFrequency) {
  const double expected = euler_bernoulli_period();
  const double physical = cantilever_period(HourglassKind::physical, 1.0);
  std::printf("cantilever period: Euler-Bernoulli %.4e s, physical form %.4e s\n", expected, physical);
  // 3%: shear flexibility (Timoshenko, (d/L)² ≈ 1% at L/d = 10) and ten
  // elements along the span (the constant-curvature field is exact per
  // element; the moment varies linearly along each) account for ~2%.
  EXPECT_NEAR(physical, expected, 0.03 * expected);
}

TEST(PhysicalHourglass, FlanaganBelytschkoStiffnessBendsAtACoefficientMadeFrequency) {
  // The FB stiffness form at its usual QH = 0.1 has ρc²-scaled, not
  // bending-calibrated, stiffness: the same cantilever is off by far more
  // than the tolerance above, which is what makes that comparison a test.
  const double expected = euler_bernoulli_period();
  const double fb = cantilever_period(HourglassKind::stiffness, 0.1);
  std::printf("cantilever period: FB stiffness QH 0.1 %.4e s\n", fb);
  EXPECT_GT(std::abs(fb - expected), 0.1 * expected);
}

TEST(PhysicalHourglass, UndampedHourglassRingingDoesNotDriftTheEnergyBalance) {
  // A free elastic cube started in a pure ξη hourglass mode rings in that
  // mode with nothing but the physical form to restore it (the mode has no
  // uniform strain; ~12 cycles a period here). Leapfrog's kinetic plus the
  // booked work oscillates within a period but must not drift: averaged
  // over 8 periods it must be the same early and late. Booking the updated
  // force alone (w = g) adds ½ k ΔQ² every step, ~(ω Δt)²/2 ≈ 10% of the
  // mode's energy a cycle, and fails this by orders of magnitude.
  const double side = 1e-2;
  BodyMesh body;
  body.mesh = make_box_mesh(uniform_axis(0, side, 1), uniform_axis(0, side, 1), uniform_axis(0, side, 1));
  body.material = ElasticMaterial{kDensity, kYoung, kPoisson};
  Domain domain;
  std::vector<Material> materials = assemble_domain(domain, {body}, SymmetryPlanes{});
  domain.controls.hourglass = HourglassKind::physical;
  domain.controls.hourglass_coefficient = 1.0;
  // A lone element (every node a free corner) needs Δt ≤ (2/√12) ℓ/c, the
  // Flanagan–Belytschko bound: 0.5 is inside it.
  domain.controls.time_step_scale = 0.5;
  // No bulk viscosity: its on-off in compression alternates the step, and
  // leapfrog with a varying step conserves no energy exactly.
  domain.controls.bulk_q1 = domain.controls.bulk_q2 = 0.0;
  NodeArrays& n = domain.nodes;
  for (int corner = 0; corner < 8; ++corner)
    n.vx[domain.elements.connectivity[corner]] = 1e-2 * kHourglassBase[0][corner];
  auto kinetic = [&] {
    double sum = 0.0;
    for (std::size_t i = 0; i < 8; ++i)
      sum += 0.5 * n.mass[i] * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i] + n.vz[i] * n.vz[i]);
    return sum;
  };
  const double initial = kinetic();
  Solver solver(domain);
  solver.add(std::make_unique<ElementForces>(std::move(materials)));
  solver.initialize();
  double early = 0.0, late = 0.0, smallest_kinetic = initial;
  const int window = 96;  // 8 periods
  for (int cycle = 0; cycle < 4 * window; ++cycle) {
    const StepFailure failure = solver.step();
    ASSERT_FALSE(failure.failed) << failure.message;
    const double balance = kinetic() + domain.elements.hourglass_energy[0] + domain.elements.internal_energy[0];
    if (cycle < window) early += balance / window;
    if (cycle >= 3 * window) late += balance / window;
    smallest_kinetic = std::min(smallest_kinetic, kinetic());
  }
  std::printf("hourglass ringing: mean balance early %.4f, late %.4f of the initial kinetic energy\n",
              early / initial, late / initial);
  EXPECT_LT(smallest_kinetic, 0.1 * initial);  // it did swing: the energy went into the mode and back
  // 1%: a window of whole periods averages the in-period oscillation to
  // well below that; a drift of even 1e-4 of the energy a cycle shows.
  EXPECT_NEAR(late, early, 0.01 * initial);
}

}  // namespace
}  // namespace crater
