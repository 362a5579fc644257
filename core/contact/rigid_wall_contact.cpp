#include "contact/rigid_wall_contact.hpp"

#include <omp.h>

#include "base/reductions.hpp"

namespace crater {

RigidWallContact::RigidWallContact(const Domain& domain, RigidWall wall) : wall_(wall) {
  const std::size_t nodes = domain.nodes.size();
  work_.assign(nodes, 0.0);
  pressed_.reserve(nodes);
  force_.reserve(3 * nodes);
  old_velocity_.reserve(3 * nodes);
}

void RigidWallContact::add_forces(State& state) {
  const double start = omp_get_wtime();
  NodeArrays& n = state.domain.nodes;
  RigidWall wall = wall_;
  wall.stiffness_dt = state.clock.initial_dt;
  pressed_.clear();
  force_.clear();
  old_velocity_.clear();
  // The wall is added after every other force package, so f holds the
  // node's other forces of this step: friction stops its trial velocity.
  const double dt = state.clock.dt_velocity;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n.active[i] || !(n.z[i] < 0.0)) continue;
    const double trial_vx = n.vx[i] + dt * n.fx[i] / n.mass[i];
    const double trial_vy = n.vy[i] + dt * n.fy[i] / n.mass[i];
    const WallForce f = rigid_wall_force(wall, n.z[i], trial_vx, trial_vy, n.mass[i], dt);
    n.fx[i] += f.fx;
    n.fy[i] += f.fy;
    n.fz[i] += f.fz;
    pressed_.push_back(static_cast<int>(i));
    force_.insert(force_.end(), {f.fx, f.fy, f.fz});
    old_velocity_.insert(old_velocity_.end(), {n.vx[i], n.vy[i], n.vz[i]});
  }
  time_ += omp_get_wtime() - start;
}

StepFailure RigidWallContact::after_velocity(State& state) {
  const NodeArrays& n = state.domain.nodes;
  const double dt = state.clock.dt_velocity;
  for (std::size_t k = 0; k < pressed_.size(); ++k) {
    const int i = pressed_[k];
    work_[i] -= leapfrog_work(&force_[3 * k], &old_velocity_[3 * k], n.vx[i], n.vy[i], n.vz[i], dt);
  }
  return {};
}

EnergyTerms RigidWallContact::energies() const {
  EnergyTerms e;
  e.contact = block_sum(work_.size(), [&](std::size_t i) { return work_[i]; }, partials_);
  return e;
}

std::size_t RigidWallContact::nodes_in_contact(const Domain& domain) const {
  std::size_t count = 0;
  const NodeArrays& n = domain.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) count += (n.active[i] && n.z[i] < 0.0) ? 1 : 0;
  return count;
}

}  // namespace crater
