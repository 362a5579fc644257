#pragma once
// Eroding two-way node-to-segment penalty contact between a projectile and
// a target (DESIGN §3.4).
//
// Each cycle, at x_n:
//  1. search — the projectile's exterior faces, and the target's exterior
//     faces near the projectile (its bounding box grown by each face's depth
//     limit), are bucketed by centroid in uniform grids (cell ≈ the largest
//     candidate face); target surface nodes near the projectile are
//     collected. The target side is taken from neighbourhood lists (faces and
//     nodes within an allowance of two projectile face sizes), rebuilt by a
//     full pass over the target surface only when the relative travel since
//     the last rebuild, Σ Δt (max projectile speed + max target speed in the
//     lists), reaches the allowance; erosion adds its exposed faces at once;
//  2. two passes — projectile surface nodes against target faces, then target
//     nodes against projectile faces (surface nodes, then interior ones: a
//     nose that pressed through a crushed surface layer meets them): each slave node is projected
//     (closest point on the bilinear face) onto the faces of its 27 grid
//     cells and takes the nearest face, in contact if it lies behind it; the pair's normal and
//     friction force are stored in the slave's slot (one slot per slave, so
//     the pass runs in parallel and is the same on any thread count);
//  3. scatter — serially, in slave order: the force to the slave node and the
//     equal and opposite force to the face's four nodes with the bilinear
//     weights at the projection point (Σ w = 1: momentum exactly conserved).
//
// Contact thickness is zero: the faces are the surfaces, the penetration is
// measured along the master face's normal at the projection point. A pair is
// ignored when the projection lies outside the face (beyond a tolerance of
// 0.5% of the face's parametric size, so that a node crossing a face edge is
// always caught by one of its two faces) or when the penetration exceeds half
// the depth of the master element behind the face (volume / face area): a
// node that deep is nearer the element's far side, and pushing it out through
// the near face would snag nodes approaching from the other side. A node in
// contact last cycle may go to twice last cycle's penetration past that
// limit: a layer crushed under the nose thins below the penalty's own
// penetration, and the pair is the same contact continuing. Among the
// faces a node projects onto, the nearest (by |gap|) decides: a node lying on
// one face and "behind" a neighbouring side face is on the surface.
//
// Mirror planes (faces whose nodes are all held normal to a coordinate plane
// they lie in: the quarter model's x = 0 and y = 0; any held plane is taken
// for one) are not surfaces; the stiffness and friction use full-model masses
// (a node on such a plane carries half its mass), and a node on one is pushed
// within the plane, so a quarter model gives the full model's answer.
//
// Work: −f·v̄·Δt per node with v̄ the mean of v_{n−1/2} and v_{n+1/2}, the
// kinetic energy the force put in (see book_work).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/penalty_law.hpp"
#include "contact/smooth_normals.hpp"
#include "contact/surface_faces.hpp"
#include "state/erosion_events.hpp"
#include "state/package.hpp"

namespace crater {

struct NodeArrays;

struct PenetrationContactStats {
  std::size_t candidate_faces = 0;         // target faces near the projectile, last search
  std::size_t candidate_target_nodes = 0;  // target surface nodes near the projectile
  std::size_t projectile_pairs = 0;        // projectile nodes pressed into target faces
  std::size_t target_pairs = 0;            // target nodes pressed into projectile faces
  std::size_t active_pairs = 0;            // the two together
  std::size_t surface_faces = 0;           // exterior contact faces of both bodies
  double max_penetration = 0.0;            // m, this cycle
  double max_penetration_ratio = 0.0;      // of the master element's depth, this cycle
  std::size_t neighbourhood_faces = 0;     // target faces in the neighbourhood lists
  long neighbourhood_searches = 0;         // full passes over the target surface so far
  double normal_force = 0.0;               // N, Σ of the pairs' normal force magnitudes
  double friction_force = 0.0;             // N, Σ of the pairs' friction force magnitudes
};

// The axial impulse this contact gave the projectile so far, N·s, by source,
// positive against the shot (+z: the projectile moves along −z). The normal
// force is the nose's where it acts on the projectile's leading face (its
// nodes at the initial front plane) and the shank's elsewhere; friction is
// its own source wherever it acts. d/dt of the three is the axial force.
struct ContactImpulse {
  double nose = 0.0, shank = 0.0, friction = 0.0;
};

class PenetrationContact final : public Package, public ErosionListener {
 public:
  // Bodies by index into domain.bodies; friction: Coulomb coefficient.
  PenetrationContact(const Domain& domain, int projectile_body, int target_body, double friction);

