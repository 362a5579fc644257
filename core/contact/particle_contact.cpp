#include "contact/particle_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "contact/face_projection.hpp"
#include "contact/penalty_law.hpp"

namespace crater {

namespace {

double thickness_of(const ParticleArrays& p, std::size_t i) { return 0.5 * p.h0[i] / kSmoothingRatio; }

double norm(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The particle's velocity relative to the face point it projects on (into
// rel), and the fastest corner's speed relative to that point: over a step,
// the distance to the face changes by at most (|rel| + that speed) · Δt.
double relative_motion(const NodeArrays& nd, const ParticleArrays& p, int i, const int* q, const double* w,
                       double* rel) {
  double point[3] = {0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    point[0] += w[k] * nd.vx[q[k]];
    point[1] += w[k] * nd.vy[q[k]];
    point[2] += w[k] * nd.vz[q[k]];
  }
  rel[0] = p.vx[i] - point[0];
  rel[1] = p.vy[i] - point[1];
  rel[2] = p.vz[i] - point[2];
  double fastest = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double corner[3] = {nd.vx[q[k]] - point[0], nd.vy[q[k]] - point[1], nd.vz[q[k]] - point[2]};
    fastest = std::max(fastest, norm(corner));
  }
  return fastest;
}
}  // namespace

ParticleContact::ParticleContact(const Domain& domain, int projectile_body, double friction,
                                 std::size_t particle_count)
    : friction_(friction), allowance_(particle_count, kUnknown), last_depth_(particle_count, kOutOfContact) {
  faces_.build(domain, domain.bodies[projectile_body]);
}

ParticleContact::Hit ParticleContact::closest_face(const Domain& domain, double px, double py, double pz,
                                                   double thickness) const {
  const NodeArrays& nd = domain.nodes;
  Hit best;
  double best_gap = std::numeric_limits<double>::infinity();
  const double p[3] = {px, py, pz};
  for (const int f : faces_.exterior_faces()) {
    const int* q = faces_.face_nodes(f);
    const std::array<double, 3> n = quad_diagonal_cross(nd.x, nd.y, nd.z, q);
    const double twice_area = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(twice_area > 0.0)) continue;
    // In contact within the thickness outside; at most a face size inside
    // (deeper hits come from the far side of the projectile).
    const double size = std::sqrt(0.5 * twice_area);
    // A cheap cut first, on the mean plane through corner 0: a bilinear
    // face departs from it by less than its size.
    const double plane_gap = ((px - nd.x[q[0]]) * n[0] + (py - nd.y[q[0]]) * n[1] + (pz - nd.z[q[0]]) * n[2]) /
                             twice_area;
    if (plane_gap >= thickness + size || plane_gap < -2.0 * size) continue;
    double x[4][3];
    gather_face_corners(nd, q, x);
    Projection proj;
    if (!project_on_face(p, x, proj) && !project_on_boundary(p, x, n.data(), proj)) continue;
    const double gap = proj.gap;
    if (gap >= thickness || gap < -size || std::abs(gap) >= best_gap) continue;
    best_gap = std::abs(gap);
    best.face = f;
    best.depth = thickness - gap;
    for (int k = 0; k < 3; ++k) best.normal[k] = proj.normal[k];
    bilinear_weights(proj, best.weight);
  }
  return best;
}

double ParticleContact::pressed_depth(int i, double depth, double explained) {
  // Only penetration the approach explains is pressed. A newborn particle's
  // first overlap is allowed whole. After that, depth beyond what the last
  // step's approach along the normal can account for (from the last
  // cycle's depth, or from the contact zone's edge for a particle that was
  // out of contact) comes from the geometry, not the motion: the particle
  // passing from one face to the next where the faceted surface is not
  // the distance function it stands for (a warped tip cap, whose Newton
  // projection did not settle one cycle). Pressing it would push with a
  // spring nothing loaded, handing out energy; it joins the allowance
  // instead. The allowance only shrinks as the particle comes out.
  double& allowance = allowance_[i];
  double& last = last_depth_[i];
  if (allowance == kUnknown) {
    allowance = depth;
  } else {
    const double previous = last == kOutOfContact ? 0.0 : last;
    allowance += std::max(0.0, depth - previous - explained);
  }
  last = depth;
  allowance = std::min(allowance, std::max(0.0, depth));
  return depth - allowance;
}

