// Free particles against a curved, faceted nose (contact/particle_contact):
// a frictionless penalty against an immovable surface is a conservative
// spring, so a particle that bounces off keeps its kinetic energy. That is
// the check. The coarse CRH 3 ogive is the hard case: its tip cap is one
// strongly warped face meeting the ring faces at a kink, where a particle
// passing from one face to the next is suddenly found deeper than its
// approach explains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "contact/particle_contact.hpp"
#include "scene/body_shape.hpp"
#include "scene/model.hpp"
#include "scene/spec.hpp"

namespace crater {
namespace {

constexpr double kElement = 1.5e-3;       // m: the coarse mesh, one cap face over the tip
constexpr double kSpeed = 300.0;          // m/s, of every particle, along +z into the nose
constexpr double kParticleMass = 8.1e-6;  // kg, a 1.5 mm concrete element's
// The spring is the run's, k = 0.1 m / Δt0² at Δt0 = 4e-8 s; the particles
// step at a quarter of that (ω Δt = 0.08), so leapfrog's own energy error
// on a contact, O((ω Δt)²) of the stored energy, is well below what a
// spring nothing loaded hands out.
constexpr double kStiffnessStep = 4e-8;  // s
constexpr double kStep = 1e-8;           // s

constexpr const char* kOgive = R"({"penetration": {"projectile": {"cylinder": {
    "length": 0.0102054, "nose": {"ogive": {"caliberRadiusHead": 3}}}}}})";
constexpr const char* kFlat = R"({"penetration": {}})";

struct NoseScene {
  Domain domain;
  double tip_z = 0.0, top_z = 0.0, radius = 0.0;

  explicit NoseScene(const char* spec) {
    const v1::Body body = resolve_spec(parse_spec_json(spec)).penetration().projectile();
    radius = 0.5 * body.cylinder().diameter();
    BodyMesh projectile{mesh_body_shape(body, kElement, SymmetryPlanes::quarter()), ElasticMaterial{7850.0, 2.0e11, 0.3},
                        BodyRole::projectile, 0.0};
    assemble_domain(domain, {projectile}, SymmetryPlanes::quarter());
    const NodeArrays& nd = domain.nodes;
    tip_z = *std::min_element(nd.z.begin(), nd.z.end());
    top_z = *std::max_element(nd.z.begin(), nd.z.end());
  }
};

// A grid of particles over the quarter of the nose's cross-section (those
// inside 0.95 of its radius), off the mirror planes, below the tip and moving up into it.
ParticleArrays particle_rain(const NoseScene& scene, int per_side, std::vector<int>& active) {
  ParticleArrays p;
  p.resize(static_cast<std::size_t>(per_side * per_side));
  const double spacing = 0.95 * scene.radius / per_side;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < per_side; ++b) {
      const int i = a * per_side + b;
      p.x[i] = (a + 0.5) * spacing;
      p.y[i] = (b + 0.5) * spacing;
      if (std::hypot(p.x[i], p.y[i]) > 0.95 * scene.radius) continue;  // would miss the nose
      p.z[i] = scene.tip_z - 2.0 * kElement;
      p.vz[i] = kSpeed;
      p.mass[i] = kParticleMass;
      p.h0[i] = p.h[i] = kSmoothingRatio * kElement;
      p.state[i] = ParticleState::active;
      active.push_back(i);
    }
  return p;
}

// One leapfrog step of the listed particles against the immovable nose.
void step_particles(NoseScene& scene, ParticleContact& contact, ParticleArrays& p, const std::vector<int>& active) {
  for (const int i : active) p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
  contact.add_forces(scene.domain, p, active, kStep, kStep, kStiffnessStep);
  for (const int i : active) {
    p.vx[i] += kStep * p.fx[i] / p.mass[i];
    p.vy[i] += kStep * p.fy[i] / p.mass[i];
    p.vz[i] += kStep * p.fz[i] / p.mass[i];
    p.x[i] += kStep * p.vx[i];
    p.y[i] += kStep * p.vy[i];
    p.z[i] += kStep * p.vz[i];
  }
  contact.book_work(scene.domain, p, kStep);
}

