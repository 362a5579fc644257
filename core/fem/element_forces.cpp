#include "fem/element_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <variant>

#include "base/reductions.hpp"

namespace crater {

namespace {
long removed_elements(const Domain& domain) {
  return domain.erosion.eroded_by_damage + domain.erosion.eroded_by_distortion;
}
}  // namespace

ElementForces::ElementForces(std::vector<Material> part_materials) : materials_(std::move(part_materials)) {}

void ElementForces::pass(Domain& domain, double dt) {
  const double start = omp_get_wtime();
  min_dt_ = std::numeric_limits<double>::infinity();
  first_bad_ = std::numeric_limits<long>::max();
  for (std::size_t p = 0; p < domain.parts.size(); ++p) {
    const Part& part = domain.parts[p];
    if (domain.bodies[static_cast<std::size_t>(part.body)].rigid) continue;  // no element work in a rigid body
    const ElementPassResult r = std::visit(
        [&](const auto& material) {
          return calc_stress_and_force_for_elems(domain, part, material, dt, scratch_, nonlocal_of(p),
                                                 subcycle_ ? subcycling_.fine_mask() : nullptr);
        },
        materials_[p]);
    min_dt_ = std::min(min_dt_, r.min_stable_dt);
    first_bad_ = std::min(first_bad_, r.first_bad_element);
  }
  removed_at_pass_ = removed_elements(domain);
  time_ += omp_get_wtime() - start;
}

void ElementForces::find_nonlocal_neighbours_of_parts(const Domain& domain) {
  nonlocal_.assign(domain.parts.size(), {});
  if (!(domain.controls.nonlocal_damage_length > 0.0)) return;
  // The spec refuses it; a white-box setup must not silently run local.
  if (domain.controls.formulation != ElementFormulation::one_point)
    throw std::invalid_argument("a nonlocal damage needs one-point elements");
  bool any = false;
  for (std::size_t p = 0; p < domain.parts.size(); ++p) {
    const Part& part = domain.parts[p];
    if (!std::holds_alternative<HjcMaterial>(materials_[p]) || domain.bodies[static_cast<std::size_t>(part.body)].rigid)
      continue;
    nonlocal_[p] = find_nonlocal_neighbours(domain, part, domain.controls.nonlocal_damage_length);
    any = true;
  }
  if (any) scratch_.keep_damage_increments(domain.elements.size());
}

void ElementForces::initialize(State& state) {
  domain_ = &state.domain;
  scratch_.resize(state.domain.elements.size());
  // At the reference positions: the average is over the undeformed concrete.
  find_nonlocal_neighbours_of_parts(state.domain);
  // Only the selectively reduced element keeps state at its Gauss points.
  if (state.domain.controls.formulation == ElementFormulation::selective_reduced)
    state.domain.elements.points.resize(state.domain.elements.size());
  pass(state.domain, 0.0);  // zero strain: only the stable step
  // A rigid body's elements never deform and get no stress update, but the
  // step they allow at the start still bounds the run (stable_dt).
  deformable_elements_ = 0;
  rigid_dt_ = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < state.domain.parts.size(); ++p) {
    const Part& part = state.domain.parts[p];
    if (state.domain.bodies[static_cast<std::size_t>(part.body)].rigid) {
      const ElementPassResult r = std::visit(
          [&](const auto& material) {
            return calc_stress_and_force_for_elems(state.domain, part, material, 0.0, scratch_);
          },
          materials_[p]);
      rigid_dt_ = std::min(rigid_dt_, r.min_stable_dt);
      ElementArrays& el = state.domain.elements;
      for (std::size_t e = part.first_element; e < part.last_element; ++e) {
        el.stable_dt[e] = std::numeric_limits<double>::infinity();
        // That pass left round-off corner forces, which add_forces would
        // hand the rigid body every cycle: the body takes contact forces only.
        std::fill_n(&el.corner_fx[8 * e], 8, 0.0);
        std::fill_n(&el.corner_fy[8 * e], 8, 0.0);
        std::fill_n(&el.corner_fz[8 * e], 8, 0.0);
      }
    } else {
      deformable_elements_ += static_cast<long>(part.last_element - part.first_element);
    }
  }
  subcycle_ = state.domain.controls.subcycle_below > 0.0;
  if (subcycle_) {
    subcycling_.initialize(state.domain, state.domain.controls.subcycle_below, median_initial_dt());
    subcycling_.classify(state.domain, 0.0);  // a mesh's small elements from the start
    refresh_min_dt(state.domain);
  }
}

double ElementForces::median_initial_dt() const {
  const ElementArrays& el = domain_->elements;
  std::vector<double> steps;
  for (const Part& part : domain_->parts) {
    if (domain_->bodies[static_cast<std::size_t>(part.body)].rigid) continue;
    for (std::size_t e = part.first_element; e < part.last_element; ++e)
      if (el.alive[e]) steps.push_back(el.stable_dt[e]);
  }
  if (steps.empty()) return 0.0;
  auto middle = steps.begin() + static_cast<long>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return domain_->controls.time_step_scale * *middle;
}

void ElementForces::refresh_min_dt(const Domain& domain) {
  const ElementArrays& el = domain.elements;
  const long count = static_cast<long>(el.size());
  double min_dt = std::numeric_limits<double>::infinity();
  long bad = std::numeric_limits<long>::max();
  const bool skip = subcycle_;
#pragma omp parallel for schedule(static) reduction(min : min_dt, bad) if (count > kParallelThreshold)
  for (long e = 0; e < count; ++e) {
    if (!el.alive[e]) continue;
    if (!(el.stable_dt[e] > 0.0)) bad = std::min(bad, e);
    if (skip && subcycling_.is_fine_element(static_cast<std::size_t>(e))) continue;  // votes within its ticks
    min_dt = std::min(min_dt, el.stable_dt[e]);
  }
  min_dt_ = min_dt;
  first_bad_ = bad;
  removed_at_pass_ = removed_elements(domain);
}

