#include "fem/work_budget.hpp"

#include <omp.h>

#include "base/reductions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crater {

TargetWorkBudget::TargetWorkBudget(const Domain& domain, int projectile_body, int target_body) {
  const Body& projectile = domain.bodies.at(static_cast<std::size_t>(projectile_body));
  const Body& target = domain.bodies.at(static_cast<std::size_t>(target_body));
  first_node_ = projectile.first_node;
  last_node_ = projectile.last_node;
  first_element_ = target.first_element;
  last_element_ = target.last_element;
  // The projectile's diameter: twice its largest distance from the axis.
  const NodeArrays& nd = domain.nodes;
  double largest = 0.0;
  for (std::size_t n = first_node_; n < last_node_; ++n)
    largest = std::max(largest, nd.x[n] * nd.x[n] + nd.y[n] * nd.y[n]);
  radius_ = 2.0 * std::sqrt(largest);
  booked_.assign(4 * (last_element_ - first_element_), 0.0);
}

void TargetWorkBudget::initialize(State& state) {
  // Whatever the first pass booked (nothing at zero strain) is the start.
  const ElementArrays& el = state.domain.elements;
  for (std::size_t e = first_element_; e < last_element_; ++e) {
    double* booked = &booked_[4 * (e - first_element_)];
    booked[0] = el.hourglass_energy[e];
    booked[1] = el.viscous_work[e];
    booked[2] = el.deviatoric_work[e];
    booked[3] = el.volumetric_work[e];
  }
}

double TargetWorkBudget::nose_z(const Domain& domain) const {
  const NodeArrays& nd = domain.nodes;
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t n = first_node_; n < last_node_; ++n)
    if (nd.active[n]) lowest = std::min(lowest, nd.z[n]);
  return lowest;
}

StepFailure TargetWorkBudget::after_positions(State& state) {
  const double start = omp_get_wtime();
  const Domain& domain = state.domain;
  const ElementArrays& el = domain.elements;
  const NodeArrays& nd = domain.nodes;
  const double nose = nose_z(domain), reach = radius_ * radius_;
  const std::size_t count = last_element_ - first_element_;
  const std::size_t blocks = (count + kSumBlock - 1) / kSumBlock;
  partials_.resize(blocks);
  const long block_count = static_cast<long>(blocks);
#pragma omp parallel for schedule(static) if (block_count > 1)
  for (long b = 0; b < block_count; ++b) {
    std::array<double, 8>& sum = partials_[static_cast<std::size_t>(b)];
    sum.fill(0.0);
    const std::size_t from = first_element_ + static_cast<std::size_t>(b) * kSumBlock;
    const std::size_t to = std::min(last_element_, from + kSumBlock);
    for (std::size_t e = from; e < to; ++e) {
      double* booked = &booked_[4 * (e - first_element_)];
      const double now[4] = {el.hourglass_energy[e], el.viscous_work[e], el.deviatoric_work[e], el.volumetric_work[e]};
      if (now[0] == booked[0] && now[1] == booked[1] && now[2] == booked[2] && now[3] == booked[3]) continue;
      double cx = 0.0, cy = 0.0, cz = 0.0;
      for (int i = 0; i < 8; ++i) {
        const int n = el.connectivity[8 * e + i];
        cx += nd.x[n];
        cy += nd.y[n];
        cz += nd.z[n];
      }
      cx /= 8.0;
      cy /= 8.0;
      cz = cz / 8.0 - nose;
      const int side = cx * cx + cy * cy + cz * cz < reach ? 0 : 4;
      for (int k = 0; k < 4; ++k) {
        sum[static_cast<std::size_t>(side + k)] += now[k] - booked[k];
        booked[k] = now[k];
      }
    }
  }
  WorkShare* shares[4] = {&work_.hourglass, &work_.viscous, &work_.deviatoric, &work_.volumetric};
  for (const std::array<double, 8>& sum : partials_)
    for (int k = 0; k < 4; ++k) {
      shares[k]->near += sum[static_cast<std::size_t>(k)];
      shares[k]->far += sum[static_cast<std::size_t>(4 + k)];
    }
  time_ += omp_get_wtime() - start;
  return {};
}

}  // namespace crater