  std::string_view name() const override { return "penetration contact"; }
  // Forces of x_n (velocities v_{n−1/2}) into the nodes, for the cycle's step.
  void add_forces(State& state) override;
  // The work of those forces: −f·(v_{n−1/2} + v_{n+1/2})/2·Δt_v per node,
  // the kinetic energy the force put in under leapfrog.
  StepFailure after_velocity(State& state) override;
  // An element of the target has eroded: its faces leave the surface and
  // the faces it covered join it.
  void on_element_eroded(const Domain& domain, std::size_t element) override;
  EnergyTerms energies() const override;
  void timers(std::vector<PhaseTime>& out) const override { out.push_back({"contact", time_}); }
  void persist(Archive& a) override;
  // J per node, penalty + friction, this contact's work so far.
  std::vector<double>& work() { return work_; }
  const std::vector<double>& work() const { return work_; }

  const PenetrationContactStats& stats() const { return stats_; }
  const ContactImpulse& impulse() const { return impulse_; }
  const SurfaceFaces& projectile_faces() const { return projectile_; }
  const SurfaceFaces& target_faces() const { return target_; }
  double friction() const { return friction_; }
  // This cycle's slaves and their pairs (projectile_pairs()[s] belongs to
  // projectile_slaves()[s]), for tests and diagnostics.
  const std::vector<int>& projectile_slaves() const { return projectile_slaves_; }
  const std::vector<int>& target_slaves() const { return target_slaves_; }

  // k = stiffness_scale · min(m_slave, m_face) / Δt². Stability of the
  // central-difference step needs ω Δt < 2 for the element and contact
  // stiffness together. Both stiffness matrices are positive semi-definite,
  // so ω² ≤ ω_e² + ω_c²; the elements reach ω_e Δt ≈ 2 × time_step_scale =
  // 1.8, which leaves (ω_c Δt)² < 4 − 3.24 = 0.76 for contact. One pair of a
  // slave of mass m_s and a face point of effective mass m_f = 1 / Σ w_a²/m_a
  // has ω_c² = k (1/m_s + 1/m_f) ≤ 2 · scale / Δt²; two-way contact presses a
  // node both as a slave and as a face node (coincident nodes: two equal
  // springs), doubling it: (ω_c Δt)² ≤ 4 · scale = 0.4 at 0.1, half the
  // budget, the rest left for slaves of a finer mesh sharing a face node
  // (LS-DYNA's SOFT=1 default, 0.5 × SOFSCL = 0.05, is of the same kind).
  // Measured: at 0.5 and above a block pressed onto another chatters and the
  // frictionless drop test gains 9% energy; from 0.1 to 0.15 the drop test's
  // penetration falls from 3.3% to 2.6% of h while the coarse penetration
  // scene's worst energy error (tests/verification/test_penetration.cpp, 800
  // m/s) rises from 1.7% to 2.0%; a steel cylinder striking HJC concrete at
  // 1400 m/s without erosion drives nodes to the 50% depth limit of crushed
  // elements within 60 cycles at either scale (their depth V/A collapses).
  static constexpr double kDefaultStiffnessScale = kContactStiffnessScale;
  double stiffness_scale() const { return stiffness_scale_; }

  // Slaves per pass above which the pass runs on the OpenMP threads. A
  // slave costs about a microsecond; a parallel region costs several, and
  // far more when the cores are shared (measured: 13 ms per cycle instead
  // of 0.2 ms for ~300 slaves on two busy cores), so small contact zones
  // stay on the calling thread. Tests lower it to exercise the parallel path.
  static constexpr long kDefaultParallelThreshold = 1024;
  void set_parallel_threshold(long slaves) { parallel_threshold_ = slaves; }
  // The neighbourhood allowance in projectile face sizes (0: a full search
  // of the target surface every cycle, for tests and measurements).
  static constexpr double kDefaultNeighbourhoodAllowance = 2.0;
  void set_neighbourhood_allowance(double face_sizes) { neighbourhood_allowance_ = face_sizes; }

