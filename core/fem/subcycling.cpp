#include "fem/subcycling.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <variant>

namespace crater {

void ElementSubcycling::initialize(const Domain& domain, double below, double median_dt) {
  const ElementArrays& el = domain.elements;
  threshold_ = below * median_dt;
  fine_.assign(el.size(), 0);
  part_of_.assign(el.size(), -1);
  for (std::size_t p = 0; p < domain.parts.size(); ++p) {
    const Part& part = domain.parts[p];
    if (domain.bodies[static_cast<std::size_t>(part.body)].rigid) continue;  // never deforms
    for (std::size_t e = part.first_element; e < part.last_element; ++e) part_of_[e] = static_cast<int>(p);
  }
  elements_.clear();
  nodes_.clear();
}

void ElementSubcycling::classify(Domain& domain, double moved_with) {
  const ElementArrays& el = domain.elements;
  const double scale = domain.controls.time_step_scale;
  bool joined = false;
  for (std::size_t e = 0; e < el.size(); ++e) {
    if (fine_[e] || part_of_[e] < 0 || !el.alive[e] || !(scale * el.stable_dt[e] < threshold_)) continue;
    fine_[e] = 1;
    elements_.push_back(static_cast<int>(e));
    joined = true;
  }
  if (!joined) return;
  std::sort(elements_.begin(), elements_.end());
  // The new fine nodes start from their state of the cycle that ends.
  NodeArrays& nd = domain.nodes;
  std::vector<int> nodes;
  for (const int e : elements_)
    for (int k = 0; k < 8; ++k) nodes.push_back(el.connectivity[8 * static_cast<std::size_t>(e) + k]);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<double> x0[3], held[3], own[3], last_dt, velocity[3];
  std::size_t old = 0;
  for (const int i : nodes) {
    while (old < nodes_.size() && nodes_[old] < i) ++old;
    const bool kept = old < nodes_.size() && nodes_[old] == i;
    const double x[3] = {nd.x[i], nd.y[i], nd.z[i]}, v[3] = {nd.vx[i], nd.vy[i], nd.vz[i]};
    for (int c = 0; c < 3; ++c) {
      x0[c].push_back(kept ? x0_[c][old] : x[c]);
      held[c].push_back(kept ? held_[c][old] : 0.0);
      own[c].push_back(kept ? own_[c][old] : 0.0);
      velocity[c].push_back(kept ? velocity_[c][old] : v[c]);
    }
    last_dt.push_back(kept ? last_dt_[old] : moved_with);
  }
  nodes_ = std::move(nodes);
  for (int c = 0; c < 3; ++c) {
    x0_[c] = std::move(x0[c]);
    held_[c] = std::move(held[c]);
    own_[c] = std::move(own[c]);
    velocity_[c] = std::move(velocity[c]);
  }
  last_dt_ = std::move(last_dt);
  mark_nodes(domain);
}

void ElementSubcycling::mark_nodes(Domain& domain) {
  NodeArrays& nd = domain.nodes;
  nd.subcycled.assign(nd.size(), 0);
  for (const int i : nodes_) nd.subcycled[static_cast<std::size_t>(i)] = 1;
}

double ElementSubcycling::fine_step(const Domain& domain) const {
  const ElementArrays& el = domain.elements;
  double smallest = std::numeric_limits<double>::infinity();
  for (const int e : elements_)
    if (el.alive[e]) smallest = std::min(smallest, el.stable_dt[e]);
  return domain.controls.time_step_scale * smallest;
}

void ElementSubcycling::gather_fine_forces(const Domain& domain) {
  const NodeArrays& nd = domain.nodes;
  const ElementArrays& el = domain.elements;
  const long count = static_cast<long>(nodes_.size());
#pragma omp parallel for schedule(static) if (count > kParallelThreshold)
  for (long k = 0; k < count; ++k) {
    const int i = nodes_[static_cast<std::size_t>(k)];
    double f[3] = {0.0, 0.0, 0.0};
    for (int c = nd.element_offsets[i]; c < nd.element_offsets[i + 1]; ++c) {
      const int corner = nd.element_corners[c];
      if (!fine_[static_cast<std::size_t>(corner / 8)]) continue;
      f[0] += el.corner_fx[corner];
      f[1] += el.corner_fy[corner];
      f[2] += el.corner_fz[corner];
    }
    for (int c = 0; c < 3; ++c) own_[c][static_cast<std::size_t>(k)] = f[c];
  }
}

bool ElementSubcycling::update_fine_elements(Domain& domain, const std::vector<Material>& part_materials,
                                             ElementScratch& scratch, double dt, long& first_bad) {
  ElementArrays& el = domain.elements;
  first_bad = std::numeric_limits<long>::max();
  // Per part (a contiguous run of elements_), one material type for the loop.
  std::size_t from = 0;
  while (from < elements_.size()) {
    const int part = part_of_[static_cast<std::size_t>(elements_[from])];
    std::size_t to = from;
    while (to < elements_.size() && part_of_[static_cast<std::size_t>(elements_[to])] == part) ++to;
    std::visit(
        [&](const auto& material) {
          const long begin = static_cast<long>(from), end = static_cast<long>(to);
          long bad = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) reduction(min : bad) if (end - begin > kParallelThreshold)
          for (long k = begin; k < end; ++k) {
            const long e = elements_[static_cast<std::size_t>(k)];
            if (!el.alive[e]) continue;
            if (!calc_kinematics_of_element(domain, e, dt, scratch)) {
              bad = std::min(bad, e);
              continue;
            }
            update_element_at_centre(el, scratch, e, material, dt);
            bulk_viscosity_of_element(el, scratch, e, domain.controls, dt);
            stable_dt_of_element(el, scratch, e);
            calc_stress_and_viscous_hourglass_of_element(domain, e, dt, scratch);
          }
          first_bad = std::min(first_bad, bad);
        },
        part_materials[static_cast<std::size_t>(part)]);
    from = to;
  }
  element_ticks_ += static_cast<long>(elements_.size());
  return first_bad == std::numeric_limits<long>::max();
}

