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

}  // namespace crater::defaults
