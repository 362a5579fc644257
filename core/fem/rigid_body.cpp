#include "fem/rigid_body.hpp"

#include <omp.h>

#include <cmath>

namespace crater {

namespace {
using Vec = std::array<double, 3>;

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// x = A⁻¹ b for a symmetric 3×3 A by Cramer's rule (the inertia tensor is
// positive definite for any body with volume).
Vec solve3(const std::array<std::array<double, 3>, 3>& A, const Vec& b) {
  auto det = [](const std::array<std::array<double, 3>, 3>& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(A);
  Vec x{};
  for (int c = 0; c < 3; ++c) {
    auto M = A;
    for (int r = 0; r < 3; ++r) M[r][c] = b[r];
    x[c] = det(M) / d;
  }
  return x;
}
}  // namespace

RigidBodyMotion::RigidBodyMotion(const Domain& domain, int body) : body_(body) {
  const Body& b = domain.bodies.at(static_cast<std::size_t>(body));
  first_node_ = b.first_node;
  last_node_ = b.last_node;
}

Vec RigidBodyMotion::centre(const Domain& domain) const {
  const NodeArrays& n = domain.nodes;
  Vec c{};
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    c[0] += n.mass[i] * n.x[i];
    c[1] += n.mass[i] * n.y[i];
    c[2] += n.mass[i] * n.z[i];
  }
  for (double& v : c) v /= mass_;
  return c;
}

Vec RigidBodyMotion::omega(const Domain& domain, const Vec& c, const Vec& L) const {
  const NodeArrays& n = domain.nodes;
  std::array<std::array<double, 3>, 3> inertia{};
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    const Vec r{n.x[i] - c[0], n.y[i] - c[1], n.z[i] - c[2]};
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) inertia[a][b] += n.mass[i] * ((a == b ? r2 : 0.0) - r[a] * r[b]);
  }
  if (L[0] == 0.0 && L[1] == 0.0 && L[2] == 0.0) return {0.0, 0.0, 0.0};
  return solve3(inertia, L);
}

void RigidBodyMotion::hold_mirrored_motions(const Domain& domain, Vec& v, Vec& w) const {
  // A symmetry plane x = 0 mirrors away v_x and the rotations about y and z;
  // y = 0 mirrors away v_y and the rotations about x and z.
  if (domain.symmetry.x) {
    v[0] = 0.0;
    w[1] = w[2] = 0.0;
  }
  if (domain.symmetry.y) {
    v[1] = 0.0;
    w[0] = w[2] = 0.0;
  }
}

void RigidBodyMotion::initialize(State& state) {
  const NodeArrays& n = state.domain.nodes;
  mass_ = 0.0;
  velocity_ = {0.0, 0.0, 0.0};
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    mass_ += n.mass[i];
    velocity_[0] += n.mass[i] * n.vx[i];
    velocity_[1] += n.mass[i] * n.vy[i];
    velocity_[2] += n.mass[i] * n.vz[i];
  }
  for (double& v : velocity_) v /= mass_;
  const Vec c = centre(state.domain);
  angular_momentum_ = {0.0, 0.0, 0.0};
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    const Vec r{n.x[i] - c[0], n.y[i] - c[1], n.z[i] - c[2]};
    const Vec u{n.vx[i] - velocity_[0], n.vy[i] - velocity_[1], n.vz[i] - velocity_[2]};
    const Vec h = cross(r, u);
    for (int a = 0; a < 3; ++a) angular_momentum_[a] += n.mass[i] * h[a];
  }
}

void RigidBodyMotion::add_forces(State& state) {
  const double start = omp_get_wtime();
  NodeArrays& n = state.domain.nodes;
  const double dt = state.clock.dt_velocity;
  const Vec c = centre(state.domain);
  Vec force{}, torque{};
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    const Vec f{n.fx[i], n.fy[i], n.fz[i]};
    const Vec t = cross({n.x[i] - c[0], n.y[i] - c[1], n.z[i] - c[2]}, f);
    for (int a = 0; a < 3; ++a) {
      force[a] += f[a];
      torque[a] += t[a];
    }
  }
  // Leapfrog: v_{n+1/2} = v_{n−1/2} + Δt F/M, L likewise with the torque.
  for (int a = 0; a < 3; ++a) {
    velocity_[a] += dt * force[a] / mass_;
    angular_momentum_[a] += dt * torque[a];
  }
  Vec w = omega(state.domain, c, angular_momentum_);
  hold_mirrored_motions(state.domain, velocity_, w);
  // Each node's force is what takes it from v_{n−1/2} to the rigid velocity.
  for (std::size_t i = first_node_; i < last_node_; ++i) {
    const Vec r{n.x[i] - c[0], n.y[i] - c[1], n.z[i] - c[2]};
    const Vec spin = cross(w, r);
    n.fx[i] = n.mass[i] * (velocity_[0] + spin[0] - n.vx[i]) / dt;
    n.fy[i] = n.mass[i] * (velocity_[1] + spin[1] - n.vy[i]) / dt;
    n.fz[i] = n.mass[i] * (velocity_[2] + spin[2] - n.vz[i]) / dt;
  }
  time_ += omp_get_wtime() - start;
}

Vec RigidBodyMotion::angular_velocity(const Domain& domain) const {
  if (mass_ == 0.0) return {0.0, 0.0, 0.0};
  Vec w = omega(domain, centre(domain), angular_momentum_);
  Vec v = velocity_;
  hold_mirrored_motions(domain, v, w);
  return w;
}

}  // namespace crater