TEST(ParticleContactEnergy, ParticlesBounceOffAFacetedOgiveWithoutGainingEnergy) {
  NoseScene scene(kOgive);
  std::vector<int> active;
  ParticleArrays p = particle_rain(scene, 12, active);
  ParticleContact contact(scene.domain, 0, 0.0, p.size());
  // The nose stays put (its node velocities are zero and never updated):
  // only the particles move, by leapfrog, until every one is past the
  // shoulder or has turned back.
  const int cycles = static_cast<int>(1.5 * (scene.top_z - scene.tip_z + 4.0 * kElement) / (kSpeed * kStep));
  for (int cycle = 0; cycle < cycles; ++cycle) step_particles(scene, contact, p, active);
  // Leapfrog returns a linear spring's energy to O((ω Δt)²) ≈ 0.6% of the
  // stored part, at most the particle's kinetic energy; 2% of it leaves
  // room for that and none for a spring that was never loaded. A particle
  // that gained from a kink came out several times faster (2-3× its speed
  // in the coarse ogive shot).
  int deflected = 0;
  double worst_gain = -std::numeric_limits<double>::infinity();
  for (const int i : active) {
    const double speed = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    worst_gain = std::max(worst_gain, speed * speed / (kSpeed * kSpeed) - 1.0);
    const double radial = (p.x[i] * p.vx[i] + p.y[i] * p.vy[i]) / std::hypot(p.x[i], p.y[i]);
    if (radial > 0.05 * kSpeed) ++deflected;
    // None went through: past the tip, a particle is outside the radius.
    if (p.z[i] > scene.tip_z + 0.5 * (scene.top_z - scene.tip_z))
      EXPECT_GT(std::hypot(p.x[i], p.y[i]), 0.9 * scene.radius) << "particle " << i << " went through the nose";
  }
  std::printf("worst kinetic energy gain %.4f, %d of %zu particles deflected outward\n", worst_gain, deflected,
              active.size());
  EXPECT_LT(worst_gain, 0.02);
  // The nose really pushed: every particle meets the flank and is turned out.
  EXPECT_EQ(deflected, static_cast<int>(active.size()));
}

// Particles moving up along the shot line past the flat nose's rim, at
// radial offsets δ from it. A particle is a sphere of the contact
// thickness t: one that passes the rim within t of its edge must be pushed
// off it. Below the nose face and outside the rim it projects onto
// neither the face nor the shank, so without a contact with the edge
// itself it felt nothing there, met the shank already at depth t − δ, and
// slid up beside it, δ away, never pushed. The check: no particle ever
// comes nearer the body than 0.8 t (the penalty lets a 300 m/s particle
// in by about 0.05 t; on the diagonal the rim's node is at its largest
// radius, so the distance measured to the circle through it is a lower
// bound of the distance to the faceted surface).
TEST(ParticleContactEdges, ParticlesPassingTheFlatNosesRimKeepTheirThicknessFromIt) {
  NoseScene scene(kFlat);
  const NodeArrays& nd = scene.domain.nodes;
  double rim = 0.0;  // the rim's largest node radius, at the nose face
  for (std::size_t n = 0; n < nd.size(); ++n)
    if (std::abs(nd.z[n] - scene.tip_z) < 1e-9) rim = std::max(rim, std::hypot(nd.x[n], nd.y[n]));
  const double thickness = 0.5 * kElement;
  ParticleArrays p;
  std::vector<int> active;
  const double offsets[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  p.resize(std::size(offsets));
  for (std::size_t i = 0; i < std::size(offsets); ++i) {
    const double r = rim + offsets[i] * thickness;
    p.x[i] = p.y[i] = r / std::sqrt(2.0);
    p.z[i] = scene.tip_z - 2.0 * kElement;
    p.vz[i] = kSpeed;
    p.mass[i] = kParticleMass;
    p.h0[i] = p.h[i] = kSmoothingRatio * kElement;
    p.state[i] = ParticleState::active;
    active.push_back(static_cast<int>(i));
  }
  ParticleContact contact(scene.domain, 0, 0.0, p.size());
  std::vector<double> nearest(p.size(), INFINITY);
  const int cycles = static_cast<int>(6.0 * kElement / (kSpeed * kStep));
  for (int cycle = 0; cycle < cycles; ++cycle) {
    step_particles(scene, contact, p, active);
    for (const int i : active) {
      const double outside = std::hypot(p.x[i], p.y[i]) - rim, below = scene.tip_z - p.z[i];
      const double distance = below > 0.0 ? (outside > 0.0 ? std::hypot(outside, below) : below) : outside;
      nearest[i] = std::min(nearest[i], distance);
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::printf("offset %.1f t: nearest %.3f t, final velocity (%.1f, %.1f) m/s radial, axial\n", offsets[i],
                nearest[i] / thickness, (p.x[i] * p.vx[i] + p.y[i] * p.vy[i]) / std::hypot(p.x[i], p.y[i]), p.vz[i]);
    EXPECT_GT(nearest[i], 0.8 * thickness) << "offset " << offsets[i] << " t";
  }
}

}  // namespace
}  // namespace crater
