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
constexpr double kStep = 4e-8;            // s: ω Δt = √0.1 for the contact spring

struct NoseScene {
  Domain domain;
  double tip_z = 0.0, top_z = 0.0, radius = 0.0;

  NoseScene() {
    const v1::Body body = resolve_spec(parse_spec_json(R"({"penetration": {"projectile": {"cylinder": {
        "length": 0.0102054, "nose": {"ogive": {"caliberRadiusHead": 3}}}}}})"))
                              .penetration()
                              .projectile();
    radius = 0.5 * body.cylinder().diameter();
    BodyMesh projectile{mesh_body_shape(body, kElement, true), ElasticMaterial{7850.0, 2.0e11, 0.3},
                        BodyRole::projectile, 0.0};
    assemble_domain(domain, {projectile}, true);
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

TEST(ParticleContactEnergy, ParticlesBounceOffAFacetedOgiveWithoutGainingEnergy) {
  NoseScene scene;
  std::vector<int> active;
  ParticleArrays p = particle_rain(scene, 12, active);
  ParticleContact contact(scene.domain, 0, 0.0, p.size());
  // The nose stays put (its node velocities are zero and never updated):
  // only the particles move, by leapfrog, until every one is past the
  // shoulder or has turned back.
  const int cycles = static_cast<int>(1.5 * (scene.top_z - scene.tip_z + 4.0 * kElement) / (kSpeed * kStep));
  for (int cycle = 0; cycle < cycles; ++cycle) {
    for (const int i : active) p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
    contact.add_forces(scene.domain, p, active, kStep, kStep, kStep);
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
  // Leapfrog returns a linear spring's energy to O((ω Δt)²) ≈ 10% of the
  // stored part while in contact and far less once it has let go; 2% of
  // the kinetic energy leaves room for that and none for a spring that
  // was never loaded. A particle that gained from a kink came out several
  // times faster (2-3× its speed in the coarse ogive shot).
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

}  // namespace
}  // namespace crater