  // One slave's contact this cycle (face < 0: none).
  struct Pair {
    int face = -1;
    int master[4] = {0, 0, 0, 0};
    double weight[4] = {0, 0, 0, 0};
    double force[3] = {0, 0, 0};  // N, on the slave
    double penetration = 0.0;     // m, geometric
    double ratio = 0.0;           // penetration / master element depth
    double normal = 0.0, friction = 0.0;  // N, magnitudes
    double friction_z = 0.0;              // N, z component of the friction part of `force`
  };

  const std::vector<Pair>& projectile_pairs() const { return projectile_pairs_; }
  const std::vector<Pair>& target_pairs() const { return target_pairs_; }
  int projectile_body() const { return projectile_body_; }
  int target_body() const { return target_body_; }

  // Faces a pass may touch, with what the per-slave loop needs precomputed,
  // bucketed by centroid in a uniform grid.
  struct FaceCandidates {
    std::vector<int> faces;
    std::vector<double> lo, hi;     // 3 per face: bounding box, m
    std::vector<double> depth;      // depth limit, m (half the element's depth)
    std::vector<double> element_depth;  // m
    double max_extent = 0.0, max_depth = 0.0;
    // Grid
    double origin[3] = {0, 0, 0};
    double cell = 1.0;
    long dims[3] = {0, 0, 0};
    std::vector<int> cell_start, cell_faces, face_cell;
  };

 private:
  void search(const Domain& domain, double previous_dt);
  void refresh_neighbourhood(const Domain& domain, const double* box);
  double neighbourhood_speed(const NodeArrays& nodes) const;
  void scatter(const std::vector<int>& slaves, const std::vector<Pair>& pairs, bool projectile_slaves);
  void tally_axial_force(int slave, const Pair& pair, bool projectile_slave);

  SurfaceFaces projectile_, target_;
  SmoothNormals projectile_normals_;  // the push on target nodes pressed into the projectile
  int projectile_body_ = 0, target_body_ = 0;
  double friction_ = 0.0;
  double stiffness_scale_ = kDefaultStiffnessScale;
  long parallel_threshold_ = kDefaultParallelThreshold;
  double neighbourhood_allowance_ = kDefaultNeighbourhoodAllowance;
  PenetrationContactStats stats_;

  FaceCandidates projectile_candidates_, target_candidates_;
  // The target's faces and surface nodes near the projectile, refreshed when
  // the relative travel since the last refresh reaches the allowance.
  std::vector<int> neighbourhood_faces_, neighbourhood_nodes_;
  std::vector<int> neighbourhood_interior_;  // the target's interior nodes there (slaves of pass 2 too)
  bool neighbourhood_valid_ = false;
  double travel_ = 0.0, allowance_ = 0.0;  // m
  std::vector<int> projectile_slaves_, target_slaves_;
  std::vector<Pair> projectile_pairs_, target_pairs_;
  // This contact's force per node this cycle and the nodes it touched, for
  // the work booking.
  std::vector<double> force_x_, force_y_, force_z_;
  // Per node, 2 for each mirror plane it lies on: its full-model mass is its
  // mass times this (a quarter model's x = 0 node holds half of it).
  std::vector<double> mirror_multiple_;
  std::vector<std::uint8_t> mirror_planes_;  // per node: kFixX/Y/Z of the mirror planes it lies on
  // Per slave node: the penetration the penalty acts on, the geometric one
  // and the last cycle it was in contact (see pair_force and find_pair).
  std::vector<double> pressed_, penetration_;
  std::vector<long> pressed_cycle_;
  long cycle_ = 0;
  std::vector<std::uint8_t> touched_flag_;
  std::vector<int> touched_;
  std::vector<double> touched_velocity_;  // v_{n−1/2} of the touched nodes, 3 each
  std::vector<double> work_;
  std::vector<std::uint8_t> nose_;  // per node: on the projectile's leading face at the start
  ContactImpulse cycle_force_;      // N, this cycle's axial forces on the projectile, by source
  ContactImpulse impulse_;          // N·s, so far
  mutable std::vector<double> partials_;
  double time_ = 0.0;
};

}  // namespace crater
