#pragma once
// The SPH particle system of a target (DESIGN §3.6, §3.7): what the
// solver's central-difference cycle calls. One material for all particles
// (the target's), visited once per call.
//
// Per cycle, in this order (t_n → t_{n+1}):
//   1. add_pair_forces()          SPH pair forces from σ_n at x_n into fx, fy, fz of the
//                                 active particles and of the bound participants
//                                 (the active particles' neighbour lists of the last
//                                 update_state; a bound particle's forces are summed
//                                 from its active partners' pair terms).
//   2. the coupling code reads fx, fy, fz of bound_participants() and passes
//      each to its element's nodes (1/8 each) before the node update; contact
//      forces on active particles may be added to fx, fy, fz here too.
//   3. integrate_active(dt_velocity, dt_position)
//                                 v_{n+1/2} = v_{n−1/2} + Δt_v f/m, x_{n+1} = x_n + Δt_x v,
//                                 then zeroes fx, fy, fz of active and bound participants.
//   4. node update, element pass, erosion: converted elements fill their
//      particle's arrays and call activate(p); the coupling code writes the
//      bound particles (centroid x_{n+1}, mean nodal v_{n+1/2}, density,
//      stress, h). Only bound particles within reach of active ones matter:
//      within_reach_of_active(x, y, z, h) says which (a box test), the
//      others may be skipped but must keep state == bound.
//   5. update_state(Δt_x, material) neighbour search at x_{n+1}; from v_{n+1/2}: velocity
//                                 gradient, density, h, stress, internal energy of the
//                                 active particles; returns the particle stable step.
// With no active particle every call returns at O(1) cost.
//
// Stable step. Δt_i = C h_i / (c_i + |v_i| + 1.2 β max_j μ_ij), C = 0.3, the
// minimum over active particles (already including C: the solver must not
// multiply it by its element scale again). C = 0.3 on h is Monaghan's
// value; it is 0.36 on the particle spacing (h = 1.2 Δ), tighter than the
// elements' 0.9 because the SPH stencil couples particles up to 2h = 2.4 Δ
// apart. |v| is LS-DYNA's choice (conservative for fast ejecta). The
// quadratic viscosity acts like the elements' Q1 term, a signal speed
// ~β μ, so it enters like the element's bulk-viscosity Q (1.2 is Monaghan's
// factor). The linear term is a damping of rate ~α c/h, stable for
// Δt < 2h/(α c · O(1)), which C = 0.3 already satisfies for α up to ~5, so
// it needs no term of its own (Monaghan's 1.2 α c would halve the step for
// nothing).
//
// Locality. DESIGN asks for a periodic reordering of the particle arrays;
// the arrays are not permuted, because particle index = element index is
// what the coupling code relies on (particle ↔ element both ways). Instead
// every neighbour search gathers the participating particles (and mirror
// images) into SphEntries in cell order, and all pair loops run over those
// compact, cell-ordered arrays: the same locality at the cost of one gather
// per call, with no mapping to keep.
//
// Energy. Kinetic energy of the active particles + their internal energy +
// coupling_energy() (the bound side's share of the interface pair work) is
// conserved by the SPH part; see sph_forces.hpp for the booking.
#include <cstddef>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <omp.h>

#include "base/archive.hpp"
#include "materials/material.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"
#include "sph/reach_map.hpp"
#include "sph/sph_forces.hpp"

namespace crater {

class SphSystem {
 public:
  // `count` particles, all inactive (normally one per target element).
  explicit SphSystem(std::size_t count, SphControls controls = {});

  ParticleArrays& particles() { return particles_; }
  const ParticleArrays& particles() const { return particles_; }
  const SphControls& controls() const { return controls_; }

  // Marks a particle whose arrays are filled as active. Activate between
  // integrate_active and update_state (step 4): it joins the sums at the
  // next neighbour search. Activating an active particle does nothing.
  void activate(std::size_t particle);

  std::size_t active_count() const { return active_.size(); }
  // Whether a bound particle at (x, y, z) with smoothing length h can be a
  // neighbour of an active particle (or of its mirror image) at the next
  // update_state: inside the active particles' bounding box grown by the
  // pair reach (1 + skin)(h_max + h). Valid after integrate_active and
  // the activations of the cycle; false while nothing is active. O(1).
  bool within_reach_of_active(double x, double y, double z, double h) const {
    if (active_.empty()) return false;
    const double reach = (active_h_max_ + h) * (1.0 + controls_.search_skin);
    return x > active_lo_[0] - reach && x < active_hi_[0] + reach && y > active_lo_[1] - reach &&
           y < active_hi_[1] + reach && z > active_lo_[2] - reach && z < active_hi_[2] + reach;
  }
  // The state of a particle whose update went non-finite or non-positive:
  // the diagnostic a failed run reports (density, h, pressure, speed, where).
  std::string describe_bad_particle(long particle) const;
  // Active particles in activation order.
  const std::vector<int>& active_particles() const { return active_; }
  // Bound particles within reach of an active one at the last update_state:
  // the ones that receive pair forces.
  const std::vector<int>& bound_participants() const { return bound_participants_; }

