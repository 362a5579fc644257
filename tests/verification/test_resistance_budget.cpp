// The resistance budget of the history (impulse by source, target work by
// mechanism and zone) checked against conservation laws, not against itself:
//  - momentum: the projectile feels only contact forces (the element and
//    hourglass forces of one element sum to zero), so the four impulses
//    together must equal the change of its momentum, s·m·(v0 − v);
//  - energy: the deviatoric, volumetric and bulk-viscosity works are a split
//    of the stress power and q work, so over both zones they must add up to
//    the target's internal energy; the hourglass zones to its hourglass work;
//  - mechanics: the crushing under the nose does most of the deviatoric and
//    volumetric work near the nose, and the volumetric work is positive
//    (compaction, never expansion, dominates in a penetration).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "verification/model_runner.hpp"

namespace crater {
namespace {

using testing::ModelRunner;

// The coarse shot of test_penetration.cpp (1.5 mm elements, 5 cm cube):
// every source acts within 25 µs at 800 m/s (particles appear in TO_SPH).
std::string coarse_shot(const char* erosion, double end_time) {
  return std::string(R"({"penetration": {"impactVelocity": 800, "erosion": ")") + erosion +
         R"(", "target": {"box": {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}},)"
         R"( "numerics": {"elementSize": 0.0015, "endTime": )" + std::to_string(end_time) + "}}";
}

double projectile_mass(const Model& model) {
  const Body& body = model.domain.bodies[model.projectile_body];
  double mass = 0.0;
  for (std::size_t n = body.first_node; n < body.last_node; ++n) mass += model.domain.nodes.mass[n];
  return mass;
}

double sum_over_target(const Model& model, const std::vector<double>& per_element) {
  const Body& target = model.domain.bodies[model.target_body];
  double sum = 0.0;
  for (std::size_t e = target.first_element; e < target.last_element; ++e) sum += per_element[e];
  return sum;
}

// Returns the last row.
HistoryRow expect_momentum_balance(const char* erosion) {
  ModelRunner run(coarse_shot(erosion, 2.5e-5));
  const double s = run.model->domain.symmetry.factor(), mass = projectile_mass(*run.model);
  const double v0 = run.value(run.sample(), "projectile_velocity");
  run.run_until(2.5e-5);
  const HistoryRow row = run.sample();
  const double impulse = run.value(row, "impulse_nose_contact") + run.value(row, "impulse_shank_contact") +
                         run.value(row, "impulse_friction") + run.value(row, "impulse_particle_contact");
  const double momentum_change = s * mass * (v0 - run.value(row, "projectile_velocity"));
  // Round-off only: ~1e3 cycles of sums of O(1e3) terms; 1e-9 of the
  // impulse is far above that and far below any missed source (a single
  // pair's force over one cycle is ~1e-4 of it).
  EXPECT_NEAR(impulse, momentum_change, 1e-9 * std::abs(momentum_change)) << erosion;
  EXPECT_GT(momentum_change, 0.0);
  // The nose (directly or through the particles it crushed) carries the
  // shot at this depth; friction resists the motion.
  EXPECT_GT(run.value(row, "impulse_nose_contact") + run.value(row, "impulse_particle_contact"),
            0.5 * momentum_change);
  EXPECT_GE(run.value(row, "impulse_friction"), 0.0);
  return row;
}

TEST(ResistanceBudget, ImpulsesAddUpToTheProjectileMomentumChangeWithoutErosion) {
  expect_momentum_balance("EROSION_OFF");
}

TEST(ResistanceBudget, ImpulsesAddUpToTheProjectileMomentumChangeWithParticles) {
  const HistoryRow row = expect_momentum_balance("EROSION_TO_SPH");
  // The particle source must have acted for this case to test it.
  EXPECT_GT(row[history_index("impulse_particle_contact")], 0.0);
}

TEST(ResistanceBudget, TargetWorkAddsUpToTheInternalEnergyAndSitsUnderTheNose) {
  ModelRunner run(coarse_shot("EROSION_OFF", 2e-5));
  run.run_until(2e-5);
  const Model& m = *run.model;
  const double s = m.domain.symmetry.factor();
  const HistoryRow row = run.sample();
  auto zones = [&](const char* kind) {
    return run.value(row, std::string("work_") + kind + "_near") + run.value(row, std::string("work_") + kind + "_far");
  };
  const ElementArrays& el = m.domain.elements;
  // Round-off only: the split is summed per element in another order.
  const double tolerance = 1e-9;
  EXPECT_NEAR(zones("hourglass"), s * sum_over_target(m, el.hourglass_energy), tolerance * zones("hourglass"));
  const double split = zones("viscosity") + zones("deviatoric") + zones("volumetric");
  const double internal = s * sum_over_target(m, el.internal_energy);
  EXPECT_NEAR(split, internal, tolerance * internal);
  EXPECT_GT(zones("volumetric"), 0.0);
  EXPECT_GT(run.value(row, "work_deviatoric_near"), run.value(row, "work_deviatoric_far"));
  EXPECT_GT(run.value(row, "work_volumetric_near"), run.value(row, "work_volumetric_far"));
}

}  // namespace
}  // namespace crater
