#pragma once
// The SPH sums of one cycle (DESIGN §3.6), symmetric formulation
// (h_ij = (h_i + h_j)/2 for every pair), stress positive in tension:
//
//   momentum    dv_i/dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij
//   velocity gradient  L_i = Σ_j (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij
//   continuity  dρ_i/dt = −ρ_i tr L_i  (ρ_i ← ρ_i exp(−Δt tr L_i))
//   energy      de_i/dt = ½ Σ_j m_j (v_j − v_i)·(σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij
//   smoothing length  dh_i/dt = ⅓ h_i tr L_i, h ∈ [0.2, 2] h0
//
// with ∇_i W_ij = W'(r) (x_i − x_j)/r pointing from i towards j (W' < 0).
// Pure pressure σ = −P I gives dv_i/dt = −Σ m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij)
// ∇_i W_ij: compressed particles repel, particles in tension attract.
// The energy equation is the momentum equation's own pair work split half
// to each partner, so Σ m_i de_i/dt = −d(kinetic)/dt exactly in the
// time-continuous limit: kinetic + internal is conserved.
//
// Monaghan artificial viscosity, only for approaching pairs (v_ij·x_ij < 0):
//   μ_ij = h_ij v_ij·x_ij / (r² + ε h_ij²),  Π_ij = (−α c̄_ij μ_ij + β μ_ij²)/ρ̄_ij.
//
// Only active particles have neighbour lists (their pairs with each other
// stored in both directions, their pairs with bound particles once). An
// active particle's sums loop over its own list in list order: no scatter,
// no atomics, bitwise the same on any thread count. A pair evaluated from
// either side yields exactly negated terms (every factor is symmetric or
// exactly negated), so the pair forces are equal and opposite up to the
// final multiplication by m_i; that is how a bound particle's forces are
// summed, from its active partners' terms (BoundForceSums).
#include <array>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "base/lanes.hpp"
#include "base/tensor.hpp"
#include "materials/material_point.hpp"
#include "base/reductions.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"
#include "state/symmetry_planes.hpp"

