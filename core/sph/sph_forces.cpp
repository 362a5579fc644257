#include "sph/sph_forces.hpp"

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

void calc_pair_forces(SphEntries& e, const NeighbourLists& lists,
                      const SphControls& controls, ParticleArrays& p) {
  const long count = static_cast<long>(e.size());
#pragma omp parallel for schedule(dynamic, 64) if (count > kParallelThreshold)
  for (long k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    e.energy_rate[i] = 0.0;
    if (!e.real[i] || lists.begin(i) == lists.end(i)) continue;
    double si[6];
    sph_detail::gather_stress_over_rho2(e, i, si);
    double ax = 0.0, ay = 0.0, az = 0.0, power = 0.0;
    sph_detail::for_each_pair_batch(e, lists, i, [&](const sph_detail::PairBatch& q) {
      Lanes minus_mu;
      const Lanes pi = sph_detail::monaghan_viscosity(e, i, q, controls, minus_mu);
      const sph_detail::TractionLanes t = sph_detail::pair_traction(si, e, q, pi);
      const auto [wx, wy, wz] = sph_detail::relative_velocity(e, i, q);
      const Lanes mj = sph_detail::gather_lanes(e.mass, q.j);
      const Lanes fx = mj * t.x, fy = mj * t.y, fz = mj * t.z;
      const Lanes work = mj * (wx * t.x + wy * t.y + wz * t.z);
      for (int l = 0; l < kLanes; ++l) {
        if (!q.inside[l]) continue;
        ax += fx[l];
        ay += fy[l];
        az += fz[l];
        power += work[l];
      }
    });
    e.energy_rate[i] = 0.5 * power;
    const std::size_t a = static_cast<std::size_t>(e.source[i]);
    const double mi = e.mass[i];
    p.fx[a] += mi * ax;
    p.fy[a] += mi * ay;
    p.fz[a] += mi * az;
  }
}

}  // namespace crater
