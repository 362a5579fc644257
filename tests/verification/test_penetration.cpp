// The penetration scene on a coarse mesh: mass bookkeeping of the erosion
// modes, the energy balance with eroded energy, quarter against full model,
// and robustness across the paper's velocity range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "verification/model_runner.hpp"

namespace crater {
namespace {

using testing::ModelRunner;

// A 5 cm cube and 1.5 mm elements: ~6k elements, a few seconds a run. Not
// converged (the default is far finer) but every mechanism is exercised.
std::string coarse_shot(double velocity, const char* erosion, bool full_model = false, double end_time = 6e-5) {
  return R"({"penetration": {"impactVelocity": )" + std::to_string(velocity) + R"(, "erosion": ")" + erosion +
         R"(", "target": {"box": {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}},)"
         R"( "numerics": {"elementSize": 0.0015, "endTime": )" + std::to_string(end_time) +
         R"(, "fullModel": )" + (full_model ? "true" : "false") + "}}";
}

double dead_element_mass(const Domain& d, const Body& body) {
  double mass = 0.0;
  for (std::size_t e = body.first_element; e < body.last_element; ++e)
    if (!d.elements.alive[e]) mass += d.elements.mass[e];
  return mass;
}

struct MassTrace {
  double initial = 0.0, worst_off_balance = 0.0, worst_energy = 0.0, eroded_mass = 0.0, lost = 0.0;
  long eroded = 0;
};

MassTrace trace_masses(const char* erosion) {
  ModelRunner run(coarse_shot(800.0, erosion));
  const Domain& d = run.model->domain;
  const Body& target = d.bodies[run.model->target_body];
  MassTrace t;
  t.initial = run.value(run.sample(), "target_mass");
  run.sample_every(6e-5, 1e-6, [&](const HistoryRow& row) {
    const double balance = run.value(row, "target_mass") + run.value(row, "lost_mass");
    t.worst_off_balance = std::max(t.worst_off_balance, std::abs(balance - t.initial) / t.initial);
    t.worst_energy = std::max(t.worst_energy, std::abs(run.value(row, "energy_error")));
    return false;
  });
  const HistoryRow end = run.sample();
  t.eroded_mass = d.symmetry.factor() * dead_element_mass(d, target);
  t.lost = run.value(end, "lost_mass");
  t.eroded = d.erosion.eroded_by_damage + d.erosion.eroded_by_distortion;
  return t;
}

TEST(PenetrationErosion, OffNeverLosesMass) {
  const MassTrace t = trace_masses("EROSION_OFF");
  EXPECT_EQ(t.eroded, 0);
  EXPECT_EQ(t.lost, 0.0);
  EXPECT_LT(t.worst_off_balance, 1e-12);  // nothing is ever removed: round-off of the sum only
  std::printf("EROSION_OFF 800 m/s: worst energy error %.3e\n", t.worst_energy);
  EXPECT_LT(t.worst_energy, 0.02);
}

TEST(PenetrationErosion, DeleteLosesExactlyTheErodedMass) {
  const MassTrace t = trace_masses("EROSION_DELETE");
  std::printf("EROSION_DELETE 800 m/s: %ld eroded, lost %.6e kg, eroded elements' mass %.6e kg, worst energy error %.3e\n",
              t.eroded, t.lost, t.eroded_mass, t.worst_energy);
  ASSERT_GT(t.eroded, 0);
  // Lost mass is the eroded elements' mass plus the round-off left on nodes
  // that leave the model: equal to 1e-12 relative.
  EXPECT_NEAR(t.lost, t.eroded_mass, 1e-12 * t.initial);
  EXPECT_LT(t.worst_off_balance, 1e-12);
  // The balance with eroded energy included: 2% on this coarse mesh, where
  // the penalty contact and crushed elements carry the largest errors.
  EXPECT_LT(t.worst_energy, 0.02);
}

using Collect = testing::CollectRows;

double final_depth(const std::string& spec, RunResult* result_out = nullptr, Collect* collect = nullptr) {
  Simulation simulation(parse_spec_json(spec));
  const auto path = testing::unique_result_path("crater-penetration");
  const RunResult result = simulation.run(path, collect);
  if (result_out) *result_out = result;
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
  return simulation.sample()[history_index("penetration_depth")];
}

TEST(PenetrationSymmetry, QuarterAndFullModelsAgree) {
  // Without erosion the full mesh is the quarter mesh mirrored and both
  // solve the same discrete problem; the contact's search order and the
  // floating-point sums differ, which crushed elements amplify. 1% of the
  // depth is well above that and well below any real asymmetry.
  const double quarter = final_depth(coarse_shot(500.0, "EROSION_OFF", false, 3e-5));
  const double full = final_depth(coarse_shot(500.0, "EROSION_OFF", true, 3e-5));
  std::printf("500 m/s, 30 us: quarter depth %.4f mm, full depth %.4f mm\n", quarter * 1e3, full * 1e3);
  ASSERT_GT(quarter, 1e-3);
  EXPECT_NEAR(quarter, full, 0.01 * full);
}

