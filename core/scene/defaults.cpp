#include "scene/defaults.hpp"

namespace crater::defaults {

FemControls fem_controls() {
  FemControls c;
  c.time_step_scale = kTimeStepScale;
  c.hourglass_coefficient = kHourglassCoefficient;
  c.hourglass = HourglassKind::viscous;
  c.bulk_q1 = kBulkQ1;
  c.bulk_q2 = kBulkQ2;
  return c;
}

v1::Material table2_steel() {
  v1::Material m;
  m.set_density(7850.0);
  auto* b = m.mutable_bilinear();
  b->set_youngs_modulus(2.0e11);
  b->set_poisson_ratio(0.3);
  b->set_yield_stress(9.9e8);
  b->set_tangent_modulus(1.5e10);
  return m;
}

v1::Material table1_concrete() {
  v1::Material m;
  m.set_density(2400.0);
  auto* h = m.mutable_hjc();
  h->set_shear_modulus(1.396e10);
  h->set_a(0.79);
  h->set_b(1.60);
  h->set_c(0.007);
  h->set_n(0.61);
  h->set_fc(4.31e7);
  h->set_smax(7.0);
  h->set_t(3.2e6);
  h->set_eps_fracture_min(0.01);
  h->set_reference_strain_rate(1.0);
  h->set_d1(0.04);
  h->set_d2(1.0);
  h->set_p_crush(1.6e7);
  h->set_mu_crush(0.001);
  h->set_p_lock(8.0e8);
  h->set_mu_lock(0.10);
  h->set_k1(8.5e10);
  h->set_k2(-1.71e11);
  h->set_k3(2.08e11);
  return m;
}

namespace {

// Holmquist, Johnson and Cook (1993), "A computational constitutive model for
// concrete subjected to large strains, high strain rates, and high
// pressures", 14th Int. Symp. Ballistics: the original set, fitted to the
// 48 MPa concrete of Hanchak et al. (1992). Table 1 of Kala and Hušek (2016)
// takes its strength, damage and EOS constants and changes ρ, G, fc and T.
v1::Material hjc_1993_concrete() {
  v1::Material m = table1_concrete();
  m.set_density(2440.0);
  auto* h = m.mutable_hjc();
  h->set_shear_modulus(1.486e10);
  h->set_fc(4.8e7);
  h->set_t(4.0e6);
  return m;
}

// A penetrator steel of the 4340 kind: Johnson and Cook (1983), "A
// constitutive model and data for metals subjected to large strains, high
// strain rates and high temperatures", 7th Int. Symp. Ballistics, 4340 steel
// (Rc 30): ρ = 7830 kg/m³, G = 77.5 GPa (E = 200 GPa with ν = 0.29), and
// σ = A + B εᵖⁿ with A = 792 MPa, B = 510 MPa, n = 0.26, taken bilinear: yield
// A and the secant slope of B εᵖⁿ up to εᵖ = 0.2 (1.68 GPa).
v1::Material steel_4340() {
  v1::Material m;
  m.set_density(7830.0);
  auto* b = m.mutable_bilinear();
  b->set_youngs_modulus(2.0e11);
  b->set_poisson_ratio(0.29);
  b->set_yield_stress(7.92e8);
  b->set_tangent_modulus(1.68e9);
  return m;
}

struct NamedMaterial {
  std::string_view name;
  v1::Material (*make)();
};

// Kala and Hušek (2016), Shock and Vibration, Tables 1 and 2: the paper's
// concrete and projectile steel, the scenes' defaults.
constexpr NamedMaterial kNamedMaterials[] = {
    {"kala-husek-2016-concrete", table1_concrete},
    {"kala-husek-2016-steel", table2_steel},
    {"hjc-1993-concrete", hjc_1993_concrete},
    {"steel-4340", steel_4340},
};

}  // namespace

std::optional<v1::Material> named_material(std::string_view name) {
  for (const NamedMaterial& m : kNamedMaterials)
    if (m.name == name) return m.make();
  return std::nullopt;
}

std::string material_names() {
  std::string out;
  for (const NamedMaterial& m : kNamedMaterials) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

}  // namespace crater::defaults
