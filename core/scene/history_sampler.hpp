#pragma once
// One history row of DESIGN §5 from the model's current state. Extensive
// values are for the whole physical problem (× the symmetry factor).
#include <array>
#include <vector>

#include "scene/model.hpp"
#include "solver/solver.hpp"
#include "state/history.hpp"

namespace crater {

class HistorySampler {
 public:
  explicit HistorySampler(const Model& model) : model_(model) {}
  HistoryRow sample(Solver& solver, double wall_time);
  // Impact-direction velocity of the projectile (or body), m/s. In the
  // rigid-wall scene the body's particles count: they are its matter.
  double projectile_velocity() const;
  // Its centre-of-mass velocity (m/s) in the target's frame, the same matter.
  std::array<double, 3> projectile_velocity_vector() const;
  // Its best-fit rotation about y since the start, rad (2-D Kabsch over its
  // active nodes in the x-z plane, mass-weighted about their centre).
  double projectile_pitch() const;
  double penetration_depth() const;
  // The first sample's total energy, the reference of energy_error
  // (negative before the first sample).
  double initial_energy() const { return initial_energy_; }
  void restore_initial_energy(double energy) { initial_energy_ = energy; }

 private:
  void set_budget(HistoryRow& row) const;

  const Model& model_;
  double initial_energy_ = -1.0;
};

}  // namespace crater
