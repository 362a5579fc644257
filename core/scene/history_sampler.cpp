#include "scene/history_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "contact/penetration_contact.hpp"
#include "coupling/sph_coupling.hpp"
#include "fem/work_budget.hpp"

namespace crater {

namespace {
// The rigid-wall body's active particles (its eroded matter), if any.
const SphSystem* body_particles(const Model& model) {
  if (model.scene != SceneKind::rigid_wall || !model.packages.sph) return nullptr;
  return &model.packages.sph->system();
}
}  // namespace

std::array<double, 3> HistorySampler::projectile_velocity_vector() const {
  const Domain& d = model_.domain;
  const Body& body = d.bodies[model_.projectile_body];
  std::array<double, 3> momentum{};
  double mass = 0.0;
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    if (!d.nodes.active[n]) continue;
    momentum[0] += d.nodes.mass[n] * d.nodes.vx[n];
    momentum[1] += d.nodes.mass[n] * d.nodes.vy[n];
    momentum[2] += d.nodes.mass[n] * d.nodes.vz[n];
    mass += d.nodes.mass[n];
  }
  if (const SphSystem* sph = body_particles(model_)) {
    const ParticleArrays& p = sph->particles();
    for (const int a : sph->active_particles()) {
      momentum[0] += p.mass[a] * p.vx[a];
      momentum[1] += p.mass[a] * p.vy[a];
      momentum[2] += p.mass[a] * p.vz[a];
      mass += p.mass[a];
    }
  }
  if (!(mass > 0.0)) return {0.0, 0.0, 0.0};
  return {momentum[0] / mass, momentum[1] / mass, momentum[2] / mass};
}

double HistorySampler::projectile_velocity() const {
  const std::array<double, 3> v = projectile_velocity_vector();
  // Along the projectile's axis at the start: the impact direction.
  const double* a = model_.domain.bodies[model_.projectile_body].axis;
  return v[0] * a[0] + v[1] * a[1] + v[2] * a[2];
}

double HistorySampler::projectile_pitch() const {
  const Domain& d = model_.domain;
  const Body& body = d.bodies[model_.projectile_body];
  const std::vector<double>&x0 = model_.projectile_start_x, &z0 = model_.projectile_start_z;
  double mass = 0.0, now[2] = {0.0, 0.0}, start[2] = {0.0, 0.0};
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    if (!d.nodes.active[n]) continue;
    const double m = d.nodes.mass[n];
    const std::size_t i = n - body.first_node;
    mass += m;
    now[0] += m * d.nodes.x[n];
    now[1] += m * d.nodes.z[n];
    start[0] += m * x0[i];
    start[1] += m * z0[i];
  }
  if (!(mass > 0.0)) return 0.0;
  for (int k = 0; k < 2; ++k) {
    now[k] /= mass;
    start[k] /= mass;
  }
  // The rotation R(φ) (x, z) = (x cos φ - z sin φ, x sin φ + z cos φ) that
  // best carries the start r0 onto now r (both about their centres)
  // maximises Σ m r·R r0 = cos φ Σ m (x x0 + z z0) + sin φ Σ m (z x0 - x z0).
  double along = 0.0, across = 0.0;
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    if (!d.nodes.active[n]) continue;
    const double m = d.nodes.mass[n];
    const std::size_t i = n - body.first_node;
    const double x = d.nodes.x[n] - now[0], z = d.nodes.z[n] - now[1];
    const double sx = x0[i] - start[0], sz = z0[i] - start[1];
    along += m * (x * sx + z * sz);
    across += m * (z * sx - x * sz);
  }
  return std::atan2(across, along);
}

double HistorySampler::penetration_depth() const {
  const Domain& d = model_.domain;
  const Body& body = d.bodies[model_.projectile_body];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    if (!d.nodes.active[n]) continue;
    lo = std::min(lo, d.nodes.z[n]);
    hi = std::max(hi, d.nodes.z[n]);
  }
  if (const SphSystem* sph = body_particles(model_)) {
    const ParticleArrays& p = sph->particles();
    for (const int a : sph->active_particles()) {
      lo = std::min(lo, p.z[a]);
      hi = std::max(hi, p.z[a]);
    }
  }
  if (!(hi >= lo)) return model_.scene == SceneKind::rigid_wall ? body.initial_length : 0.0;
  if (model_.scene == SceneKind::rigid_wall) return body.initial_length - (hi - lo);
  return std::max(0.0, -lo);
}

