#include "coupling/sph_coupling.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

SphCoupling::SphCoupling(const Domain& domain, int target_body, Material target_material, RigidWall wall)
    : system_(domain.bodies[target_body].last_element - domain.bodies[target_body].first_element,
              [&] {
                SphControls c;
                c.symmetry = domain.symmetry;  // particles mirror where the elements do
                return c;
              }()),
      material_(std::move(target_material)),
      wall_(wall),
      first_element_(domain.bodies[target_body].first_element),
      last_element_(domain.bodies[target_body].last_element) {
  ParticleArrays& p = system_.particles();
  wall_allowance_.assign(p.size(), 0.0);
  for (std::size_t e = first_element_; e < last_element_; ++e) {
    const std::size_t i = e - first_element_;
    p.element[i] = static_cast<int>(e);
    p.state[i] = ParticleState::bound;  // the particle of an intact element
    p.h0[i] = kSmoothingRatio * std::cbrt(domain.elements.reference_volume[e]);
  }
}

void SphCoupling::take_matter(Domain& domain, std::size_t e) {
  ElementArrays& el = domain.elements;
  NodeArrays& nd = domain.nodes;
  ParticleArrays& p = system_.particles();
  const std::size_t i = particle_of(e);
  const double mass = el.mass[e], share = mass / 8.0;
  double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, nodal_kinetic = 0;
  for (int k = 0; k < 8; ++k) {
    const int n = el.connectivity[8 * e + k];
    x += nd.x[n] / 8.0;
    y += nd.y[n] / 8.0;
    z += nd.z[n] / 8.0;
    vx += nd.vx[n] / 8.0;
    vy += nd.vy[n] / 8.0;
    vz += nd.vz[n] / 8.0;
    nodal_kinetic += 0.5 * share * (nd.vx[n] * nd.vx[n] + nd.vy[n] * nd.vy[n] + nd.vz[n] * nd.vz[n]);
    nd.mass[n] -= share;
  }
  p.x[i] = x;
  p.y[i] = y;
  p.z[i] = z;
  p.vx[i] = vx;
  p.vy[i] = vy;
  p.vz[i] = vz;
  p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
  p.mass[i] = mass;
  // A collapsed element keeps the density and size of its last good state.
  const double volume = el.volume[e] > 0.0 ? el.volume[e] : mass / el.density[e];
  p.density[i] = mass / volume;
  p.h[i] = kSmoothingRatio * std::cbrt(volume);
  for (int c = 0; c < 6; ++c) p.stress[c][i] = el.stress[c][e];
  p.plastic_strain[i] = el.plastic_strain[e];
  p.damage[i] = el.damage[e];
  p.volumetric_strain_max[i] = el.volumetric_strain_max[e];
  p.plastic_volumetric_strain[i] = el.plastic_volumetric_strain[e];
  p.pressure[i] = el.pressure[e];
  p.sound_speed[i] = el.sound_speed[e];
  p.damage_strength[i] = el.damage_strength[e];
  p.internal_energy[i] = el.internal_energy[e];
  domain.erosion.conversion_energy += nodal_kinetic - 0.5 * mass * (vx * vx + vy * vy + vz * vz);
  if (wall_.enabled) wall_allowance_[i] = std::max(0.0, wall_thickness(i) - z);
  if (projectile_contact_) projectile_contact_->on_activated(i);
  system_.activate(i);
}

void SphCoupling::write_bound_particles(const Domain& domain) {
  const ElementArrays& el = domain.elements;
  const NodeArrays& nd = domain.nodes;
  ParticleArrays& p = system_.particles();
  const long first = static_cast<long>(first_element_), last = static_cast<long>(last_element_);
#pragma omp parallel for schedule(static) if (last - first > kParallelThreshold)
  for (long e = first; e < last; ++e) {
    if (!el.alive[e]) continue;
    const std::size_t i = static_cast<std::size_t>(e) - first_element_;
    double x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;
    for (int k = 0; k < 8; ++k) {
      const int n = el.connectivity[8 * e + k];
      x += nd.x[n];
      y += nd.y[n];
      z += nd.z[n];
      vx += nd.vx[n];
      vy += nd.vy[n];
      vz += nd.vz[n];
    }
    p.x[i] = x / 8.0;
    p.y[i] = y / 8.0;
    p.z[i] = z / 8.0;
    p.vx[i] = vx / 8.0;
    p.vy[i] = vy / 8.0;
    p.vz[i] = vz / 8.0;
    p.mass[i] = el.mass[e];
    p.density[i] = el.density[e];
    p.h[i] = kSmoothingRatio * std::cbrt(el.volume[e]);
    for (int c = 0; c < 6; ++c) p.stress[c][i] = el.stress[c][e];
    p.pressure[i] = el.pressure[e];
    p.sound_speed[i] = el.sound_speed[e];
    p.damage[i] = el.damage[e];
  }
}