TEST(PenetrationCrushedLayer, NoErosionAt1000KeepsTheNoseAndItsEnergyBalance) {
  // The paper's cube at h = 1 mm, EROSION_OFF, 1000 m/s: the layer under the
  // nose crushes thinner than the penalty's penetration and folds. Before
  // the continuing contact and the hourglass cap, the nose slipped through
  // at 11 mm (then flew on at a constant 386 m/s) and, once held, a folded
  // element blew the energy balance to 57% at 21 us. 24 us covers both.
  Collect rows;
  RunResult result;
  final_depth(R"({"penetration": {"impactVelocity": 1000, "erosion": "EROSION_OFF"},)"
              R"( "numerics": {"elementSize": 0.001, "endTime": 2.4e-5}})",
              &result, &rows);
  ASSERT_EQ(result.status, RunStatus::completed) << result.message;
  double worst_energy = 0.0;
  for (const HistoryRow& row : rows.rows)
    worst_energy = std::max(worst_energy, std::abs(row[history_index("energy_error")]));
  // Under 1% here when it works; 2% is the bound of every penetration test.
  EXPECT_LT(worst_energy, 0.02);
  auto velocity_at = [&](double t) {
    for (const HistoryRow& row : rows.rows)
      if (row[history_index("time")] >= t - 1e-9) return row[history_index("projectile_velocity")];
    return rows.rows.back()[history_index("projectile_velocity")];
  };
  // A nose still pushing concrete feels at least its quasi-static
  // resistance, Forrestal's pi a^2 S fc (S = 82.6 fc^-0.544 = 10.65 for
  // 43.1 MPa): 10.5 kN on the 1.102 g FSP, 76 m/s off its speed from 16 to
  // 24 us. Half of that separates holding (~190 m/s lost) from slipping
  // through (~20 m/s lost, friction on the sides only).
  const double radius = 5.385e-3 / 2.0, fc = 43.1e6, mass = 1.102e-3;
  const double resistance = M_PI * radius * radius * 82.6 * std::pow(fc / 1e6, -0.544) * fc;
  const double loss = velocity_at(16e-6) - velocity_at(24e-6);
  std::printf("EROSION_OFF 1000 m/s, h = 1 mm: %.1f m/s lost from 16 to 24 us, worst energy error %.2e\n", loss,
              worst_energy);
  EXPECT_GT(loss, 0.5 * resistance / mass * 8e-6);
}

class PenetrationRange : public ::testing::TestWithParam<std::tuple<int, std::string>> {};

TEST_P(PenetrationRange, CompletesWithoutFailure) {
  const double velocity = std::get<0>(GetParam());
  const char* erosion = std::get<1>(GetParam()).c_str();
  RunResult result;
  Collect rows;
  const double depth = final_depth(coarse_shot(velocity, erosion), &result, &rows);
  double worst_energy = 0.0, worst_mass = 0.0;
  const double initial = rows.rows.front()[history_index("target_mass")];
  for (const HistoryRow& row : rows.rows) {
    worst_energy = std::max(worst_energy, std::abs(row[history_index("energy_error")]));
    const double kept = row[history_index("target_mass")] + row[history_index("sph_mass")] + row[history_index("lost_mass")];
    worst_mass = std::max(worst_mass, std::abs(kept - initial) / initial);
  }
  const double particles = rows.rows.back()[history_index("active_particles")];
  std::printf("%.0f m/s %s: %s (%s), depth %.2f mm, %.0f particles, worst energy error %.2e, mass %.1e\n", velocity,
              erosion, std::string(to_string(result.status)).c_str(), result.end_reason.c_str(), depth * 1e3, particles,
              worst_energy, worst_mass);
  EXPECT_EQ(result.status, RunStatus::completed) << result.message;
  EXPECT_GT(depth, 0.0);
  // Target mass in elements + particles + removed stays the initial mass:
  // a sum of ~1e4 terms, round-off ~1e-13 relative.
  EXPECT_LT(worst_mass, 1e-12);
  // The same 2% balance bound as above, now with conversion energy too.
  EXPECT_LT(worst_energy, 0.02);
  if (std::string(erosion) == "EROSION_TO_SPH") EXPECT_GT(particles, 0.0);
}

// Named by value (e.g. V800_EROSION_OFF) so that ctest's discovered names
// are stable from one process to the next.
INSTANTIATE_TEST_SUITE_P(Velocities, PenetrationRange,
                         ::testing::Combine(::testing::Values(300, 800, 1400),
                                            ::testing::Values(std::string("EROSION_OFF"), std::string("EROSION_DELETE"),
                                                              std::string("EROSION_TO_SPH"))),
                         [](const ::testing::TestParamInfo<PenetrationRange::ParamType>& info) {
                           return "V" + std::to_string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
                         });

}  // namespace
}  // namespace crater
