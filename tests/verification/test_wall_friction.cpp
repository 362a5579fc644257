// Coulomb friction on the rigid wall (DESIGN §3.4) acts on the node's trial
// velocity, the step's other forces included, so sticking friction cannot
// join the viscous hourglass damping as a second explicit damper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contact/rigid_wall.hpp"
#include "verification/model_runner.hpp"

namespace crater {
namespace {

// The law itself: below the cone the force stops the trial velocity within
// the step, exactly; above it, it is μ·N against the sliding direction.
TEST(WallFriction, SticksExactlyBelowTheConeAndSlidesAtMuNAbove) {
  RigidWall wall;
  wall.enabled = true;
  wall.friction = 0.5;
  wall.stiffness_dt = 1e-7;
  const double mass = 2e-3, dt = 1e-7, z = -1e-6;
  const WallForce stick = rigid_wall_force(wall, z, 0.3, -0.4, mass, dt);
  EXPECT_NEAR(0.3 + dt * stick.fx / mass, 0.0, 1e-15);
  EXPECT_NEAR(-0.4 + dt * stick.fy / mass, 0.0, 1e-15);
  EXPECT_LT(std::hypot(stick.fx, stick.fy), wall.friction * stick.fz);
  const WallForce slide = rigid_wall_force(wall, z, 300.0, -400.0, mass, dt);
  EXPECT_NEAR(std::hypot(slide.fx, slide.fy), wall.friction * slide.fz, 1e-12 * slide.fz);
  EXPECT_NEAR(slide.fx / slide.fy, 300.0 / -400.0, 1e-12);
}

// Stress-sweep scene s12-002 (tests/stress/README.md): an elastic steel box
// at 318 m/s on the wall with friction 0.99, viscous hourglass QH 0.1 at
// TSSFAC 0.9. With friction on v_{n−1/2} it failed at cycle 16 with the
// balance 72% off, the hourglass energy 4–20 times the internal energy in the
// corner elements. The same scene without friction closes to 3.2%; friction
// only adds dissipation that the balance books as contact work, so 5% is the
// bound a sound run meets.
TEST(WallFriction, StickingFrictionWithViscousHourglassStaysStable) {
  testing::ModelRunner run(R"({"rigidWall": {"impactVelocity": 318.4, "friction": 0.987,
      "body": {"box": {"sizeX": 0.00626, "sizeY": 0.00626, "sizeZ": 0.01072},
               "material": {"density": 7850, "elastic": {"youngsModulus": 2e11, "poissonRatio": 0.3}}}},
    "numerics": {"elementSize": 0.001037, "endTime": 2e-5, "hourglassForm": "HOURGLASS_VISCOUS",
                 "hourglassCoefficient": 0.1, "timeStepScale": 0.9}})");
  double worst = 0.0, hourglass = 0.0, kinetic0 = run.value(run.sample(), "kinetic_energy");
  run.sample_every(2e-5, 5e-7, [&](const HistoryRow& row) {
    worst = std::max(worst, std::abs(run.value(row, "energy_error")));
    hourglass = run.value(row, "hourglass_energy");
    return false;
  });
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(hourglass, 0.05 * kinetic0);
}

}  // namespace
}  // namespace crater
