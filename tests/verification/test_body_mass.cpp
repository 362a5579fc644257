// Body.mass (DESIGN §4): the density is scaled so that the meshed body has
// exactly the mass asked for, and the result reports both masses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/result_summary.hpp"
#include "verification/model_runner.hpp"

namespace crater {
namespace {

constexpr double kSteel = 7850.0;  // kg/m^3, Table 2
constexpr double kFspDiameter = 5.385e-3, kFspLength = 6.16e-3;  // m, the default projectile

SummaryFigures run_briefly(const std::string& json) {
  Simulation simulation(parse_spec_json(json), 1);
  const auto path = testing::unique_result_path("body-mass");
  const RunResult result = simulation.run(path);
  EXPECT_EQ(result.status, RunStatus::completed) << result.message;
  SummaryFigures figures = read_result_summary(path.string());
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
  return figures;
}

TEST(BodyMass, DensityIsScaledToTheGivenMassAndBothMassesAreReported) {
  const double given = 2.0e-3;  // kg: the FSP's shape at 1.8 times its steel mass
  const SummaryFigures scaled = run_briefly(
      R"({"penetration": {"projectile": {"mass": 0.002}}, "numerics": {"elementSize": 0.0015, "endTime": 1e-7}, "output": {"historyInterval": 1e-7}})");
  // Exact by construction up to the round-off of summing element masses.
  EXPECT_NEAR(scaled.numbers.at("projectile_mass"), given, 1e-12 * given);
  const double meshed_volume = given / scaled.numbers.at("projectile_density");
  EXPECT_NEAR(scaled.numbers.at("projectile_mass_at_material_density"), kSteel * meshed_volume, 1e-9 * given);

  const SummaryFigures plain =
      run_briefly(R"({"penetration": {}, "numerics": {"elementSize": 0.0015, "endTime": 1e-7}, "output": {"historyInterval": 1e-7}})");
  EXPECT_EQ(plain.numbers.at("projectile_density"), kSteel);
  EXPECT_NEAR(plain.numbers.at("projectile_mass"), plain.numbers.at("projectile_mass_at_material_density"),
              1e-15);
  // The same mesh either way: the meshed volume is the one the plain run has.
  EXPECT_NEAR(plain.numbers.at("projectile_mass") / kSteel, meshed_volume, 1e-12 * meshed_volume);
  // The O-grid's rim nodes sit on the area-preserving radius, so the meshed
  // section is the circle's area and the FSP has π r² L ρ (1.102 g) at any
  // mesh. Only round-off separates them (with the nodes on the circle it was
  // 0.900 of it at this 1.5 mm mesh).
  const double analytic = M_PI * 0.25 * kFspDiameter * kFspDiameter * kFspLength;
  EXPECT_NEAR(meshed_volume, analytic, 1e-9 * analytic);
}

TEST(BodyMass, ANosedProjectileHasTheMassOfItsSolidOfRevolution) {
  // Tangent ogive of CRH 3 on the FSP's diameter, 15 mm long: a shank of
  // 15 − 8.930 mm and the ogive's solid, by Simpson's rule on π r(z)² here.
  const double R = 0.5 * kFspDiameter, rho = 3.0 * kFspDiameter, L = std::sqrt(2.0 * rho * R - R * R);
  double nose = 0.0;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double z = L * i / n, r = std::sqrt(rho * rho - (L - z) * (L - z)) - (rho - R);
    nose += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * M_PI * r * r * L / (3.0 * n);
  }
  const double solid = kSteel * (M_PI * R * R * (0.015 - L) + nose);
  const SummaryFigures figures = run_briefly(
      R"({"penetration": {"projectile": {"cylinder": {"length": 0.015, "nose": {"ogive": {"caliberRadiusHead": 3}}}}},
          "numerics": {"endTime": 1e-7}, "output": {"historyInterval": 1e-7}})");
  // 0.5% at the default 0.75 mm mesh (issue 10's bound; the faceted nose
  // comes out 0.34% light, tests/unit/test_nose_mesh.cpp).
  EXPECT_NEAR(figures.numbers.at("projectile_mass") / solid, 1.0, 5e-3);
}

TEST(BodyMass, AMassOutOfRangeIsRefusedNamingTheField) {
  for (const char* mass : {"0", "-1", "2000"}) {
    try {
      Simulation simulation(parse_spec_json(std::string(R"({"penetration": {"projectile": {"mass": )") + mass + "}}}"));
      ADD_FAILURE() << "mass " << mass << " was accepted";
    } catch (const SpecError& error) {
      EXPECT_EQ(error.field(), "penetration.projectile.mass") << error.what();
      EXPECT_NE(std::string(error.what()).find("kg"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace crater