void ParticleContact::add_forces(Domain& domain, ParticleArrays& p, const std::vector<int>& active, double dt,
                                 double previous_dt, double stiffness_dt) {
  NodeArrays& nd = domain.nodes;
  particle_.clear();
  nodes_.clear();
  weight_.clear();
  force_.clear();
  particle_velocity_.clear();
  node_velocity_.clear();
  // The projectile's box grown by the largest thickness: the candidates.
  const auto& surface = faces_.surface_nodes();
  if (surface.empty() || active.empty()) return;
  for (int c = 0; c < 3; ++c) {
    lo_[c] = std::numeric_limits<double>::infinity();
    hi_[c] = -lo_[c];
  }
  for (const int n : surface) {
    const double q[3] = {nd.x[n], nd.y[n], nd.z[n]};
    for (int c = 0; c < 3; ++c) {
      lo_[c] = std::min(lo_[c], q[c]);
      hi_[c] = std::max(hi_[c], q[c]);
    }
  }
  for (const int i : active) {
    const double t = thickness_of(p, i);
    if (p.x[i] < lo_[0] - t || p.x[i] > hi_[0] + t || p.y[i] < lo_[1] - t || p.y[i] > hi_[1] + t ||
        p.z[i] < lo_[2] - t || p.z[i] > hi_[2] + t) {
      last_depth_[i] = kOutOfContact;
      continue;
    }
    const Hit hit = closest_face(domain, p.x[i], p.y[i], p.z[i], t);
    if (hit.face < 0) {
      last_depth_[i] = kOutOfContact;
      continue;
    }
    const int* q = faces_.face_nodes(hit.face);
    double rel[3];
    const double corner_drift = relative_motion(nd, p, i, q, hit.weight, rel);
    const double approach = std::max(0.0, -(rel[0] * hit.normal[0] + rel[1] * hit.normal[1] + rel[2] * hit.normal[2]));
    const double pressed = pressed_depth(i, hit.depth, previous_dt * (approach + corner_drift));
    if (pressed <= 0.0) continue;
    double face_mass_inverse = 0.0;
    for (int k = 0; k < 4; ++k) face_mass_inverse += hit.weight[k] * hit.weight[k] / nd.mass[q[k]];
    const double face_mass = 1.0 / face_mass_inverse;
    const double mass = std::min(p.mass[i], face_mass);
    const double normal = penalty_force(kContactStiffnessScale, mass, stiffness_dt, pressed);
    double f[3] = {normal * hit.normal[0], normal * hit.normal[1], normal * hit.normal[2]};
    if (friction_ > 0.0) {
      const double vn = rel[0] * hit.normal[0] + rel[1] * hit.normal[1] + rel[2] * hit.normal[2];
      for (int c = 0; c < 3; ++c) rel[c] -= vn * hit.normal[c];
      const double speed = std::sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
      if (speed > 0.0) {
        // The force that would stop the relative sliding of the particle and
        // the face point in one step, capped at μN: the pair's reduced mass,
        // as in the node-to-segment contact (the wall's is the node's own
        // mass, the reduced mass against an immovable partner).
        const double reduced_mass = p.mass[i] * face_mass / (p.mass[i] + face_mass);
        const double magnitude = friction_force(reduced_mass, speed, dt, friction_, normal);
        for (int c = 0; c < 3; ++c) f[c] -= magnitude * rel[c] / speed;
      }
    }
    p.fx[i] += f[0];
    p.fy[i] += f[1];
    p.fz[i] += f[2];
    particle_.push_back(i);
    force_.insert(force_.end(), {f[0], f[1], f[2]});
    particle_velocity_.insert(particle_velocity_.end(), {p.vx[i], p.vy[i], p.vz[i]});
    for (int k = 0; k < 4; ++k) {
      nd.fx[q[k]] -= hit.weight[k] * f[0];
      nd.fy[q[k]] -= hit.weight[k] * f[1];
      nd.fz[q[k]] -= hit.weight[k] * f[2];
      nodes_.push_back(q[k]);
      weight_.push_back(hit.weight[k]);
      node_velocity_.insert(node_velocity_.end(), {nd.vx[q[k]], nd.vy[q[k]], nd.vz[q[k]]});
    }
  }
}

double ParticleContact::book_work(const Domain& domain, const ParticleArrays& p, double dt_velocity) {
  const NodeArrays& nd = domain.nodes;
  double work = 0.0;
  for (std::size_t k = 0; k < particle_.size(); ++k) {
    const int i = particle_[k];
    const double* f = &force_[3 * k];
    const double* v = &particle_velocity_[3 * k];
    work -= leapfrog_work(f, v, p.vx[i], p.vy[i], p.vz[i], dt_velocity);
    impulse_ -= dt_velocity * f[2];  // the projectile takes −f
    for (int j = 0; j < 4; ++j) {
      const int n = nodes_[4 * k + j];
      const double w = weight_[4 * k + j];
      const double* u = &node_velocity_[3 * (4 * k + j)];
      work += leapfrog_work(f, u, nd.vx[n], nd.vy[n], nd.vz[n], dt_velocity, w);
    }
  }
  particle_.clear();
  return work;
}

}  // namespace crater
