// A slab (DESIGN §4: a Box target of any size): the projectile goes through,
// the run ends with `perforation` once the whole projectile is clear of the
// back face, /summary residual_velocity is its speed then, the momentum the
// slab took is what the contact impulses say, and with erosion into SPH the
// back face scabs into particles beyond it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "api/simulation.hpp"
#include "io/result_summary.hpp"
#include "state/history.hpp"

namespace crater {
namespace {

constexpr double kThickness = 0.008;  // m: 8 mm of Table 1 concrete
constexpr double kVelocity = 800.0;   // m/s: Forrestal's depth for this shot into a thick target is ~16 mm

std::string slab_shot(const char* erosion) {
  return R"({"penetration": {"impactVelocity": 800, "erosion": ")" + std::string(erosion) +
         R"(", "target": {"box": {"sizeX": 0.04, "sizeY": 0.04, "sizeZ": 0.008}}},
            "numerics": {"elementSize": 0.0015, "endTime": 1e-4}})";
}

struct Through {
  std::string end_reason;
  double residual = 0.0, last_velocity = 0.0, impulse_sum = 0.0, momentum_lost = 0.0, worst_energy = 0.0;
  int particles_beyond_back_face = 0;
  double time = 0.0;
};

Through shoot(const char* erosion) {
  Simulation simulation(parse_spec_json(slab_shot(erosion)), 1);
  while (simulation.step()) {
  }
  Through t;
  t.end_reason = simulation.result().end_reason;
  t.time = simulation.time();
  const auto& rows = simulation.history();
  const HistoryRow& last = rows.back();
  t.last_velocity = last[history_index("projectile_velocity")];
  for (const HistoryRow& row : rows)
    t.worst_energy = std::max(t.worst_energy, std::abs(row[history_index("energy_error")]));
  // The projectile's momentum loss, whole model, against the axial impulse
  // the contacts booked on it (the resistance budget's sources).
  const double mass = M_PI * 0.25 * 5.385e-3 * 5.385e-3 * 6.16e-3 * 7850.0;  // kg: the default FSP's mesh (BodyMass)
  t.momentum_lost = mass * (kVelocity - t.last_velocity);
  for (const char* source : {"impulse_nose_contact", "impulse_shank_contact", "impulse_friction", "impulse_particle_contact"})
    t.impulse_sum += last[history_index(source)];
  const FieldSnapshot fields = simulation.snapshot();
  for (std::size_t p = 0; p < fields.particles.active.size(); ++p)
    if (fields.particles.active[p] && fields.particles.positions[3 * p + 2] < -kThickness) ++t.particles_beyond_back_face;
  return t;
}

TEST(Perforation, ThroughASlabWithTheResidualVelocityAndScabbingParticles) {
  for (const char* erosion : {"EROSION_OFF", "EROSION_DELETE", "EROSION_TO_SPH"}) {
    const Through t = shoot(erosion);
    std::printf("%-15s %s at %.1f us, residual %.1f m/s, %d particles beyond the back face, energy error %.4f, "
                "impulse/momentum - 1 = %.2e\n",
                erosion, t.end_reason.c_str(), 1e6 * t.time, t.last_velocity, t.particles_beyond_back_face,
                t.worst_energy, t.impulse_sum / t.momentum_lost - 1.0);
    EXPECT_EQ(t.end_reason, "perforation") << erosion;
    // Slowed, not stopped: 8 mm is half of what this shot needs in a thick target.
    EXPECT_GT(t.last_velocity, 0.2 * kVelocity) << erosion;
    EXPECT_LT(t.last_velocity, kVelocity) << erosion;
    // Momentum: what the projectile lost is what the contacts pushed (1e-6,
    // round-off over a few thousand cycles and the mesh mass's 1e-9).
    EXPECT_NEAR(t.impulse_sum, t.momentum_lost, 1e-6 * t.momentum_lost) << erosion;
    EXPECT_LT(t.worst_energy, 0.03) << erosion;
    if (std::string(erosion) == "EROSION_TO_SPH") EXPECT_GT(t.particles_beyond_back_face, 0);
    else EXPECT_EQ(t.particles_beyond_back_face, 0);
  }
}

TEST(Perforation, ResidualVelocityInTheSummaryIsTheLastSpeed) {
  Simulation simulation(parse_spec_json(slab_shot("EROSION_OFF")), 1);
  const auto path = std::filesystem::temp_directory_path() / "crater-perforation-summary.h5";
  const RunResult result = simulation.run(path);
  ASSERT_EQ(result.status, RunStatus::completed) << result.message;
  EXPECT_EQ(result.end_reason, "perforation");
  const double last = simulation.history().back()[history_index("projectile_velocity")];
  EXPECT_GT(last, 0.0);
  const SummaryFigures summary = read_result_summary(path.string());
  EXPECT_EQ(summary.texts.at("end_reason"), "perforation");
  EXPECT_DOUBLE_EQ(summary.numbers.at("residual_velocity"), last);
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
}

}  // namespace
}  // namespace crater