HistoryRow HistorySampler::sample(Solver& solver, double wall_time) {
  const Domain& d = model_.domain;
  const double s = d.symmetry.factor();
  HistoryRow row{};
  auto set = [&row](std::string_view name, double value) { row[history_index(name)] = value; };
  const EnergyTerms e = solver.energies();
  double sph_mass = 0.0, active_particles = 0.0;
  if (const SphCoupling* sph = model_.packages.sph) {
    sph_mass = sph->system().active_mass();
    active_particles = static_cast<double>(sph->system().active_count());
  }
  const ErosionTotals& er = d.erosion;
  const double total = e.total();
  if (initial_energy_ < 0.0) initial_energy_ = total;
  double target_mass = 0.0;
  for (const Body& body : d.bodies) {
    if (model_.scene == SceneKind::penetration && body.role != BodyRole::target) continue;
    for (std::size_t el = body.first_element; el < body.last_element; ++el)
      target_mass += d.elements.alive[el] ? d.elements.mass[el] : 0.0;
  }
  set("time", solver.time());
  // Once nothing is left to integrate (everything eroded) there is no step:
  // 0, so that every history column stays finite.
  set("dt", std::isfinite(solver.dt()) ? solver.dt() : 0.0);
  set("projectile_velocity", projectile_velocity());
  const std::array<double, 3> velocity = projectile_velocity_vector();
  set("projectile_velocity_normal", -velocity[2]);
  set("projectile_velocity_tangential", velocity[0]);
  set("projectile_pitch", projectile_pitch() * 180.0 / std::numbers::pi);
  set("penetration_depth", penetration_depth());
  set("target_mass", s * target_mass);
  set("sph_mass", s * sph_mass);
  set("lost_mass", s * er.lost_mass);
  set("active_particles", s * active_particles);
  set("eroded_elements", s * static_cast<double>(er.eroded_by_damage + er.eroded_by_distortion));
  set("kinetic_energy", s * e.kinetic);
  set("internal_energy", s * e.internal);
  set("hourglass_energy", s * e.hourglass);
  set("contact_energy", s * e.contact);
  set("eroded_energy", s * e.eroded);
  set("conversion_energy", s * e.conversion);
  set("external_work", s * e.external);
  set("total_energy", s * total);
  set("energy_error", initial_energy_ > 0.0 ? (total - initial_energy_) / initial_energy_ : 0.0);
  set("wall_time", wall_time);
  set("cycle", static_cast<double>(solver.cycle()));
  set_budget(row);
  return row;
}

void HistorySampler::set_budget(HistoryRow& row) const {
  const double s = model_.domain.symmetry.factor();
  auto set = [&row, s](std::string_view name, double value) { row[history_index(name)] = s * value; };
  if (const PenetrationContact* contact = model_.packages.contact) {
    set("impulse_nose_contact", contact->impulse().nose);
    set("impulse_shank_contact", contact->impulse().shank);
    set("impulse_friction", contact->impulse().friction);
  }
  if (const SphCoupling* sph = model_.packages.sph) set("impulse_particle_contact", sph->projectile_impulse());
  if (const TargetWorkBudget* budget = model_.packages.budget) {
    const TargetWork& w = budget->work();
    set("work_hourglass_near", w.hourglass.near);
    set("work_hourglass_far", w.hourglass.far);
    set("work_viscosity_near", w.viscous.near);
    set("work_viscosity_far", w.viscous.far);
    set("work_deviatoric_near", w.deviatoric.near);
    set("work_deviatoric_far", w.deviatoric.far);
    set("work_volumetric_near", w.volumetric.near);
    set("work_volumetric_far", w.volumetric.far);
  }
}

}  // namespace crater