void ElementForces::add_forces(State& state) {
  const double start = omp_get_wtime();
  NodeArrays& n = state.domain.nodes;
  const ElementArrays& el = state.domain.elements;
  const long count = static_cast<long>(n.size());
  const bool subcycled = subcycle_ && subcycling_.any();
#pragma omp parallel for schedule(static) if (count > kParallelThreshold)
  for (long i = 0; i < count; ++i) {
    if (!n.active[i]) continue;
    double fx = n.fx[i], fy = n.fy[i], fz = n.fz[i];  // what the packages before added
    for (int k = n.element_offsets[i]; k < n.element_offsets[i + 1]; ++k) {
      const int corner = n.element_corners[k];
      if (subcycled && subcycling_.is_fine_element(static_cast<std::size_t>(corner / 8))) continue;  // its ticks add it
      fx += el.corner_fx[corner];
      fy += el.corner_fy[corner];
      fz += el.corner_fz[corner];
    }
    n.fx[i] = fx;
    n.fy[i] = fy;
    n.fz[i] = fz;
  }
  time_ += omp_get_wtime() - start;
}

StepFailure ElementForces::after_velocity(State& state) {
  if (!subcycle_ || !subcycling_.any()) return {};
  const double start = omp_get_wtime();
  std::string message;
  const double floor = domain_->controls.min_step_fraction * state.clock.initial_dt;
  const bool ok = subcycling_.advance(state.domain, materials_, scratch_, state.clock.dt, floor, message);
  time_ += omp_get_wtime() - start;
  if (!ok) return StepFailure::because(message);
  return {};
}

StepFailure ElementForces::after_positions(State& state) {
  if (!subcycle_) {
    pass(state.domain, state.clock.dt);
    element_cycles_ += deformable_elements_;
    return {};
  }
  // The regular elements see the fine nodes' mean velocity over the cycle.
  subcycling_.use_mean_velocities(state.domain, state.clock.dt);
  pass(state.domain, state.clock.dt);
  subcycling_.restore_velocities(state.domain);
  const double start = omp_get_wtime();
  const long bad = subcycling_.update_at_cycle_end(state.domain, materials_, scratch_);
  first_bad_ = std::min(first_bad_, bad);
  element_cycles_ += deformable_elements_ - subcycling_.element_count();  // before new ones join
  subcycling_.classify(state.domain, state.clock.dt);
  refresh_min_dt(state.domain);
  time_ += omp_get_wtime() - start;
  return {};
}

double ElementForces::stable_dt(State& state, StepFailure& failure) {
  const Domain& domain = state.domain;
  const ElementArrays& el = domain.elements;
  // Erosion removed elements after the pass: the step and the check are
  // over what is left.
  if (removed_elements(domain) != removed_at_pass_) refresh_min_dt(domain);
  if (first_bad_ != std::numeric_limits<long>::max()) {
    failure = StepFailure::because("non-positive volume in " + describe_element(domain, first_bad_) +
                                   " (volume " + std::to_string(el.volume[first_bad_]) + " m^3)");
    return min_dt_;
  }
  // A rigid body's first step still bounds the run. The soft-constraint
  // contact spring k = s m / Δt0² is taken at the run's first step: at the
  // target's step (2.4 times the steel's) a rigid projectile's contact
  // was 6 times softer than that of the steel body it stands for, and it
  // sank 24% deeper. With the body's own step the spring, and the step it
  // is stable at, are those of the deformable body.
  double limit = std::min(min_dt_, rigid_dt_);
  if (subcycle_ && subcycling_.any())
    limit = std::min(limit, ElementSubcycling::kMaxTicks * subcycling_.smallest_step(domain));
  return domain.controls.time_step_scale * limit;
}

std::string ElementForces::describe_element(const Domain& domain, long element) {
  std::size_t part_index = 0;
  for (std::size_t p = 0; p < domain.parts.size(); ++p) {
    const Part& part = domain.parts[p];
    if (static_cast<std::size_t>(element) >= part.first_element &&
        static_cast<std::size_t>(element) < part.last_element)
      part_index = p;
  }
  return "element " + std::to_string(element) + " (part " + std::to_string(part_index) + ")";
}

std::string ElementForces::describe_limit(const State& state) const {
  const ElementArrays& el = state.domain.elements;
  long smallest = 0;
  for (std::size_t e = 0; e < el.size(); ++e)
    if (el.alive[e] && el.stable_dt[e] < el.stable_dt[smallest]) smallest = static_cast<long>(e);
  if (rigid_dt_ < el.stable_dt[smallest]) return "the rigid body's elements (their step at the start)";
  return describe_element(state.domain, smallest);
}

EnergyTerms ElementForces::energies() const {
  EnergyTerms e;
  if (!domain_) return e;
  const ElementArrays& el = domain_->elements;
  e.internal = block_sum(el.size(), [&](std::size_t i) { return el.alive[i] ? el.internal_energy[i] : 0.0; }, partials_);
  // Hourglass work is dissipated: it stays booked after its element erodes.
  e.hourglass = block_sum(el.size(), [&](std::size_t i) { return el.hourglass_energy[i]; }, partials_);
  return e;
}

}  // namespace crater