namespace crater {

struct SphControls {
  double alpha = 1.0;     // Monaghan viscosity, linear term
  double beta = 2.0;      // Monaghan viscosity, quadratic term
  double epsilon = 0.01;  // ε h² keeps μ_ij finite for coincident particles
  // Stable step Δt_i = courant · h_i / (c_i + |v_i| + 1.2 β max_j |μ_ij|)
  // (see SphSystem::update_state for the reasoning).
  double courant = 0.3;
  double h_min_ratio = 0.2, h_max_ratio = 2.0;  // h clamped to [0.2, 2] h0 (LS-DYNA)
  // Neighbours are searched at (1 + skin)(h_i + h_j) so that the lists
  // built before the smoothing-length update still cover every pair after
  // it; h may change by at most this fraction per step.
  double search_skin = 0.05;
  SymmetryPlanes symmetry;  // mirror images of particles near them
};

// Loops that only copy a few numbers per point (gathers, the leapfrog
// update, energy booking) go parallel only from this size: below it a
// parallel region costs more than the loop, and far more on shared cores.
inline constexpr long kParallelCopyThreshold = 16 * kParallelThreshold;

// Mirror-image bits of an entry.
inline constexpr std::uint8_t kMirrorX = 1, kMirrorY = 2;

// The quadratic viscosity's signal speed in the particle step, 1.2 β μ
// (Monaghan's factor; see SphSystem for the reasoning).
inline constexpr double kMonaghanSignalFactor = 1.2;

// The points the SPH sums run over, in cell order: active particles, the
// bound particles near them, and mirror images of both at symmetry planes.
struct SphEntries {
  std::vector<int> source;            // particle index
  std::vector<std::uint8_t> mirror;   // kMirrorX | kMirrorY; 0 for the particle itself
  std::vector<std::uint8_t> bound;    // 1 when the source particle is bound
  std::vector<std::uint8_t> real;     // 1 when mirror == 0 (gets a list and the results)
  std::vector<double> x, y, z, vx, vy, vz, mass, density, volume, h, sound_speed;  // volume = m/ρ
  std::vector<double> stress_over_rho2[6];  // σ/ρ², Pa/(kg/m^3)^2
  std::vector<double> energy_rate;          // W/kg, de_i/dt from the last calc_pair_forces
  std::vector<double> scratch;              // per entry, for deterministic sums
  std::size_t size() const { return source.size(); }
};

// Copies the particle fields into the entries (positions, velocities and
// stresses reflected for mirror images); with active_only, only the entries
// of active particles and their images.
void gather_entries(const ParticleArrays& particles, SphEntries& entries, bool active_only = false);

// The bound particles' side of the pair forces, summed from the active
// side. Only active entries have lists; a bound entry's terms are its active
// partners' terms negated (reflected for a partner's image), so the active
// pass adds them up for it instead of evaluating every pair again from the
// bound side. Deterministic on any thread count: the active entries are cut
// into kParts fixed ranges of about equal pair counts, each range summed in
// entry order into its own column of `sums`, and the columns added in range
// order.
struct BoundForceSums {
  static constexpr int kParts = 8;
  // Per entry: for a bound one the real entry its pairs feed (itself, or
  // its source's real entry for an image); the entry count for an active
  // one. Set by the search.
  std::vector<int> row;
  // kParts columns of `rows` rows each: f/m_b (m_b·Σ comes after) and the
  // pair power. Zero between passes.
  std::vector<std::array<double, 4>> sums;
  std::size_t rows = 0;
};

// f_i += m_i dv_i/dt for every real entry: the active ones from their lists,
// the bound ones from their active partners' terms (BoundForceSums); and
// energy_rate_i = de_i/dt with the same pair terms and the current
// velocities (v_{n−1/2}).
void calc_pair_forces(SphEntries& entries, const NeighbourLists& lists, const SphControls& controls,
                      BoundForceSums& bound, ParticleArrays& particles);

struct SphStateResult {
  double stable_dt = std::numeric_limits<double>::infinity();  // s, already × courant
  long first_bad_particle = -1;  // lowest particle index with a non-finite or non-positive state
  std::string message;           // set when the neighbour grid refused the particle spread
  bool ok() const { return first_bad_particle < 0 && message.empty(); }
};

namespace sph_detail {

// The pair loops run over kLanes neighbours of one entry at a time (SIMD
// across neighbours, base/lanes.hpp): each lane does exactly the arithmetic
// of one pair, and the sums take the lanes one by one in list order, so the
// results are bitwise those of a pair-by-pair loop. A list's last batch is
// padded with copies of its last neighbour, masked out of the sums.
struct PairBatch {
  int j[kLanes];           // neighbour entry per lane
  bool inside[kLanes];     // within the support 2h_ij (and not padding)
  Lanes dx, dy, dz, r2, hij, gx, gy, gz;  // x_i − x_j, r², h_ij, ∇_i W_ij
};

// One field of the batch's neighbours, built in registers.
inline Lanes gather_lanes(const std::vector<double>& values, const int (&j)[kLanes]) {
  Lanes v;
  for (int l = 0; l < kLanes; ++l) v[l] = values[static_cast<std::size_t>(j[l])];
  return v;
}

// sph_kernel::gradient_factor_pair on lanes: the same expressions, both
// branches evaluated and the scalar function's choice taken per lane.
inline Lanes gradient_factor_pair(Lanes r2, Lanes h) {
  const Lanes r = lane_sqrt(r2);
  const Lanes inv = 1.0 / (r * h);
  const Lanes inverse_h = r * inv;
  const Lanes q = r * inverse_h;
  const Lanes h2 = inverse_h * inverse_h;
  const Lanes norm = h2 * h2 * inverse_h * std::numbers::inv_pi;
  const Lanes inner = norm * (-3.0 + 2.25 * q);
  const Lanes t = 2.0 - q;
  const Lanes outer = -0.75 * norm * t * t * (h * h * inv);
  const Lanes at_zero = -3.0 * std::numbers::inv_pi / (h * h * h * h * h);
  return r > 0.0 ? (q < 1.0 ? inner : outer) : at_zero;
}

// Visits the neighbours of entry i in list order, kLanes at a time.
template <class Visit>
inline void for_each_pair_batch(const SphEntries& e, const NeighbourLists& lists, std::size_t i, Visit&& visit) {
  const double xi = e.x[i], yi = e.y[i], zi = e.z[i], hi = e.h[i];
  const int first = lists.begin(i), last = lists.end(i);
  for (int n = first; n < last; n += kLanes) {
    PairBatch q;
    for (int l = 0; l < kLanes; ++l) q.j[l] = lists.neighbours[std::min(n + l, last - 1)];
    q.dx = xi - gather_lanes(e.x, q.j);
    q.dy = yi - gather_lanes(e.y, q.j);
    q.dz = zi - gather_lanes(e.z, q.j);
    q.r2 = q.dx * q.dx + q.dy * q.dy + q.dz * q.dz;
    q.hij = 0.5 * (hi + gather_lanes(e.h, q.j));
    bool any = false;
    for (int l = 0; l < kLanes; ++l) {
      q.inside[l] = n + l < last && !(q.r2[l] >= 4.0 * q.hij[l] * q.hij[l]);
      any = any || q.inside[l];
    }
    if (!any) continue;
    const Lanes f = gradient_factor_pair(q.r2, q.hij);
    q.gx = f * q.dx;
    q.gy = f * q.dy;
    q.gz = f * q.dz;
    visit(q);
  }
}

// The neighbours' velocities v_j − v_i.
struct RelativeVelocity {
  Lanes wx, wy, wz;
};
inline RelativeVelocity relative_velocity(const SphEntries& e, std::size_t i, const PairBatch& q) {
  return {gather_lanes(e.vx, q.j) - e.vx[i], gather_lanes(e.vy, q.j) - e.vy[i], gather_lanes(e.vz, q.j) - e.vz[i]};
}

// Monaghan's Π_ij, zero unless the pair approaches (v_ij·x_ij < 0);
// minus_mu gets −μ_ij ≥ 0 then (0 otherwise), for the step's signal speed.
// v_ij·x_ij is formed as the scalar form did, (v_i − v_j)·x_ij.
inline Lanes monaghan_viscosity(const SphEntries& e, std::size_t i, const PairBatch& q,
                                const SphControls& controls, Lanes& minus_mu) {
  const Lanes approach = (e.vx[i] - gather_lanes(e.vx, q.j)) * q.dx + (e.vy[i] - gather_lanes(e.vy, q.j)) * q.dy +
                         (e.vz[i] - gather_lanes(e.vz, q.j)) * q.dz;
  const Lanes mu = q.hij * approach / (q.r2 + controls.epsilon * q.hij * q.hij);
  const Lanes pi = 2.0 * (-controls.alpha * 0.5 * (e.sound_speed[i] + gather_lanes(e.sound_speed, q.j)) * mu +
                          controls.beta * mu * mu) /
                   (e.density[i] + gather_lanes(e.density, q.j));
  const Lanes zero = lanes_of(0.0);
  minus_mu = approach < 0.0 ? -mu : zero;
  return approach < 0.0 ? pi : zero;
}

struct TractionLanes {
  Lanes x, y, z;
};
// The pair's traction (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I)·∇_i W_ij; si is σ_i/ρ_i².
inline TractionLanes pair_traction(const double (&si)[6], const SphEntries& e, const PairBatch& q, Lanes pi) {
  const Lanes a0 = si[0] + gather_lanes(e.stress_over_rho2[0], q.j) - pi;
  const Lanes a1 = si[1] + gather_lanes(e.stress_over_rho2[1], q.j) - pi;
  const Lanes a2 = si[2] + gather_lanes(e.stress_over_rho2[2], q.j) - pi;
  const Lanes a3 = si[3] + gather_lanes(e.stress_over_rho2[3], q.j);
  const Lanes a4 = si[4] + gather_lanes(e.stress_over_rho2[4], q.j);
  const Lanes a5 = si[5] + gather_lanes(e.stress_over_rho2[5], q.j);
  return {a0 * q.gx + a3 * q.gy + a5 * q.gz, a3 * q.gx + a1 * q.gy + a4 * q.gz, a5 * q.gx + a4 * q.gy + a2 * q.gz};
}

inline void gather_stress_over_rho2(const SphEntries& e, std::size_t i, double (&si)[6]) {
  for (int c = 0; c < 6; ++c) si[c] = e.stress_over_rho2[c][i];
}

struct PairSums {
  double l[3][3] = {};         // velocity gradient
  double energy_rate = 0.0;    // W/kg
  // W/kg of this particle's mass: the bound partners' half of the pair work
  // (see calc_state_for_particles).
  double bound_energy_rate = 0.0;
  double max_mu = 0.0;         // m/s, largest |μ_ij| over approaching pairs
};

inline PairSums sum_pairs(const SphEntries& e, const NeighbourLists& lists, std::size_t i,
                          const SphControls& controls) {
  PairSums s;
  double si[6];
  gather_stress_over_rho2(e, i, si);
  // Inlined by force: GCC stops inlining this visitor as it grows (one call
  // per batch, the lanes through memory), and the loop then takes half as
  // long again.
  for_each_pair_batch(e, lists, i, [&](const PairBatch& q) __attribute__((always_inline)) {
    const auto [wx, wy, wz] = relative_velocity(e, i, q);  // v_j − v_i
    const Lanes mj = gather_lanes(e.mass, q.j);
    Lanes minus_mu;
    const Lanes pi = monaghan_viscosity(e, i, q, controls, minus_mu);
    const TractionLanes a = pair_traction(si, e, q, pi);
    const Lanes power = 0.5 * mj * (wx * a.x + wy * a.y + wz * a.z);
    Lanes partner_bound;
    for (int k = 0; k < kLanes; ++k) partner_bound[k] = e.bound[static_cast<std::size_t>(q.j[k])];
    const Lanes bound_power = power * partner_bound;  // exactly power or 0
    const Lanes vj = gather_lanes(e.volume, q.j);
    const Lanes vwx = vj * wx, vwy = vj * wy, vwz = vj * wz;
    const Lanes l[3][3] = {{vwx * q.gx, vwx * q.gy, vwx * q.gz},
                           {vwy * q.gx, vwy * q.gy, vwy * q.gz},
                           {vwz * q.gx, vwz * q.gy, vwz * q.gz}};
    for (int k = 0; k < kLanes; ++k) {
      if (!q.inside[k]) continue;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) s.l[r][c] += l[r][c][k];
      s.max_mu = std::max(s.max_mu, minus_mu[k]);
      s.energy_rate += power[k];
      s.bound_energy_rate += bound_power[k];
    }
  });
  return s;
}

}  // namespace sph_detail

