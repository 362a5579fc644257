#include "solver/solver.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "base/reductions.hpp"

namespace crater {

void Solver::add(std::unique_ptr<Package> package) { packages_.push_back(std::move(package)); }

double Solver::vote(StepFailure& failure, const Package*& limiting) {
  double dt = std::numeric_limits<double>::infinity();
  limiting = nullptr;
  for (auto& package : packages_) {
    const double allowed = package->stable_dt(state_, failure);
    if (failure.failed) return dt;
    if (allowed < dt) limiting = package.get();
    dt = std::min(dt, allowed);
  }
  return dt;
}

void Solver::initialize() {
  for (auto& package : packages_) package->initialize(state_);
  StepFailure ignored;  // a bad initial mesh shows at the first cycle
  const Package* limiting = nullptr;
  dt_ = vote(ignored, limiting);
  Clock& clock = state_.clock;
  clock.initial_dt = clock.previous_dt = dt_;
}

long Solver::integrate_nodes(double dt_velocity, double dt_position) {
  const double start = omp_get_wtime();
  NodeArrays& n = state_.domain.nodes;
  const long count = static_cast<long>(n.size());
  long first_bad = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (count > kParallelThreshold)
  for (long i = 0; i < count; ++i) {
    if (!n.active[i] || n.subcycled[i]) continue;  // a subcycled node keeps its force for its package
    // A held component keeps its prescribed value (zero on symmetry planes).
    if (!advance_node(n, static_cast<std::size_t>(i), dt_velocity, dt_position, n.fx[i], n.fy[i], n.fz[i]))
      first_bad = std::min(first_bad, i);
    n.fx[i] = n.fy[i] = n.fz[i] = 0.0;
  }
  time_nodes_ += omp_get_wtime() - start;
  return first_bad;
}

std::string Solver::where() const {
  std::ostringstream out;
  out << " at cycle " << state_.clock.cycle << ", t = " << state_.clock.time << " s";
  return out.str();
}

StepFailure Solver::step() {
  Clock& clock = state_.clock;
  clock.dt = dt_;
  clock.dt_velocity = 0.5 * (clock.previous_dt + dt_);
  for (auto& package : packages_) package->add_forces(state_);
  const long bad_node = integrate_nodes(clock.dt_velocity, clock.dt);
  StepFailure failure;
  for (auto& package : packages_) {
    StepFailure f = package->after_velocity(state_);
    if (f.failed && !failure.failed) failure = std::move(f);
  }
  clock.time += clock.dt;
  ++clock.cycle;
  // Messages are built only on failure: no allocation in a good cycle.
  if (bad_node != std::numeric_limits<long>::max())
    return StepFailure::because("NaN or infinite velocity at node " + std::to_string(bad_node) + where());
  if (failure.failed) return StepFailure::because(failure.message + where());
  for (auto& package : packages_) {
    failure = package->after_positions(state_);
    if (failure.failed) return StepFailure::because(failure.message + where());
  }
  const Package* limiting = nullptr;
  const double next = vote(failure, limiting);
  if (failure.failed) return StepFailure::because(failure.message + where());
  clock.previous_dt = dt_;
  dt_ = next;
  if (!(dt_ >= min_dt_fraction_ * clock.initial_dt)) {
    std::ostringstream msg;
    msg << "time step " << dt_ << " s below the floor " << min_dt_fraction_ * clock.initial_dt << " s ("
        << min_dt_fraction_ << " of the first step), set by "
        << (limiting ? limiting->describe_limit(state_) : std::string("no package")) << where();
    return StepFailure::because(msg.str());
  }
  return {};
}

void Solver::persist(Archive& a) {
  a(state_.clock, dt_, time_nodes_);
  crater::persist(a, state_.domain);
  for (auto& package : packages_) package->persist(a);
}

EnergyTerms Solver::energies() {
  const NodeArrays& nd = state_.domain.nodes;
  EnergyTerms sum;
  sum.kinetic = block_sum(nd.size(), [&](std::size_t i) {
    return nd.active[i] ? 0.5 * nd.mass[i] * (nd.vx[i] * nd.vx[i] + nd.vy[i] * nd.vy[i] + nd.vz[i] * nd.vz[i]) : 0.0;
  }, partials_);
  for (const auto& package : packages_) sum += package->energies();
  return sum;
}

std::vector<PhaseTime> Solver::timers() const {
  std::vector<PhaseTime> sums{{"nodes", time_nodes_}};
  std::vector<PhaseTime> own;
  for (const auto& package : packages_) {
    own.clear();
    package->timers(own);
    for (const PhaseTime& t : own) {
      bool found = false;
      for (PhaseTime& s : sums)
        if (s.name == t.name) {
          s.seconds += t.seconds;
          found = true;
        }
      if (!found) sums.push_back(t);
    }
  }
  return sums;
}

}  // namespace crater
