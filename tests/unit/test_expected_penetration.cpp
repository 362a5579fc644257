// The expected depth that sizes the impact zone (scene/expected_penetration):
// the Forrestal readings against the figures DESIGN §8.1 prints for the
// paper's shot, and the zone of a default scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "scene/expected_penetration.hpp"
#include "scene/penetration_mesh.hpp"
#include "scene/spec.hpp"

namespace crater {
namespace {

// The paper's shot (DESIGN §8.1): the 1.102 g FSP, d = 5.385 mm, flat nose,
// into 43.1 MPa, 2400 kg/m^3 concrete.
ForrestalShot paper_shot(double velocity) { return {1.102e-3, 5.385e-3, velocity, 43.1e6, 2400.0, 1.0}; }

TEST(ExpectedPenetration, ForrestalReadingsSpanWhatDesignPrints) {
  // DESIGN §8.1, lowest–highest reading in mm, printed to 3 figures: the
  // tolerance is half the last printed digit.
  struct Printed {
    double velocity, lowest, highest, half_digit;
  };
  for (const Printed& p : {Printed{300, 5.05, 10.1, 0.05}, Printed{500, 9.5, 14.9, 0.05},
                           Printed{1000, 19.5, 24.9, 0.05}, Printed{1400, 25.5, 30.8, 0.05}}) {
    const std::array<double, 4> r = forrestal_readings(paper_shot(p.velocity));
    EXPECT_NEAR(1e3 * *std::min_element(r.begin(), r.end()), p.lowest, p.half_digit) << p.velocity << " m/s";
    EXPECT_NEAR(1e3 * *std::max_element(r.begin(), r.end()), p.highest, p.half_digit) << p.velocity << " m/s";
  }
}

TEST(ExpectedPenetration, OgiveNoseFactorsAndTheirDeeperZone) {
  v1::Cylinder cylinder;
  EXPECT_DOUBLE_EQ(nose_factor(cylinder), 1.0);  // flat
  cylinder.mutable_nose()->mutable_hemisphere();
  EXPECT_DOUBLE_EQ(nose_factor(cylinder), 0.5);  // (8·0.5 − 1)/(24·0.25)
  cylinder.mutable_nose()->mutable_ogive()->set_caliber_radius_head(3.0);
  EXPECT_NEAR(nose_factor(cylinder), 23.0 / 216.0, 1e-15);
  cylinder.mutable_nose()->mutable_cone()->set_half_angle(90.0);
  EXPECT_NEAR(nose_factor(cylinder), 1.0, 1e-15);  // a 90° cone is flat

  // The default scene's zone: the band's upper edge plus one diameter; an
  // ogive of the same mass gets a deeper one.
  const auto scene = [](const char* json) { return resolve_spec(parse_spec_json(json)).penetration(); };
  const v1::PenetrationScene flat = scene(R"({"penetration": {"impactVelocity": 300}})");
  const double d = projectile_diameter(flat);
  EXPECT_NEAR(impact_zone_depth(flat), forrestal_upper_depth(*forrestal_shot(flat)) + d, 1e-12);
  EXPECT_NEAR(forrestal_upper_depth(*forrestal_shot(flat)), 1.1 * 10.1e-3, 1.1 * 0.05e-3);
  const v1::PenetrationScene ogive = scene(R"({"penetration": {"impactVelocity": 300, "projectile": {"mass": 0.001102,
      "cylinder": {"length": 0.0102054, "nose": {"ogive": {"caliberRadiusHead": 3}}}}}})");
  EXPECT_GT(impact_zone_depth(ogive), impact_zone_depth(flat));
}

}  // namespace
}  // namespace crater