bool ElementSubcycling::advance(Domain& domain, const std::vector<Material>& part_materials, ElementScratch& scratch,
                                double dt, double floor_dt, std::string& message) {
  if (!any()) return true;
  NodeArrays& nd = domain.nodes;
  const long count = static_cast<long>(nodes_.size());
  // The forces of everything but the subcycled elements, at x_n, held.
  for (long k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(nodes_[static_cast<std::size_t>(k)]);
    double* f[3] = {&nd.fx[i], &nd.fy[i], &nd.fz[i]};
    const double x[3] = {nd.x[i], nd.y[i], nd.z[i]};
    for (int c = 0; c < 3; ++c) {
      held_[c][static_cast<std::size_t>(k)] = *f[c];
      x0_[c][static_cast<std::size_t>(k)] = x[c];
      *f[c] = 0.0;
    }
  }
  gather_fine_forces(domain);
  double elapsed = 0.0;
  for (;;) {
    const double step_limit = fine_step(domain);
    if (!(step_limit >= floor_dt)) {
      std::ostringstream out;
      out << "subcycled elements' step " << step_limit << " s below the floor " << floor_dt << " s";
      message = out.str();
      return false;
    }
    // Equal ticks to the end of the cycle, as many as the step allows.
    const double remaining = dt - elapsed;
    const double ticks_left = std::ceil(remaining / step_limit);
    const bool last = ticks_left <= 1.0;
    const double step = last ? remaining : remaining / ticks_left;
    long first_nan = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) reduction(min : first_nan) if (count > kParallelThreshold)
    for (long k = 0; k < count; ++k) {
      const std::size_t j = static_cast<std::size_t>(k);
      const std::size_t i = static_cast<std::size_t>(nodes_[j]);
      if (!nd.active[i]) continue;
      const double dt_velocity = 0.5 * (last_dt_[j] + step);
      if (!advance_node(nd, i, dt_velocity, step, held_[0][j] + own_[0][j], held_[1][j] + own_[1][j],
                        held_[2][j] + own_[2][j]))
        first_nan = std::min(first_nan, static_cast<long>(i));
      last_dt_[j] = step;
    }
    ++ticks_;
    if (first_nan != std::numeric_limits<long>::max()) {
      message = "NaN or infinite velocity at subcycled node " + std::to_string(first_nan);
      return false;
    }
    elapsed += step;
    if (last) {
      last_tick_ = step;
      return true;
    }
    long bad = 0;
    if (!update_fine_elements(domain, part_materials, scratch, step, bad)) {
      std::ostringstream out;
      out << "non-positive volume in subcycled element " << bad << " (volume " << domain.elements.volume[bad]
          << " m^3)";
      message = out.str();
      return false;
    }
    gather_fine_forces(domain);
  }
}

void ElementSubcycling::use_mean_velocities(Domain& domain, double dt) {
  NodeArrays& nd = domain.nodes;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(nodes_[k]);
    double* v[3] = {&nd.vx[i], &nd.vy[i], &nd.vz[i]};
    const double x[3] = {nd.x[i], nd.y[i], nd.z[i]};
    for (int c = 0; c < 3; ++c) {
      velocity_[c][k] = *v[c];
      *v[c] = dt > 0.0 ? (x[c] - x0_[c][k]) / dt : *v[c];
    }
  }
}

void ElementSubcycling::restore_velocities(Domain& domain) {
  NodeArrays& nd = domain.nodes;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(nodes_[k]);
    nd.vx[i] = velocity_[0][k];
    nd.vy[i] = velocity_[1][k];
    nd.vz[i] = velocity_[2][k];
  }
}

long ElementSubcycling::update_at_cycle_end(Domain& domain, const std::vector<Material>& part_materials,
                                            ElementScratch& scratch) {
  long bad = std::numeric_limits<long>::max();
  if (any() && last_tick_ > 0.0) update_fine_elements(domain, part_materials, scratch, last_tick_, bad);
  return bad;
}

void ElementSubcycling::persist(Archive& a, Domain& domain) {
  a(threshold_, fine_, part_of_, elements_, nodes_, x0_, held_, own_, last_dt_, velocity_, last_tick_,
    element_ticks_, ticks_);
  mark_nodes(domain);
}

}  // namespace crater
