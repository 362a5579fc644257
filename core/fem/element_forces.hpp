#pragma once
// The element package: the hexahedra's stresses, corner forces, hourglass
// control, energies and stable step (DESIGN §3.2). Its forces reach the
// nodes by a gather in a fixed order (node → its elements), so the sums are
// the same on any thread count.
#include <limits>
#include <string>
#include <vector>

#include "fem/element_pass.hpp"
#include "fem/subcycling.hpp"
#include "materials/material.hpp"
#include "state/package.hpp"

namespace crater {

class ElementForces final : public Package {
 public:
  // One material per part of the domain, in part order.
  explicit ElementForces(std::vector<Material> part_materials);

  std::string_view name() const override { return "elements"; }
  void initialize(State& state) override;
  // Gathers the corner forces of the last element pass into the nodes
  // (a subcycled element's into its nodes' own ticks instead).
  void add_forces(State& state) override;
  // The subcycled elements' ticks over the cycle (fem/subcycling).
  StepFailure after_velocity(State& state) override;
  // The element pass at x_{n+1} with v_{n+1/2}.
  StepFailure after_positions(State& state) override;
  // time_step_scale × the smallest element step, a rigid body's included
  // as it was at the start (see rigid_dt_); fails on a live element left
  // with a non-positive volume.
  double stable_dt(State& state, StepFailure& failure) override;
  std::string describe_limit(const State& state) const override;
  EnergyTerms energies() const override;
  void timers(std::vector<PhaseTime>& out) const override { out.push_back({"elements", time_}); }

  const std::vector<Material>& materials() const { return materials_; }
  // Element updates: every cycle's regular pass, plus the subcycled
  // elements' ticks.
  long element_cycles() const { return element_cycles_ + subcycling_.element_ticks(); }
  const ElementSubcycling& subcycling() const { return subcycling_; }
  // "element N (part p)".
  static std::string describe_element(const Domain& domain, long element);

  void persist(Archive& a) override {
    a(min_dt_, first_bad_, removed_at_pass_, element_cycles_, deformable_elements_, rigid_dt_, time_);
    if (subcycle_) subcycling_.persist(a, *domain_);
  }

 private:
  void pass(Domain& domain, double dt);
  // min_dt_ and first_bad_ over the live elements that are not subcycled.
  void refresh_min_dt(const Domain& domain);

  // Per part: the nonlocal damage neighbours of an HJC part when the run
  // asks for a nonlocal damage (empty lists otherwise: the damage stays local).
  void find_nonlocal_neighbours_of_parts(const Domain& domain);
  const NonlocalNeighbours* nonlocal_of(std::size_t part) const {
    return part < nonlocal_.size() && !nonlocal_[part].offsets.empty() ? &nonlocal_[part] : nullptr;
  }

  std::vector<Material> materials_;
  std::vector<NonlocalNeighbours> nonlocal_;
  ElementScratch scratch_;
  Domain* domain_ = nullptr;  // for energies() and the subcycling's restore, set at initialize
  bool subcycle_ = false;
  ElementSubcycling subcycling_;
  // The median element step at the start (× time_step_scale), the
  // subcycling threshold's reference.
  double median_initial_dt() const;
  double min_dt_ = std::numeric_limits<double>::infinity();
  long first_bad_ = std::numeric_limits<long>::max();
  long removed_at_pass_ = 0;  // elements eroded when the pass ran
  long element_cycles_ = 0;
  long deformable_elements_ = 0;  // elements the pass updates (a rigid body's are not)
  // s: the smallest stable step of the rigid bodies' elements at zero
  // strain, as if they were deformable (infinity: none is rigid).
  double rigid_dt_ = std::numeric_limits<double>::infinity();
  double time_ = 0.0;
  mutable std::vector<double> partials_;
};

}  // namespace crater
