// The Taylor impact of a copper rod on a rigid wall (the Kamoulakos /
// NAFEMS benchmark used in the ANSYS technology demonstration guide, ch. 17
// "Metal bar impacting a rigid wall"): L0 = 32.4 mm, r0 = 3.2 mm, 227 m/s,
// bilinear copper E = 117 GPa, ν = 0.35, σy = 400 MPa, Et = 100 MPa,
// ρ = 8930 kg/m³. Codes reported there give a final length of 21.42-21.66 mm
// and a mushroom radius of about 7.0-7.15 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/model_runner.hpp"

namespace crater {
namespace {

using testing::ModelRunner;

std::string taylor_spec(double h, bool full_model, const std::string& hourglass = "") {
  return R"({"rigidWall": {"impactVelocity": 227, "body": {"cylinder": {"diameter": 0.0064, "length": 0.0324},)"
         R"( "material": {"density": 8930, "bilinear": {"youngsModulus": 1.17e11, "poissonRatio": 0.35,)"
         R"( "yieldStress": 4e8, "tangentModulus": 1e8}}}}, "numerics": {"elementSize": )" +
         std::to_string(h) + R"(, "endTime": 8e-5, "fullModel": )" + (full_model ? "true" : "false") + hourglass + "}}";
}

struct TaylorResult {
  long cycles = 0;
  double length = 0.0, footprint_radius = 0.0, hourglass = 0.0, internal = 0.0, energy_error = 0.0;
};

TaylorResult run_taylor(double h, bool full_model, const std::string& hourglass = "") {
  ModelRunner run(taylor_spec(h, full_model, hourglass));
  run.run_until(8e-5);
  TaylorResult r;
  const auto& n = run.model->domain.nodes;
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < n.size(); ++i) {
    lo = std::min(lo, n.z[i]);
    hi = std::max(hi, n.z[i]);
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (n.z[i] < lo + 0.25 * h) r.footprint_radius = std::max(r.footprint_radius, std::hypot(n.x[i], n.y[i]));
  }
  r.length = hi - lo;
  r.cycles = run.cycle();
  const HistoryRow row = run.sample();
  r.hourglass = run.value(row, "hourglass_energy");
  r.internal = run.value(row, "internal_energy");
  r.energy_error = run.value(row, "energy_error");
  return r;
}

TEST(TaylorBar, FinalShapeMatchesPublishedBenchmark) {
  const TaylorResult r = run_taylor(6.4e-4, false);
  std::printf("Taylor bar h=0.64 mm: %ld cycles, final length %.3f mm, footprint radius %.3f mm, hourglass/internal %.4f, energy error %.2e\n",
              r.cycles, r.length * 1e3, r.footprint_radius * 1e3, r.hourglass / r.internal, r.energy_error);
  // Length within 2% of the middle of the published band (21.54 mm): the
  // band itself is ±0.6%; 2% allows the coarse test mesh.
  EXPECT_NEAR(r.length, 21.54e-3, 0.02 * 21.54e-3);
  // Mushroom radius within 5% of 7.07 mm: the footprint is a few elements
  // wide at this mesh, so it is resolved to about one element (~5%).
  EXPECT_NEAR(r.footprint_radius, 7.07e-3, 0.05 * 7.07e-3);
  EXPECT_LT(r.hourglass, 0.10 * r.internal);
  EXPECT_LT(std::abs(r.energy_error), 0.01);
}

TEST(TaylorBar, PhysicalHourglassFormMatchesPublishedBenchmark) {
  // The same benchmark and bounds with HOURGLASS_PHYSICAL at its QH = 1:
  // the copper flows plastically, so its hourglass forces sit at the flow
  // stress bound most of the time; the shape must stay the published one.
  const TaylorResult r = run_taylor(6.4e-4, false, R"(, "hourglassForm": "HOURGLASS_PHYSICAL")");
  std::printf("Taylor bar h=0.64 mm, physical hourglass: final length %.3f mm, footprint radius %.3f mm, hourglass/internal %.4f, energy error %.2e\n",
              r.length * 1e3, r.footprint_radius * 1e3, r.hourglass / r.internal, r.energy_error);
  EXPECT_NEAR(r.length, 21.54e-3, 0.02 * 21.54e-3);
  EXPECT_NEAR(r.footprint_radius, 7.07e-3, 0.05 * 7.07e-3);
  EXPECT_LT(r.hourglass, 0.10 * r.internal);
  EXPECT_LT(std::abs(r.energy_error), 0.01);
}

TEST(TaylorBar, SelectiveReducedElementMatchesPublishedBenchmark) {
  // The same benchmark and bounds with ELEMENT_SELECTIVE_REDUCED: no
  // hourglass control at all (its work must be exactly zero), the copper's
  // flow resisted by its eight Gauss points alone.
  const TaylorResult r = run_taylor(6.4e-4, false, R"(, "elementFormulation": "ELEMENT_SELECTIVE_REDUCED")");
  std::printf("Taylor bar h=0.64 mm, selectively reduced: final length %.3f mm, footprint radius %.3f mm, energy error %.2e\n",
              r.length * 1e3, r.footprint_radius * 1e3, r.energy_error);
  EXPECT_NEAR(r.length, 21.54e-3, 0.02 * 21.54e-3);
  EXPECT_NEAR(r.footprint_radius, 7.07e-3, 0.05 * 7.07e-3);
  EXPECT_EQ(r.hourglass, 0.0);
  EXPECT_LT(std::abs(r.energy_error), 0.01);
}

TEST(TaylorBar, QuarterAndFullModelsAgree) {
  // The full mesh is the quarter mesh mirrored, so both solve the same
  // discrete problem; only the order of floating-point sums differs, and
  // plastic flow amplifies that mildly. 0.1% of the length is far above
  // round-off and far below any real asymmetry (a wrong symmetry condition
  // changes the length by several %).
  const TaylorResult quarter = run_taylor(8e-4, false);
  const TaylorResult full = run_taylor(8e-4, true);
  std::printf("Taylor bar h=0.8 mm: quarter %.5f mm, full %.5f mm\n", quarter.length * 1e3, full.length * 1e3);
  EXPECT_NEAR(quarter.length, full.length, 1e-3 * full.length);
  EXPECT_NEAR(quarter.footprint_radius, full.footprint_radius, 1e-3 * full.footprint_radius);
  EXPECT_NEAR(quarter.internal, full.internal, 1e-3 * full.internal);
}

}  // namespace
}  // namespace crater
