// Body.rigid (issue 10 item 3): the projectile as one rigid body driven by
// the contact forces. Its momentum changes by exactly the contact impulse,
// its nodes keep their distances, and its elements do no work, and it goes
// as deep as a stiff elastic projectile, its limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "api/simulation.hpp"
#include "io/result_summary.hpp"
#include "state/history.hpp"
#include "verification/model_runner.hpp"

namespace crater {
namespace {

constexpr double kVelocity = 800.0;

// 5 cm cube, 1.5 mm elements, no erosion: the coarse shot of the
// penetration tests.
std::string shot(const std::string& projectile) {
  return R"({"penetration": {"impactVelocity": 800, "erosion": "EROSION_OFF", "projectile": )" + projectile +
         R"(, "target": {"box": {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}},
            "numerics": {"elementSize": 0.0015, "endTime": 2e-5}})";
}

struct Shot {
  double depth = 0.0, velocity = 0.0, impulse = 0.0, worst_energy = 0.0, internal_projectile = 0.0;
  double element_cycles = 0.0, longest_stretch = 0.0, projectile_internal = 0.0;
  long cycles = 0;
  std::size_t elements = 0, target_elements = 0;
};

Shot run(const std::string& projectile) {
  Simulation simulation(parse_spec_json(shot(projectile)), 1);
  const FieldSnapshot before = simulation.snapshot();
  const auto path = testing::unique_result_path("crater-rigid-projectile");  // each test its own file: ctest runs them at once
  const RunResult result = simulation.run(path);
  EXPECT_EQ(result.status, RunStatus::completed) << result.message;
  const SummaryFigures summary = read_result_summary(path.string());
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
  Shot s;
  s.element_cycles = summary.numbers.at("element_cycles");
  const HistoryRow& last = simulation.history().back();
  s.depth = 0.0;
  for (const HistoryRow& row : simulation.history()) {
    s.depth = std::max(s.depth, row[history_index("penetration_depth")]);
    s.worst_energy = std::max(s.worst_energy, std::abs(row[history_index("energy_error")]));
  }
  s.velocity = last[history_index("projectile_velocity")];
  for (const char* source : {"impulse_nose_contact", "impulse_shank_contact", "impulse_friction", "impulse_particle_contact"})
    s.impulse += last[history_index(source)];
  s.cycles = simulation.cycle();
  s.elements = simulation.element_count();
  // How far any two projectile nodes moved apart or together: every node of
  // the projectile's elements (part 0) against the first of them.
  const FieldSnapshot after = simulation.snapshot();
  std::vector<int> nodes;
  for (std::size_t e = 0; e < after.part.size(); ++e) {
    if (after.part[e] != 0) {
      ++s.target_elements;
      continue;
    }
    nodes.insert(nodes.end(), &after.elements[8 * e], &after.elements[8 * e] + 8);
    s.projectile_internal = std::max(s.projectile_internal, std::abs(after.effective_stress[e]));
  }
  auto distance = [](const FieldSnapshot& f, int a, int b) {
    return std::hypot(f.nodes[3 * a] - f.nodes[3 * b], f.nodes[3 * a + 1] - f.nodes[3 * b + 1],
                      f.nodes[3 * a + 2] - f.nodes[3 * b + 2]);
  };
  for (int n : nodes) {
    const double d0 = distance(before, nodes.front(), n);
    if (d0 > 0.0) s.longest_stretch = std::max(s.longest_stretch, std::abs(distance(after, nodes.front(), n) - d0) / d0);
  }
  return s;
}

TEST(RigidProjectile, MomentumToRoundOffNodesRigidAndNoElementWork) {
  const Shot rigid = run(R"({"rigid": true})");
  std::printf("rigid: depth %.3f mm, %ld cycles, energy error %.4f, stretch %.1e, element cycles %.0f of %zu elements\n",
              1e3 * rigid.depth, rigid.cycles, rigid.worst_energy, rigid.longest_stretch, rigid.element_cycles,
              rigid.elements);
  const double mass = M_PI * 0.25 * 5.385e-3 * 5.385e-3 * 6.16e-3 * 7850.0;  // kg, the FSP's mesh (BodyMass)
  EXPECT_NEAR(rigid.impulse, mass * (kVelocity - rigid.velocity), 1e-9 * mass * kVelocity);
  // Rigid: node distances kept (the small-rotation update is exact for a
  // translation, which is all the quarter model allows).
  EXPECT_LT(rigid.longest_stretch, 1e-12);
  EXPECT_LT(rigid.worst_energy, 0.03);
  // The element pass updated the target's elements only, every cycle.
  EXPECT_EQ(rigid.element_cycles, static_cast<double>(rigid.cycles) * static_cast<double>(rigid.target_elements));
  EXPECT_EQ(rigid.projectile_internal, 0.0);  // no stress in any of its elements
}

// A rigid body is the limit of an ever stiffer deformable one. At ten
// times steel's modulus the elastic projectile's own compression (about
// 0.01 of the depth at steel's, a README figure) is a tenth of that, so
// the two depths must agree within 2%. The contact springs on both are
// taken at the step the projectile's elements allow; at the target's
// (the rigid body has none of its own) the spring was 60 times softer and
// the rigid projectile sank tens of percent deeper.
TEST(RigidProjectile, GoesAsDeepAsAStiffElasticProjectile) {
  const std::string stiff = R"("material": {"density": 7850, "elastic": {"youngsModulus": 2e12, "poissonRatio": 0.3}})";
  const Shot rigid = run(R"({"rigid": true, )" + stiff + "}");
  const Shot elastic = run("{" + stiff + "}");
  std::printf("depth at 20 us: rigid %.4f mm, elastic %.4f mm (%+.2f%%)\n", 1e3 * rigid.depth, 1e3 * elastic.depth,
              100.0 * (rigid.depth / elastic.depth - 1.0));
  EXPECT_NEAR(rigid.depth / elastic.depth, 1.0, 0.02);
  EXPECT_LT(rigid.worst_energy, 0.03);
}

TEST(RigidProjectile, OnlyTheProjectileMayBeRigid) {
  for (const auto& [json, field] : {std::pair<std::string, std::string>{R"({"penetration": {"target": {"rigid": true}}})",
                                                                         "penetration.target.rigid"},
                                    {R"({"rigidWall": {"body": {"rigid": true}}})", "rigid_wall.body.rigid"}}) {
    try {
      Simulation simulation(parse_spec_json(json));
      ADD_FAILURE() << json << " was accepted";
    } catch (const SpecError& error) {
      EXPECT_EQ(error.field(), field) << error.what();
    }
  }
}

}  // namespace
}  // namespace crater
