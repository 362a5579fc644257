// The penetration shot on the selectively reduced element: its depth must
// not hang on the hourglass coefficient (issue 14's target), which the
// one-point element's does, and its energy must balance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "verification/model_runner.hpp"

namespace crater {
namespace {

using testing::ModelRunner;

struct ShotResult {
  double depth = 0.0, hourglass_share = 0.0, energy_error = 0.0, fallbacks = 0.0;
};

// 300 m/s without erosion into a 5 cm cube at 1.5 mm (a few thousand
// elements), 30 µs: the projectile is at rest by 25 µs on both elements.
ShotResult coarse_shot(const std::string& formulation, double coefficient) {
  ModelRunner run(R"({"penetration": {"impactVelocity": 300, "erosion": "EROSION_OFF",)"
                  R"( "target": {"box": {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}},)"
                  R"( "numerics": {"elementSize": 0.0015, "endTime": 3e-5, "elementFormulation": ")" +
                  formulation + R"(", "hourglassCoefficient": )" + std::to_string(coefficient) + "}}");
  const double kinetic0 = run.value(run.sample(), "kinetic_energy");
  run.run_until(3e-5);
  const HistoryRow row = run.sample();
  ShotResult r;
  r.depth = run.value(row, "penetration_depth");
  r.hourglass_share = run.value(row, "hourglass_energy") / kinetic0;
  r.energy_error = run.value(row, "energy_error");
  const auto& one_point = run.model->domain.elements.points.one_point;
  for (auto flag : one_point) r.fallbacks += flag;
  return r;
}

TEST(SelectiveReducedShot, DepthDoesNotHangOnTheHourglassCoefficient) {
  const ShotResult half = coarse_shot("ELEMENT_SELECTIVE_REDUCED", 0.05);
  const ShotResult nominal = coarse_shot("ELEMENT_SELECTIVE_REDUCED", 0.1);
  const ShotResult twice = coarse_shot("ELEMENT_SELECTIVE_REDUCED", 0.2);
  std::printf("selectively reduced, 300 m/s, QH 0.05 / 0.1 / 0.2: depth %.4f / %.4f / %.4f mm, hourglass / KE0 %.2e,"
              " %g elements fell back to one point, energy error %.2e\n",
              half.depth * 1e3, nominal.depth * 1e3, twice.depth * 1e3, nominal.hourglass_share, nominal.fallbacks,
              nominal.energy_error);
  ASSERT_GT(nominal.depth, 1e-3);
  // Only the few elements that fell back to one point see QH: 1% is the
  // issue's 5% with room, and far below the one-point element's spread.
  EXPECT_NEAR(half.depth, nominal.depth, 0.01 * nominal.depth);
  EXPECT_NEAR(twice.depth, nominal.depth, 0.01 * nominal.depth);
  EXPECT_LT(nominal.hourglass_share, 0.01);  // the issue's bound is 5%
  EXPECT_LT(std::abs(nominal.energy_error), 0.02);
}

TEST(SelectiveReducedShot, TheOnePointElementsDepthDoesHangOnIt) {
  // The contrast that gives the test above its meaning: on the same shot the
  // one-point element's depth moves by more than 5% from QH 0.05 to 0.2
  // (about 7% per doubling at the default mesh, README).
  const ShotResult half = coarse_shot("ELEMENT_ONE_POINT", 0.05);
  const ShotResult twice = coarse_shot("ELEMENT_ONE_POINT", 0.2);
  std::printf("one point, 300 m/s, QH 0.05 / 0.2: depth %.4f / %.4f mm, hourglass / KE0 %.3f / %.3f\n",
              half.depth * 1e3, twice.depth * 1e3, half.hourglass_share, twice.hourglass_share);
  EXPECT_GT(half.depth - twice.depth, 0.05 * twice.depth);
}

}  // namespace
}  // namespace crater
