#pragma once
// Free SPH particles against the projectile's surface (DESIGN §3.4): each
// active particle is a slave point with a contact thickness of half its
// reference spacing, pressed against the projectile's exterior faces by a
// soft-constraint penalty with regularised Coulomb friction. The distance
// is to the nearest point of the surface: a face's interior, or past a
// convex edge the edge itself (a sphere of that thickness against the
// faceted body). The reaction
// goes to the face's four nodes with the weights of the contact point, so
// momentum is conserved exactly.
#include <cstddef>
#include <vector>

#include "contact/surface_faces.hpp"
#include "state/domain.hpp"
#include "sph/particles.hpp"

namespace crater {

class ParticleContact {
 public:
  ParticleContact(const Domain& domain, int projectile_body, double friction, std::size_t particle_count);

  // Forces at x_n on the listed active particles (into p.fx..) and on the
  // projectile's nodes (into domain.nodes.fx..). `previous_dt` is the step
  // that brought the positions to x_n; `stiffness_dt` is the run's first
  // step (the stiffness stays fixed, see RigidWall).
  void add_forces(Domain& domain, ParticleArrays& p, const std::vector<int>& active, double dt,
                  double previous_dt, double stiffness_dt);
  // After both velocity updates: the work of those forces, −f·v̄·Δt_v,
  // summed over particles and nodes. Returns it (J).
  double book_work(const Domain& domain, const ParticleArrays& p, double dt_velocity);
  // A newly active particle: the overlap it is born with is not pressed.
  void on_activated(std::size_t particle) { allowance_[particle] = kUnknown; }
  void persist(Archive& a) { a(allowance_, last_depth_, impulse_); }
  // N·s, the axial impulse the particles gave the projectile so far,
  // positive against the shot (+z), friction included.
  double impulse() const { return impulse_; }

 private:
  static constexpr double kUnknown = -1.0;
  static constexpr double kOutOfContact = -1.0;
  struct Hit {
    int face = -1;
    double depth = 0.0, normal[3] = {0, 0, 0}, weight[4] = {0, 0, 0, 0};
  };
  // The depth to press particle i with, given its depth now and the most
  // the last step's motion can explain (m); keeps allowance_ and last_depth_.
  double pressed_depth(int i, double depth, double explained);
  Hit closest_face(const Domain& domain, double x, double y, double z, double thickness) const;

  SurfaceFaces faces_;
  double friction_;
  double lo_[3], hi_[3];  // projectile box of the cycle
  std::vector<double> allowance_;   // per particle, m
  std::vector<double> last_depth_;  // per particle, m: last cycle's depth, or kOutOfContact
  double impulse_ = 0.0;           // N·s
  // This cycle's pairs: particle, face nodes and weights, force, old velocities.
  std::vector<int> particle_, nodes_;
  std::vector<double> weight_, force_, particle_velocity_, node_velocity_;
};

}  // namespace crater
