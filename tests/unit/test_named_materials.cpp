// Named materials (Material.preset): a name fills every constant left out,
// a written constant overrides it, the echo shows the numbers, and a bad name
// or a name on the wrong model is refused naming the field.
#include <gtest/gtest.h>

#include <string>

#include "scene/spec.hpp"

namespace crater {
namespace {

v1::JobSpec resolve(const std::string& json) { return resolve_spec(parse_spec_json(json)); }

TEST(NamedMaterials, KalaHusekNamesAreTheDefaultBodies) {
  const v1::JobSpec plain = resolve(R"({"penetration": {}})");
  const v1::JobSpec named = resolve(
      R"({"penetration": {"projectile": {"material": {"preset": "kala-husek-2016-steel"}},
                          "target": {"material": {"preset": "kala-husek-2016-concrete"}}}})");
  // The same numbers, field by field (only the name differs).
  v1::Material projectile = named.penetration().projectile().material();
  v1::Material target = named.penetration().target().material();
  EXPECT_EQ(projectile.preset(), "kala-husek-2016-steel");
  projectile.clear_preset();
  target.clear_preset();
  EXPECT_EQ(projectile.SerializeAsString(), plain.penetration().projectile().material().SerializeAsString());
  EXPECT_EQ(target.SerializeAsString(), plain.penetration().target().material().SerializeAsString());
}

TEST(NamedMaterials, Hjc1993IsTheOriginal48MPaSet) {
  const v1::Material m =
      resolve(R"({"penetration": {"target": {"material": {"preset": "hjc-1993-concrete"}}}})").penetration().target().material();
  // Holmquist, Johnson and Cook (1993): ρ 2440, G 14.86 GPa, fc 48 MPa, T 4 MPa,
  // and the strength, damage and EOS constants Table 1 shares with it.
  EXPECT_EQ(m.density(), 2440.0);
  EXPECT_EQ(m.hjc().shear_modulus(), 1.486e10);
  EXPECT_EQ(m.hjc().fc(), 4.8e7);
  EXPECT_EQ(m.hjc().t(), 4.0e6);
  EXPECT_EQ(m.hjc().a(), 0.79);
  EXPECT_EQ(m.hjc().k2(), -1.71e11);
  EXPECT_EQ(m.hjc().p_lock(), 8.0e8);
}

TEST(NamedMaterials, AWrittenConstantOverridesTheName) {
  const v1::Material m = resolve(
      R"({"penetration": {"projectile": {"material": {"preset": "steel-4340", "density": 7800,
                                                         "bilinear": {"yieldStress": 1.4e9}}}}})")
                             .penetration().projectile().material();
  EXPECT_EQ(m.density(), 7800.0);
  EXPECT_EQ(m.bilinear().yield_stress(), 1.4e9);
  EXPECT_EQ(m.bilinear().youngs_modulus(), 2.0e11);  // from the name
  EXPECT_EQ(m.bilinear().poisson_ratio(), 0.29);
  EXPECT_EQ(m.bilinear().tangent_modulus(), 1.68e9);
}

TEST(NamedMaterials, BadNamesAreRefusedNamingTheField) {
  const std::pair<std::string, std::string> cases[] = {
      {R"({"penetration": {"target": {"material": {"preset": "granite"}}}})", "penetration.target.material.preset"},
      {R"({"penetration": {"target": {"material": {"preset": "steel-4340", "hjc": {"fc": 4e7}}}}})",
       "penetration.target.material.preset"},
      {R"({"rigidWall": {"body": {"material": {"preset": "hjc-1993"}}}})", "rigid_wall.body.material.preset"},
  };
  for (const auto& [json, field] : cases) {
    try {
      resolve(json);
      ADD_FAILURE() << json << " was accepted";
    } catch (const SpecError& error) {
      EXPECT_EQ(error.field(), field) << error.what();
      EXPECT_NE(std::string(error.what()).find("allowed: "), std::string::npos) << error.what();
      if (json.find("granite") != std::string::npos || json.find("\"hjc-1993\"") != std::string::npos)
        EXPECT_NE(std::string(error.what()).find("hjc-1993-concrete"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace crater
