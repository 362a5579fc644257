#include "scene/history_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

double HistorySampler::projectile_velocity() const {
  const Domain& d = model_.domain;
  const Body& body = d.bodies[model_.projectile_body];
  double momentum = 0.0, mass = 0.0;
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    if (!d.nodes.active[n]) continue;
    momentum += d.nodes.mass[n] * d.nodes.vz[n];
    mass += d.nodes.mass[n];
  }
  if (const SphSystem* sph = body_particles(model_)) {
    const ParticleArrays& p = sph->particles();
    for (const int a : sph->active_particles()) {
      momentum += p.mass[a] * p.vz[a];
      mass += p.mass[a];
    }
  }
  return mass > 0.0 ? -momentum / mass : 0.0;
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
