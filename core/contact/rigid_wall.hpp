#pragma once
// A rigid plane z = 0 with normal +z (the Taylor anvil, the paper's rigid
// base): penalty contact of the soft-constraint kind and regularised Coulomb
// friction, applied node by node inside the node update.
#include <cmath>

#include "contact/penalty_law.hpp"

namespace crater {

struct RigidWall {
  bool enabled = false;
  double friction = 0.0;
  // k = scale · m / Δt². Stability of central differences needs
  // ω Δt < 2 for element and contact stiffness together; the element part
  // reaches ω Δt ≈ 2 × time_step_scale = 1.8, so k adds ω² Δt² = scale and
  // 1.8² + 0.25 < 4 keeps the node stable while the penetration stays a
  // small fraction of the element size.
  double stiffness_scale = 0.25;
  // The step the stiffness is taken at: the run's first step. A stiffness
  // that followed the current step would load a node softly and unload it
  // stiffly once crushed elements shrink the step, pumping energy in; with
  // the first step it stays fixed, and a shrinking step only makes it more
  // stable.
  double stiffness_dt = 0.0;
};

struct WallForce {
  double fx = 0.0, fy = 0.0, fz = 0.0;
};

// Force of the wall on one point at position z, mass m. (vx, vy) is the
// sliding velocity the friction acts against and dt the step over which it
// would stop it. A node passes its trial velocity v_{n−1/2} + Δt_v f/m, f
// being every other force of this step, with Δt_v: sticking friction then
// stops exactly what would slide, with the other forces included. Acting on
// v_{n−1/2} alone, stick friction is an explicit damper with λΔt = 1, which
// added to the viscous hourglass damping (λΔt up to 1.6 in a sound element)
// passes the explicit limit λΔt ≤ 2 and blows up (tests/stress/README.md).
inline WallForce rigid_wall_force(const RigidWall& wall, double z, double vx, double vy,
                                  double mass, double dt) {
  WallForce f;
  if (z >= 0.0) return f;
  const double stiffness_dt = wall.stiffness_dt > 0.0 ? wall.stiffness_dt : dt;
  f.fz = penalty_force(wall.stiffness_scale, mass, stiffness_dt, -z);
  if (wall.friction > 0.0) {
    // The node's own mass slides over the immovable wall, within this step.
    const double speed = std::sqrt(vx * vx + vy * vy);
    if (speed > 0.0) {
      const double magnitude = friction_force(mass, speed, dt, wall.friction, f.fz);
      f.fx = -magnitude * vx / speed;
      f.fy = -magnitude * vy / speed;
    }
  }
  return f;
}

}  // namespace crater