  // Step 1.
  void add_pair_forces();
  // Step 3. Returns the lowest active particle index with a non-finite
  // velocity or position, or -1. A particle that crosses a symmetry plane
  // is reflected back (position and normal velocity), as the plane would.
  long integrate_active(double dt_velocity, double dt_position);
  // Step 5. The returned stable step already includes the Courant number:
  // Δt_i = 0.3 h_i / (c_i + |v_i| + 1.2 β max_j μ_ij); do not scale it again.
  SphStateResult update_state(double dt, const Material& material) {
    return std::visit([&](const auto& m) { return update_state_with(dt, m); }, material);
  }
  template <class MaterialModel>
  SphStateResult update_state_with(double dt, const MaterialModel& material);

  // Σ over active particles (deterministic block sums), whole model of
  // this system (not × symmetry factor).
  double active_mass() const;
  double active_kinetic_energy() const;   // J, ½ m |v_{n+1/2}|²
  double active_internal_energy() const;  // J
  // J: the bound particles' half of the pair work with active partners,
  // accumulated over the run. It belongs to the internal-energy term of the
  // energy balance (the elements' stress power does not contain it).
  double coupling_energy() const { return coupling_energy_; }

  long particle_steps() const { return particle_steps_; }
  double time_neighbours() const { return time_neighbours_; }  // s, wall
  double time_forces() const { return time_forces_; }          // s, wall

  // The particles, the active set and the last neighbour search (the next
  // cycle's pair forces are summed over it), for checkpoints.
  void persist(Archive& a);

  // The last neighbour search, for tests and diagnostics.
  const SphEntries& entries() const { return entries_; }
  const NeighbourLists& neighbour_lists() const { return lists_; }
  const NeighbourGrid& grid() const { return grid_; }

 private:
  // Books ½Δt_v de/dt of the last pair forces (v_{n−1/2} half).
  void book_force_energy(double half_dt_velocity);
  // Builds entries_ (gathered) and lists_ at the current positions.
  bool build_neighbours(std::string& message);
  void add_unsorted(int particle, std::uint8_t mirror, std::uint8_t bound);
  // The mirror images of the first `reals` unsorted entries that some
  // active particle can reach; mapped false when the active map was refused.
  void add_mirror_images(std::size_t reals, double h_active, bool mapped);
  double max_map_cells() const;
  // The bound entries that some active list holds (directly or as an
  // image), and the row each entry feeds in bound_sums_.
  void find_bound_participants();

  ParticleArrays particles_;
  SphControls controls_;
  std::vector<int> active_;
  std::vector<int> bound_participants_;
  SphEntries entries_;
  NeighbourLists lists_;
  NeighbourGrid grid_;
  // Scratch, grown on first use.
  std::vector<int> candidates_, block_counts_, order_;
  std::vector<int> unsorted_source_;
  std::vector<std::uint8_t> unsorted_mirror_, unsorted_bound_;
  std::vector<double> unsorted_position_[3];
  std::vector<double> unsorted_h_;
  std::vector<std::uint8_t> searches_;
  std::vector<std::uint8_t> reached_;     // per particle: a bound one in reach of the active ones
  std::vector<std::uint8_t> image_bits_;  // per real entry: the images it gets
  std::vector<int> entry_of_;             // per particle: its real entry in the last search
  std::vector<std::uint8_t> partnered_;  // per entry (+ scratch): some active list holds it
  BoundForceSums bound_sums_;
  mutable std::vector<double> partials_;
  // The active particles of the last search.
  ReachMap active_map_;
  double coupling_energy_ = 0.0;
  double half_dt_velocity_ = 0.0;  // ½Δt_v of the last integrate_active
  // Bounding box and largest h of the active particles (within_reach_of_active).
  double active_lo_[3] = {0.0, 0.0, 0.0}, active_hi_[3] = {0.0, 0.0, 0.0};
  double active_h_max_ = 0.0;
  void extend_active_box(std::size_t particle);
  long particle_steps_ = 0;
  double time_neighbours_ = 0.0, time_forces_ = 0.0;
};

template <class MaterialModel>
SphStateResult SphSystem::update_state_with(double dt, const MaterialModel& material) {
  if (active_.empty()) return {};
  const double start = omp_get_wtime();
  SphStateResult result;
  if (!build_neighbours(result.message)) {
    time_neighbours_ += omp_get_wtime() - start;
    return result;
  }
  const double searched = omp_get_wtime();
  time_neighbours_ += searched - start;
  result = calc_state_for_particles(entries_, lists_, controls_, particles_, material, dt,
                                    half_dt_velocity_);
  half_dt_velocity_ = 0.0;  // booked once per integrate_active
  if (result.first_bad_particle >= 0) result.message = describe_bad_particle(result.first_bad_particle);
  const std::vector<double>& share = entries_.scratch;
  coupling_energy_ += block_sum(entries_.size(), [&](std::size_t i) { return share[i]; }, partials_);
  particle_steps_ += static_cast<long>(active_.size());
  time_forces_ += omp_get_wtime() - searched;
  return result;
}

}  // namespace crater
