#pragma once
// The target's side of the resistance budget: where the projectile's energy
// goes in the target's elements. Each cycle, after the element pass, the
// increments of each element's hourglass, bulk-viscosity, deviatoric and
// volumetric work (booked by the element kernels) are added to the "near"
// totals when the element's centroid lies within one projectile diameter of
// the nose point, and to the "far" totals otherwise. The nose point is the
// projectile's leading point on the shot axis x = y = 0 (its lowest z).
// The loop runs over fixed blocks of elements in parallel, and the blocks'
// sums are added in block order: the same sums on any thread count. (Serial,
// it was 1.3% of the default shot's samples with the other thread waiting.)
// Only penetration scenes build it.
#include <array>
#include <cstdint>
#include <vector>

#include "state/package.hpp"

namespace crater {

// J, in the model (× the symmetry factor for the whole problem).
struct WorkShare {
  double near = 0.0, far = 0.0;
};
struct TargetWork {
  WorkShare hourglass, viscous, deviatoric, volumetric;
};

class TargetWorkBudget final : public Package {
 public:
  TargetWorkBudget(const Domain& domain, int projectile_body, int target_body);

  std::string_view name() const override { return "work budget"; }
  void initialize(State& state) override;
  StepFailure after_positions(State& state) override;
  void timers(std::vector<PhaseTime>& out) const override { out.push_back({"budget", time_}); }
  void persist(Archive& a) override { a(booked_, work_, time_); }

  const TargetWork& work() const { return work_; }
  double radius() const { return radius_; }  // m, the near zone's: one projectile diameter

 private:
  double nose_z(const Domain& domain) const;

  std::size_t first_node_ = 0, last_node_ = 0;        // the projectile's
  std::size_t first_element_ = 0, last_element_ = 0;  // the target's
  double radius_ = 0.0;
  // Per target element, 4 each: the works already binned.
  std::vector<double> booked_;
  // Per block of kSumBlock elements: the increments, near then far, in the
  // order hourglass, viscous, deviatoric, volumetric.
  std::vector<std::array<double, 8>> partials_;
  TargetWork work_;
  double time_ = 0.0;
};

}  // namespace crater