// The state update of every active particle from the velocities v_{n+1/2}
// at the positions x_{n+1}: continuity density, smoothing length, Jaumann
// rotation and the material update with D·Δt (the same update the elements
// use), internal energy. The bound particles' half of the pair work with
// active partners goes into entries.scratch (J) of those partners, for the
// coupling energy: a pair evaluated from either side gives exactly negated
// traction and velocity difference, so bound j's term m_j·½ m_a (v_a −
// v_j)·A·∇_j W equals active a's own term for j times m_a (bound particles
// have no lists of their own).
// Returns the smallest particle stable step.
//
// Energy timing: the leapfrog kinetic energy changes by Δt_v F_n·v̄ with
// v̄ = ½(v_{n−1/2} + v_{n+1/2}), so the matching internal energy is
// booked in two halves, ½Δt_v de/dt with v_{n−1/2} (from the pair forces,
// applied by integrate_active) and ½Δt_v de/dt with v_{n+1/2} (here, with
// σ_n and ρ_n, before the stress update). Booking it all with v_{n+1/2}
// would lose ½Δt² Σ|F|²/m every step (a steady drain of total energy).
// energy_dt is that ½Δt_v.
template <class MaterialModel>
SphStateResult calc_state_for_particles(SphEntries& entries, const NeighbourLists& lists,
                                        const SphControls& controls, ParticleArrays& p,
                                        const MaterialModel& material, double dt,
                                        double energy_dt) {
  const long count = static_cast<long>(entries.size());
  double min_dt = std::numeric_limits<double>::infinity();
  long first_bad = std::numeric_limits<long>::max();
  const double h_step = controls.search_skin;

#pragma omp parallel for schedule(dynamic, 64) reduction(min : min_dt, first_bad) if (count > kParallelThreshold)
  for (long k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    entries.scratch[i] = 0.0;
    if (!entries.real[i] || lists.begin(i) == lists.end(i)) {
      if (entries.real[i] && !entries.bound[i]) {
        // An isolated active particle: no SPH sums, its state stays.
        const std::size_t a = static_cast<std::size_t>(entries.source[i]);
        const double speed = std::sqrt(p.vx[a] * p.vx[a] + p.vy[a] * p.vy[a] + p.vz[a] * p.vz[a]);
        min_dt = std::min(min_dt, controls.courant * p.h[a] / (p.sound_speed[a] + speed));
      }
      continue;
    }
    if (entries.bound[i]) continue;  // its share is booked by its active partners, below
    const sph_detail::PairSums s = sph_detail::sum_pairs(entries, lists, i, controls);
    entries.scratch[i] = energy_dt * entries.mass[i] * s.bound_energy_rate;
    const std::size_t a = static_cast<std::size_t>(entries.source[i]);
    // Kinematics.
    double d[6], w[3];
    split_velocity_gradient(s.l, 1.0, d, w);
    // Continuity as dρ/dt = −ρ ∇·v with the divergence of the velocity
    // gradient the material sees, integrated exactly over the step for a
    // constant ∇·v: the density stays positive and the volume change agrees
    // with the strain the material is given. The mass-weighted form
    // dρ_i/dt = Σ m_j v_ij·∇W does not scale with ρ_i: a particle leaving
    // neighbours denser than itself was taken through zero (a spalled
    // fragment of Hanchak's slab, ρ = −0.3 kg/m³; SphForces.ADensity…).
    const double density = p.density[a] * std::exp(-dt * (d[0] + d[1] + d[2]));
    // Smoothing length: dh/dt = h tr(L)/3, at most ±skin per step (the
    // lists' margin), within [h_min, h_max]·h0.
    const double relative = std::clamp(dt * (d[0] + d[1] + d[2]) / 3.0, -h_step, h_step);
    const double h = std::clamp(p.h[a] * (1.0 + relative), controls.h_min_ratio * p.h0[a],
                                controls.h_max_ratio * p.h0[a]);

    PointState state;
    for (int c = 0; c < 6; ++c) state.stress[c] = p.stress[c][a];
    load_history(p, a, state);
    PointResponse response;
    rotate_and_update(material, state, d, w, dt, density, response);

    store_point(p, a, state, response);
    p.density[a] = density;
    p.h[a] = h;
    p.internal_energy[a] += energy_dt * p.mass[a] * s.energy_rate;

    const double speed = std::sqrt(p.vx[a] * p.vx[a] + p.vy[a] * p.vy[a] + p.vz[a] * p.vz[a]);
    const double signal = response.sound_speed + speed + kMonaghanSignalFactor * controls.beta * s.max_mu;
    const double stable = controls.courant * h / signal;
    min_dt = std::min(min_dt, stable);
    const double check = density + h + state.stress[0] + state.stress[1] + state.stress[2] +
                         state.stress[3] + state.stress[4] + state.stress[5] + stable;
    if (!(density > 0.0) || !std::isfinite(check)) first_bad = std::min(first_bad, static_cast<long>(a));
  }
  SphStateResult result;
  result.stable_dt = min_dt;
  if (first_bad != std::numeric_limits<long>::max()) result.first_bad_particle = first_bad;
  return result;
}

}  // namespace crater
