#pragma once
// A rigid body (Body.rigid): six degrees of freedom driven by the forces the
// other packages put on its nodes. Runs after every package that adds
// forces: it sums them into the force and torque on the body, advances the
// centre's velocity and the angular momentum by leapfrog, and replaces each
// node's force by the one that gives the node the rigid motion's velocity,
// v_c + ω × r, in the solver's integration. Its elements do no work (the
// element pass skips them), and the symmetry planes hold the motions they
// mirror away (a quarter model keeps translation along z only; a half model
// about y = 0 keeps x, z and the rotation about y).
#include <array>
#include <vector>

#include "state/package.hpp"

namespace crater {

class RigidBodyMotion final : public Package {
 public:
  RigidBodyMotion(const Domain& domain, int body);

  std::string_view name() const override { return "rigid body"; }
  void initialize(State& state) override;
  void add_forces(State& state) override;
  void timers(std::vector<PhaseTime>& out) const override { out.push_back({"rigid_body", time_}); }
  void persist(Archive& a) override { a(velocity_, angular_momentum_, time_); }

  const std::array<double, 3>& velocity() const { return velocity_; }        // m/s, of the centre of mass
  std::array<double, 3> angular_velocity(const Domain& domain) const;        // rad/s

 private:
  std::array<double, 3> centre(const Domain& domain) const;
  // ω = I⁻¹ L with the inertia about the centre in the current configuration.
  std::array<double, 3> omega(const Domain& domain, const std::array<double, 3>& c,
                              const std::array<double, 3>& L) const;
  void hold_mirrored_motions(const Domain& domain, std::array<double, 3>& v, std::array<double, 3>& w) const;

  int body_;
  std::size_t first_node_ = 0, last_node_ = 0;
  double mass_ = 0.0;
  std::array<double, 3> velocity_{}, angular_momentum_{};
  double time_ = 0.0;
};

}  // namespace crater
