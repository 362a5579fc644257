#pragma once
// Element subcycling (multi-time-step integration, issue 11): a few crushed
// elements must not set the step of the whole model. An element whose
// stable step falls below `below` × the run's first element step becomes
// subcycled, and stays so. It and its nodes (the "fine" nodes) advance in
// ticks of their own step inside each cycle of the rest of the model,
// in the manner of Belytschko, Yen and Mullen's node-partitioned mixed
// integration (LS-DYNA *CONTROL_SUBCYCLE):
//
//   - every other force on a fine node (the elements that are not
//     subcycled, contact, SPH coupling) is taken at x_n as usual and held
//     over the cycle's ticks;
//   - each tick k moves the fine nodes by central differences with their
//     own step (v += ½(Δt_{k−1} + Δt_k) f/m, x += Δt_k v), and the
//     subcycled elements then update at the new positions with that step;
//     the ticks end exactly at t_{n+1};
//   - the other elements see a fine node's mean velocity over the cycle,
//     (x_{n+1} − x_n)/Δt, so their strain increment is the node's real
//     displacement and the work of the held forces, f·(x_{n+1} − x_n), is
//     the work their stress booked.
//
// Only the one-point element with the viscous hourglass form and a local
// damage is subcycled (the spec refuses the rest). The ticks run over the
// fine elements and nodes only, each independent of the others: the same
// bits on any thread count.
#include <cstdint>
#include <limits>
#include <vector>

#include "base/archive.hpp"
#include "fem/element_kernels.hpp"
#include "materials/material.hpp"
#include "state/domain.hpp"

namespace crater {

class ElementSubcycling {
 public:
  // A cycle is at most this many ticks of the smallest subcycled element:
  // the contact's forces on a fine node are held over the cycle, and its
  // pairs survive a crushed layer only while their penetration grows by
  // less than kContinuingReach per cycle (contact/penetration_contact).
  // Measured on EROSION_OFF at 1400 m/s, 0.75 mm, 2 threads, once the
  // contact took the target's interior nodes (before that, with no cap, the
  // nose slipped through the crushed layer at 22 µs): depth at rest 19.919 /
  // 19.896 / 19.889 / 19.905 mm with 8 / 16 / 32 / no cap, in 5260 / 2771 /
  // 1593 / 1019 cycles and 91 / 52 / 36 / 22 s; at 32 µs every one within
  // 0.3% of the single step's velocity and depth. 32 keeps a margin against
  // what no cap has not been tried on.
  static constexpr double kMaxTicks = 32.0;

  // below: the fraction of first_dt (the run's first element step, already
  // × time_step_scale) under which an element is subcycled.
  void initialize(const Domain& domain, double below, double first_dt);

  bool any() const { return !elements_.empty(); }
  // The smallest live subcycled element's step (not × time_step_scale).
  double smallest_step(const Domain& domain) const { return fine_step(domain) / domain.controls.time_step_scale; }
  long element_count() const { return static_cast<long>(elements_.size()); }
  // Per element: 1 when subcycled (the skip mask of the regular pass).
  const std::uint8_t* fine_mask() const { return fine_.data(); }
  bool is_fine_element(std::size_t e) const { return fine_[e] != 0; }

  // After the solver's node update (which leaves the fine nodes and their
  // held forces alone): the ticks over [t_n, t_{n+1}] but the element
  // update of the last one, which update_at_cycle_end does. materials: per
  // part. Returns false, with a message, when a fine element inverts or the
  // ticks' step falls below floor_dt.
  bool advance(Domain& domain, const std::vector<Material>& part_materials, ElementScratch& scratch, double dt,
               double floor_dt, std::string& message);
  // The fine nodes' velocities replaced by their mean over the cycle, for
  // the regular pass, and back.
  void use_mean_velocities(Domain& domain, double dt);
  void restore_velocities(Domain& domain);
  // The last tick's element update of the subcycled elements at x_{n+1};
  // returns the first one whose volume went non-positive (or max long).
  long update_at_cycle_end(Domain& domain, const std::vector<Material>& part_materials, ElementScratch& scratch);
  // Elements whose step fell below the threshold join (with their nodes);
  // last_dt: the step the new fine nodes were last moved with.
  void classify(Domain& domain, double last_dt);

  // Element updates in ticks (the last of each cycle included), and ticks.
  long element_ticks() const { return element_ticks_; }
  long ticks() const { return ticks_; }
  void persist(Archive& a, Domain& domain);

 private:
  bool update_fine_elements(Domain& domain, const std::vector<Material>& part_materials, ElementScratch& scratch,
                            double dt, long& first_bad);
  double fine_step(const Domain& domain) const;
  void gather_fine_forces(const Domain& domain);
  void mark_nodes(Domain& domain);

  double threshold_ = 0.0;  // s: an element with a step below it is subcycled
  std::vector<std::uint8_t> fine_;  // per element
  std::vector<int> part_of_;        // per element: its part
  std::vector<int> elements_;       // the subcycled elements, ascending
  std::vector<int> nodes_;          // their nodes, ascending
  // Per fine node (index into nodes_): its position at t_n, the held force,
  // the fine elements' force, the step it was last moved with, and its
  // velocity over the last tick (while the regular pass sees the mean).
  std::vector<double> x0_[3], held_[3], own_[3], last_dt_, velocity_[3];
  double last_tick_ = 0.0;  // s, the cycle's last tick
  long element_ticks_ = 0, ticks_ = 0;
};

}  // namespace crater
