#include "sph/sph_forces.hpp"

#include <bit>

namespace crater {

void gather_entries(const ParticleArrays& p, SphEntries& e, bool active_only) {
  const long count = static_cast<long>(e.size());
#pragma omp parallel for schedule(static) if (count > kParallelCopyThreshold)
  for (long k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (active_only && e.bound[i]) continue;
    const std::size_t a = static_cast<std::size_t>(e.source[i]);
    // A reflection in x = 0 negates x and vx and the stress components with
    // one x index (xy, zx); in y = 0 likewise y, vy, xy, yz.
    const double sx = (e.mirror[i] & kMirrorX) ? -1.0 : 1.0;
    const double sy = (e.mirror[i] & kMirrorY) ? -1.0 : 1.0;
    e.x[i] = sx * p.x[a];
    e.y[i] = sy * p.y[a];
    e.z[i] = p.z[a];
    e.vx[i] = sx * p.vx[a];
    e.vy[i] = sy * p.vy[a];
    e.vz[i] = p.vz[a];
    e.mass[i] = p.mass[a];
    e.density[i] = p.density[a];
    e.volume[i] = p.mass[a] / p.density[a];
    e.h[i] = p.h[a];
    e.sound_speed[i] = p.sound_speed[a];
    const double inv = 1.0 / (p.density[a] * p.density[a]);
    e.stress_over_rho2[0][i] = p.stress[0][a] * inv;
    e.stress_over_rho2[1][i] = p.stress[1][a] * inv;
    e.stress_over_rho2[2][i] = p.stress[2][a] * inv;
    e.stress_over_rho2[3][i] = sx * sy * p.stress[3][a] * inv;
    e.stress_over_rho2[4][i] = sy * p.stress[4][a] * inv;
    e.stress_over_rho2[5][i] = sx * p.stress[5][a] * inv;
  }
}

namespace {

// Entry ranges of about equal pair counts (the lists' offsets are their
// prefix sums): a function of the lists alone, not of the thread count.
void cut_into_parts(const NeighbourLists& lists, std::size_t count, int (&first)[BoundForceSums::kParts + 1]) {
  constexpr int parts = BoundForceSums::kParts;
  const long pairs = lists.offsets[count];
  first[0] = 0;
  for (int q = 1; q < parts; ++q) {
    const long target = pairs * q / parts;
    const auto at = std::lower_bound(lists.offsets.begin(), lists.offsets.begin() + static_cast<long>(count), target);
    first[q] = std::max(first[q - 1], static_cast<int>(at - lists.offsets.begin()));
  }
  first[parts] = static_cast<int>(count);
}

// One active entry's pair forces; its partners' bound share goes into
// column `part` of bound.sums.
void add_active_pair_forces(SphEntries& e, const NeighbourLists& lists, const SphControls& controls,
                            BoundForceSums& bound, int part, std::size_t i, ParticleArrays& p) {
  std::array<double, 4>* column = bound.sums.data() + static_cast<std::size_t>(part) * bound.rows;
  double si[6];
  sph_detail::gather_stress_over_rho2(e, i, si);
  const double mi = e.mass[i];
  double ax = 0.0, ay = 0.0, az = 0.0, power = 0.0;
  sph_detail::for_each_pair_batch(e, lists, i, [&](const sph_detail::PairBatch& q) __attribute__((always_inline)) {
    Lanes minus_mu;
    const Lanes pi = sph_detail::monaghan_viscosity(e, i, q, controls, minus_mu);
    const sph_detail::TractionLanes t = sph_detail::pair_traction(si, e, q, pi);
    const auto [wx, wy, wz] = sph_detail::relative_velocity(e, i, q);
    const Lanes mj = sph_detail::gather_lanes(e.mass, q.j);
    const Lanes fx = mj * t.x, fy = mj * t.y, fz = mj * t.z;
    const Lanes dot = wx * t.x + wy * t.y + wz * t.z;
    const Lanes work = mj * dot;
    // The partner's side of the pair: −t (each factor exactly negated from
    // its side), and for its image across a plane the reflection of that,
    // so the component normal to each mirror plane keeps its sign. The
    // velocity difference is negated too, so the power is m_i·dot.
    Lanes sx, sy;
    for (int l = 0; l < kLanes; ++l) {
      const std::uint8_t mirror = e.mirror[static_cast<std::size_t>(q.j[l])];
      sx[l] = (mirror & kMirrorX) ? 1.0 : -1.0;
      sy[l] = (mirror & kMirrorY) ? 1.0 : -1.0;
    }
    const Lanes bx = sx * (mi * t.x), by = sy * (mi * t.y), bz = -(mi * t.z), bw = mi * dot;
    unsigned bound_lanes = 0;
    for (int l = 0; l < kLanes; ++l) {
      if (!q.inside[l]) continue;
      ax += fx[l];
      ay += fy[l];
      az += fz[l];
      power += work[l];
      bound_lanes |= static_cast<unsigned>(e.bound[static_cast<std::size_t>(q.j[l])]) << l;
    }
    // The bound partners' lanes, one by one: a loop over the set bits
    // rather than a branch per lane on the (unpredictable) partner kind.
    for (; bound_lanes != 0; bound_lanes &= bound_lanes - 1) {
      const int l = std::countr_zero(bound_lanes);
      const std::size_t row = static_cast<std::size_t>(bound.row[static_cast<std::size_t>(q.j[l])]);
      std::array<double, 4>& sum = column[row];
      sum[0] += bx[l];
      sum[1] += by[l];
      sum[2] += bz[l];
      sum[3] += bw[l];
    }
  });
  e.energy_rate[i] = 0.5 * power;
  const std::size_t a = static_cast<std::size_t>(e.source[i]);
  p.fx[a] += mi * ax;
  p.fy[a] += mi * ay;
  p.fz[a] += mi * az;
}

}  // namespace

void calc_pair_forces(SphEntries& e, const NeighbourLists& lists, const SphControls& controls,
                      BoundForceSums& bound, ParticleArrays& p) {
  constexpr int parts = BoundForceSums::kParts;
  const std::size_t count = e.size();
  int first[parts + 1];
  cut_into_parts(lists, count, first);
  // Grown with zeros; each pass leaves every row it used zero again.
  if (bound.rows < count) {
    bound.rows = 2 * count;
    bound.sums.assign(bound.rows * parts, {0.0, 0.0, 0.0, 0.0});
  }
  const bool parallel = static_cast<long>(count) > kParallelThreshold;
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (int part = 0; part < parts; ++part)
    for (int k = first[part]; k < first[part + 1]; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      e.energy_rate[i] = 0.0;
      if (!e.real[i] || e.bound[i] || lists.begin(i) == lists.end(i)) continue;
      add_active_pair_forces(e, lists, controls, bound, part, i, p);
    }
  // The bound entries' forces: the parts' sums in part order.
  const long rows = static_cast<long>(count);
#pragma omp parallel for schedule(static) if (parallel)
  for (long k = 0; k < rows; ++k) {
    const std::size_t r = static_cast<std::size_t>(k);
    if (!e.real[r] || !e.bound[r]) continue;
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    for (int part = 0; part < parts; ++part) {
      std::array<double, 4>& column = bound.sums[static_cast<std::size_t>(part) * bound.rows + r];
      for (int c = 0; c < 4; ++c) sum[c] += column[c];
      column = {0.0, 0.0, 0.0, 0.0};
    }
    const std::size_t b = static_cast<std::size_t>(e.source[r]);
    const double mb = e.mass[r];
    p.fx[b] += mb * sum[0];
    p.fy[b] += mb * sum[1];
    p.fz[b] += mb * sum[2];
    e.energy_rate[r] = 0.5 * sum[3];
  }
}

}  // namespace crater
