#pragma once
// Erosion into SPH (DESIGN §3.5, §3.7): every target element owns one
// particle (particle index = element index − the target's first element),
// inactive until the element erodes. Conversion hands the element's matter
// to its particle; the transition layer lets active particles and the
// particles of intact elements ("bound") interact, with the forces on a
// bound particle passed to its element's nodes, one eighth each.
//
// The coupling is two packages of the cycle (forces_package(), first in the
// list, and state_package(), last), because its forces must reach the nodes
// before the element forces and its state must follow the element pass and
// erosion:
//   add_forces      SPH pair forces at x_n; bound forces onto element nodes;
//                   rigid-wall and projectile-contact forces on active particles
//   after_velocity  leapfrog of the active particles, the wall's work on them
//   (element pass, erosion → take_matter)
//   after_positions bound particles from their elements, then the SPH state
//                   at x_{n+1}, which gives the particle stable step
// With no active particle each call costs O(1).
#include <cstddef>
#include <limits>
#include <vector>

#include <memory>

#include "contact/particle_contact.hpp"
#include "contact/rigid_wall.hpp"
#include "materials/material.hpp"
#include "sph/sph_system.hpp"
#include "state/erosion_events.hpp"
#include "state/package.hpp"

namespace crater {

class SphCoupling final : public ErodedMatterSink {
 public:
  SphCoupling(const Domain& domain, int target_body, Material target_material, RigidWall wall);

  SphSystem& system() { return system_; }
  const SphSystem& system() const { return system_; }

  // The element's matter becomes its particle: mass, the mass-weighted mean
  // of its nodal velocities (momentum exactly conserved), centroid, density,
  // stress, history, internal energy. Books the kinetic energy of the
  // element's internal motion as conversion energy and takes m/8 off each
  // node. The element must already be dead (alive = 0).
  void take_matter(Domain& domain, std::size_t element) override;

  void add_forces(Domain& domain, const Clock& clock);
  // Returns the lowest particle with a non-finite state, or -1.
  long integrate(double dt_velocity, double dt_position);
  SphStateResult update(const Domain& domain, double dt);
  // The particle step of the last update (infinite before any).
  double stable_dt() const { return stable_dt_; }
  void persist(Archive& a);

  // J, work of the wall on particles (penalty + friction), whole model.
  double contact_work() const { return contact_work_; }
  // N·s, the particles' axial impulse on the projectile (ParticleContact::impulse).
  double projectile_impulse() const { return projectile_contact_ ? projectile_contact_->impulse() : 0.0; }
  std::size_t particle_of(std::size_t element) const { return element - first_element_; }
  // Penetration scene: active particles also contact the projectile.
  void contact_projectile(const Domain& domain, int projectile_body, double friction) {
    projectile_contact_ = std::make_unique<ParticleContact>(domain, projectile_body, friction, system_.particles().size());
  }

 private:
  void write_bound_particles(const Domain& domain);
  // Work of the particle–projectile forces, once particles and nodes both
  // have their new velocities.
  void book_projectile_work(const Domain& domain);
  void add_wall_forces(double dt);
  double wall_thickness(std::size_t particle) const;

  SphSystem system_;
  Material material_;
  RigidWall wall_;
  std::size_t first_element_ = 0, last_element_ = 0;
  // Active particles pushed by the wall this cycle and the force, for the
  // work booked after the velocity update.
  std::vector<int> walled_;
  std::vector<double> wall_force_, old_velocity_;
  // Per particle: how far inside the wall's contact thickness it was born
  // (a crushed element's centroid can sit within half a spacing of the
  // wall). That overlap is not pressed and must not push: the allowance
  // only shrinks as the particle moves out.
  std::vector<double> wall_allowance_;
  std::unique_ptr<ParticleContact> projectile_contact_;
  double last_dt_velocity_ = 0.0;
  double contact_work_ = 0.0;
  double stable_dt_ = std::numeric_limits<double>::infinity();
};

// The coupling's phases as packages (see the top of this file). Both share
// the one SphCoupling.
class SphForcesPackage final : public Package {
 public:
  explicit SphForcesPackage(std::shared_ptr<SphCoupling> coupling) : coupling_(std::move(coupling)) {}
  std::string_view name() const override { return "SPH forces"; }
  void add_forces(State& state) override { coupling_->add_forces(state.domain, state.clock); }
  StepFailure after_velocity(State& state) override;

 private:
  std::shared_ptr<SphCoupling> coupling_;
};

class SphStatePackage final : public Package {
 public:
  explicit SphStatePackage(std::shared_ptr<SphCoupling> coupling) : coupling_(std::move(coupling)) {}
  std::string_view name() const override { return "SPH particles"; }
  StepFailure after_positions(State& state) override;
  double stable_dt(State&, StepFailure&) override { return coupling_->stable_dt(); }
  // Particles carry kinetic and internal energy; the bound side's share of
  // the interface pair work belongs to the internal term.
  EnergyTerms energies() const override;
  void timers(std::vector<PhaseTime>& out) const override;
  // The coupling is persisted once, here (the forces package has no state of its own).
  void persist(Archive& a) override { coupling_->persist(a); }

 private:
  std::shared_ptr<SphCoupling> coupling_;
};

}  // namespace crater