void SphCoupling::add_forces(Domain& domain, const Clock& clock) {
  if (system_.active_count() == 0) return;
  const double dt = clock.dt;
  wall_.stiffness_dt = clock.initial_dt;
  system_.add_pair_forces();
  // Transition layer: the pair force on a bound particle acts on its
  // element's nodes, one eighth each (serial, in participant order: the
  // same sums on any thread count).
  ParticleArrays& p = system_.particles();
  const ElementArrays& el = domain.elements;
  NodeArrays& nd = domain.nodes;
  for (const int b : system_.bound_participants()) {
    const std::size_t e = static_cast<std::size_t>(p.element[b]);
    for (int k = 0; k < 8; ++k) {
      const int n = el.connectivity[8 * e + k];
      nd.fx[n] += p.fx[b] / 8.0;
      nd.fy[n] += p.fy[b] / 8.0;
      nd.fz[n] += p.fz[b] / 8.0;
    }
  }
  if (wall_.enabled) add_wall_forces(dt);
  if (projectile_contact_)
    projectile_contact_->add_forces(domain, p, system_.active_particles(), dt, clock.previous_dt,
                                    clock.initial_dt);
}

double SphCoupling::wall_thickness(std::size_t particle) const {
  // A particle touches the wall within half its spacing. The reference
  // spacing (h0 / 1.2), not the current one: a contact thickness that moved
  // with h would push without any motion and pump energy in.
  return 0.5 * system_.particles().h0[particle] / kSmoothingRatio;
}

void SphCoupling::add_wall_forces(double dt) {
  ParticleArrays& p = system_.particles();
  walled_.clear();
  wall_force_.clear();
  old_velocity_.clear();
  for (const int a : system_.active_particles()) {
    const double thickness = wall_thickness(static_cast<std::size_t>(a));
    double& allowance = wall_allowance_[a];
    allowance = std::min(allowance, std::max(0.0, thickness - p.z[a]));
    const WallForce f = rigid_wall_force(wall_, p.z[a] - thickness + allowance, p.vx[a], p.vy[a], p.mass[a], dt);
    if (f.fz == 0.0) continue;
    p.fx[a] += f.fx;
    p.fy[a] += f.fy;
    p.fz[a] += f.fz;
    walled_.push_back(a);
    wall_force_.insert(wall_force_.end(), {f.fx, f.fy, f.fz});
    old_velocity_.insert(old_velocity_.end(), {p.vx[a], p.vy[a], p.vz[a]});
  }
}

long SphCoupling::integrate(double dt_velocity, double dt_position) {
  if (system_.active_count() == 0) return -1;
  const long bad = system_.integrate_active(dt_velocity, dt_position);
  // Leapfrog work of the wall forces: Δt_v f·(v_old + v_new)/2.
  const ParticleArrays& p = system_.particles();
  for (std::size_t k = 0; k < walled_.size(); ++k) {
    const int a = walled_[k];
    contact_work_ -= leapfrog_work(&wall_force_[3 * k], &old_velocity_[3 * k], p.vx[a], p.vy[a], p.vz[a], dt_velocity);
  }
  walled_.clear();
  last_dt_velocity_ = dt_velocity;
  return bad;
}

void SphCoupling::book_projectile_work(const Domain& domain) {
  if (projectile_contact_ && system_.active_count() > 0)
    contact_work_ += projectile_contact_->book_work(domain, system_.particles(), last_dt_velocity_);
}

SphStateResult SphCoupling::update(const Domain& domain, double dt) {
  if (system_.active_count() == 0) {
    stable_dt_ = std::numeric_limits<double>::infinity();
    return {};
  }
  book_projectile_work(domain);
  write_bound_particles(domain);
  const SphStateResult result = system_.update_state(dt, material_);
  stable_dt_ = result.stable_dt;
  return result;
}

void SphCoupling::persist(Archive& a) {
  system_.persist(a);
  a(wall_allowance_, last_dt_velocity_, contact_work_, stable_dt_);
  if (projectile_contact_) projectile_contact_->persist(a);
}

StepFailure SphForcesPackage::after_velocity(State& state) {
  const long bad = coupling_->integrate(state.clock.dt_velocity, state.clock.dt);
  if (bad < 0) return {};
  return StepFailure::because("NaN or infinite velocity at SPH particle " + std::to_string(bad));
}

StepFailure SphStatePackage::after_positions(State& state) {
  const SphStateResult sph = coupling_->update(state.domain, state.clock.dt);
  if (sph.ok()) return {};
  return StepFailure::because(!sph.message.empty() ? sph.message
                                                   : "non-finite or non-positive state of SPH particle " +
                                                         std::to_string(sph.first_bad_particle));
}

EnergyTerms SphStatePackage::energies() const {
  const SphSystem& system = coupling_->system();
  EnergyTerms e;
  e.kinetic = system.active_kinetic_energy();
  e.internal = system.active_internal_energy() + system.coupling_energy();
  e.contact = coupling_->contact_work();
  return e;
}

void SphStatePackage::timers(std::vector<PhaseTime>& out) const {
  out.push_back({"sph_neighbours", coupling_->system().time_neighbours()});
  out.push_back({"sph_forces", coupling_->system().time_forces()});
}

}  // namespace crater
