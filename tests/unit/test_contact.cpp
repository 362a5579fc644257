// Eroding two-way penalty contact (core/contact/penetration_contact):
// conservation of momentum through an impact, penetration bound, the
// penalty's energy returned, Coulomb deceleration against μ·N/m, the search's
// neighbourhood lists against a full search, quarter against full model, the
// face table under erosion, and bitwise reproducibility across thread counts.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <utility>

#include "unit/contact_test_scenes.hpp"

namespace crater {
namespace {

using testing::BoxSpec;
using testing::TwoBlockScene;

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Height of a box's (deformed) face k = layer at (x, y), found from the
// box's original grid shifted by `shift` and interpolated bilinearly from the
// current z of the four nodes: a measure of the surface independent of the
// contact's own projection.
double surface_height(const TwoBlockScene& scene, bool projectile, int layer, double x, double y,
                      double shift_x, double shift_y, bool& inside) {
  const BoxSpec& box = projectile ? scene.projectile_box : scene.target_box;
  const double u = (x - shift_x - box.x0) / box.h_x(), v = (y - shift_y - box.y0) / box.h_y();
  inside = u >= 0.0 && v >= 0.0 && u <= box.cells_x && v <= box.cells_y;
  if (!inside) return 0.0;
  const int i = std::min(static_cast<int>(u), box.cells_x - 1), j = std::min(static_cast<int>(v), box.cells_y - 1);
  const double s = u - i, t = v - j;
  auto z = [&](int a, int b) {
    return scene.domain.nodes.z[projectile ? scene.projectile_node(a, b, layer) : scene.target_node(a, b, layer)];
  };
  return (1 - s) * (1 - t) * z(i, j) + s * (1 - t) * z(i + 1, j) + s * t * z(i + 1, j + 1) + (1 - s) * t * z(i, j + 1);
}

// An elastic block dropped obliquely onto a free elastic block: no wall, no
// symmetry, no external force. Meshes deliberately mismatched (2.67 mm
// against 2.5 mm cells, offset): node-to-segment everywhere, no node
// meeting a node.
struct DropResult {
  double worst_momentum = 0.0;            // max_t max_d |p_d(t) − p_d(0)| / |p(0)|
  double projectile_depth = 0.0, target_depth = 0.0, reported_ratio = 0.0;  // of h
  double peak_contact_work = 0.0, final_contact_work = 0.0, initial_kinetic = 0.0;  // J
  double target_momentum_ratio = 0.0;     // target p_z at the end / p_z(0)
  double elastic_collision_ratio = 0.0;   // 2 m_t/(m_p + m_t): a rigid elastic bounce
  long cycles_in_contact = 0;
  std::size_t final_pairs = 0;
};

DropResult drop_block(double friction) {
  const BoxSpec projectile{-4.3e-3, -3.7e-3, 0.05e-3, 8e-3, 8e-3, 4e-3, 3, 3, 2};
  const BoxSpec target{-10e-3, -10e-3, -6e-3, 20e-3, 20e-3, 6e-3, 8, 8, 3};
  TwoBlockScene scene(projectile, target, -50.0, friction);
  scene.set_velocity(0, 3.0, -2.0, -50.0);
  scene.solver->initialize();
  DropResult r;
  const std::array<double, 3> p0 = scene.total_momentum();
  const double p0_norm = norm(p0);
  r.initial_kinetic = 0.5 * scene.body_mass(0) * (9.0 + 4.0 + 2500.0);
  r.elastic_collision_ratio = 2.0 * scene.body_mass(1) / (scene.body_mass(0) + scene.body_mass(1));
  const auto& nd = scene.domain.nodes;
  while (scene.solver->time() < 60e-6) {
    const StepFailure failure = scene.solver->step();
    EXPECT_FALSE(failure.failed) << failure.message;
    if (failure.failed) break;
    const PenetrationContactStats& stats = scene.contact->stats();
    if (stats.active_pairs > 0) ++r.cycles_in_contact;
    r.reported_ratio = std::max(r.reported_ratio, stats.max_penetration_ratio);
    const std::array<double, 3> p = scene.total_momentum();
    for (int d = 0; d < 3; ++d) r.worst_momentum = std::max(r.worst_momentum, std::abs(p[d] - p0[d]) / p0_norm);

    // Penetration measured from the geometry, both ways: projectile bottom
    // nodes below the target's top face, target top nodes above the
    // projectile's bottom face. The projectile's grid is found from its
    // corner node's displacement (strains ~1e-3: the grid stays a grid).
    const int corner = scene.projectile_node(0, 0, 0);
    const double dx = nd.x[corner] - projectile.x0, dy = nd.y[corner] - projectile.y0;
    for (int j = 0; j <= projectile.cells_y; ++j)
      for (int i = 0; i <= projectile.cells_x; ++i) {
        const int n = scene.projectile_node(i, j, 0);
        bool inside = false;
        const double top = surface_height(scene, false, target.cells_z, nd.x[n], nd.y[n], 0.0, 0.0, inside);
        if (inside) r.projectile_depth = std::max(r.projectile_depth, (top - nd.z[n]) / target.h_z());
      }
    for (int j = 0; j <= target.cells_y; ++j)
      for (int i = 0; i <= target.cells_x; ++i) {
        const int n = scene.target_node(i, j, target.cells_z);
        bool inside = false;
        const double bottom = surface_height(scene, true, 0, nd.x[n], nd.y[n], dx, dy, inside);
        if (inside) r.target_depth = std::max(r.target_depth, (nd.z[n] - bottom) / projectile.h_z());
      }
    double work = 0.0;
    for (const double w : scene.contact->work()) work += w;
    r.peak_contact_work = std::max(r.peak_contact_work, work);
    r.final_contact_work = work;
  }
  r.final_pairs = scene.contact->stats().active_pairs;
  r.target_momentum_ratio = scene.momentum(scene.body(1).first_node, scene.body(1).last_node)[2] / p0[2];
  std::printf("[ drop mu=%.1f ] momentum error %.3g, depth projectile %.4f target %.4f reported %.4f of h, "
              "contact work peak %.3f final %.4f of KE0, cycles in contact %ld, target p_z/p0_z %.3f (bounce %.3f)\n",
              friction, r.worst_momentum, r.projectile_depth, r.target_depth, r.reported_ratio,
              r.peak_contact_work / r.initial_kinetic, r.final_contact_work / r.initial_kinetic, r.cycles_in_contact,
              r.target_momentum_ratio, r.elastic_collision_ratio);
  return r;
}

// A 1 mm steel block, 2 elements a side, over [lo, hi]² with its bottom at
// `bottom`, moving down at step/dt onto a 2 mm steel target of 4 × 4
// elements whose top layer is thin (0.2 mm over 1 mm: a crushed layer).
constexpr double kDriveStep = 5e-6, kDriveDt = 1e-8, kThinLayer = -0.2e-3;
void assemble_block_over_thin_layer(Domain& domain, double lo, double hi, double bottom) {
  Mesh projectile =
      make_box_mesh(uniform_axis(lo, hi, 2), uniform_axis(lo, hi, 2), uniform_axis(bottom, bottom + 1e-3, 2));
  Mesh target = make_box_mesh(uniform_axis(0.0, 2e-3, 4), uniform_axis(0.0, 2e-3, 4), {-1.2e-3, kThinLayer, 0.0});
  assemble_domain(domain,
                  {BodyMesh{projectile, testing::elastic_steel(), BodyRole::projectile, -kDriveStep / kDriveDt},
                   BodyMesh{target, testing::elastic_steel(), BodyRole::target, 0.0}},
                  SymmetryPlanes{});
}

// The projectile block driven down into that target, 5 µm per call.
// Returns the number of projectile nodes in contact after each call.
std::vector<std::size_t> drive_into_thin_layer(double start_depth, int calls) {
  const double step = kDriveStep, dt = kDriveDt;
  Domain domain;
  assemble_block_over_thin_layer(domain, 0.5e-3, 1.5e-3, -start_depth);
  PenetrationContact contact(domain, 0, 1, 0.0);
  State state = testing::fixed_step_state(domain, dt);
  const Body& body = domain.bodies[0];
  std::vector<std::size_t> pairs;
  for (int call = 0; call < calls; ++call) {
    contact.add_forces(state);
    contact.after_velocity(state);
    pairs.push_back(contact.stats().projectile_pairs);
    for (std::size_t n = body.first_node; n < body.last_node; ++n) domain.nodes.z[n] -= step;
  }
  return pairs;
}

// The push on a target node pressed 2 µm into the projectile at the
// surface point P with outward normal n (a cube of 0.5 mm standing on the
// tangent plane there on that corner, its other corners 20 µm clear, closing
// at 1 m/s): the contact force on the node, normalised.
std::array<double, 3> push_on_node(const Mesh& projectile, const std::array<double, 3>& p,
                                   const std::array<double, 3>& n) {
  const double depth = 2e-6, h = 0.5e-3, dt = 1e-8;
  Mesh target = make_box_mesh(uniform_axis(0.0, h, 1), uniform_axis(-0.5 * h, 0.5 * h, 1), uniform_axis(0.0, h, 1));
  target.translate(0.0, 0.5 * h, 0.0);
  for (std::size_t k = 1; k < target.node_count(); ++k) target.z[k] += 10.0 * depth;  // only node 0 presses in
  target.rotate_about_y(-std::atan2(n[0], n[2]));  // its +z along n
  target.translate(p[0] - depth * n[0], p[1] - depth * n[1], p[2] - depth * n[2]);
  Domain domain;
  assemble_domain(domain,
                  {BodyMesh{projectile, testing::elastic_steel(), BodyRole::projectile, 0.0},
                   BodyMesh{target, testing::elastic_steel(), BodyRole::target, 0.0}},
                  SymmetryPlanes{});
  const Body& body = domain.bodies[1];
  for (std::size_t k = body.first_node; k < body.last_node; ++k) {
    domain.nodes.vx[k] = -n[0];
    domain.nodes.vz[k] = -n[2];
  }
  PenetrationContact contact(domain, 0, 1, 0.0);
  State state = testing::fixed_step_state(domain, dt);
  contact.add_forces(state);
  EXPECT_EQ(contact.stats().target_pairs, 1u) << "one target node pressed in";
  const std::size_t node = body.first_node;  // the cube's corner at P
  const std::array<double, 3> f{domain.nodes.fx[node], domain.nodes.fy[node], domain.nodes.fz[node]};
  const double length = norm(f);
  EXPECT_GT(length, 0.0);
  return {f[0] / length, f[1] / length, f[2] / length};
}

// Degrees from +z toward +x of a push.
double push_angle(const std::array<double, 3>& f) { return std::atan2(f[0], f[2]) * 180.0 / std::numbers::pi; }

TEST(ContactSmoothNormals, PushTurnsSmoothlyOverAFacetedCylinder) {
  // The projectile's top is a cylinder of radius 10 mm faceted every 10°
  // (−40° to 40°): the facet normal jumps by 10° at each edge. The push
  // turns with the surface point instead: the facet's normal at a facet's
  // centre (its corners' normals are the bisectors of the edges, so the
  // blend there is the facet's own), and across an edge no jump (0.2° of
  // surface travel turns it by 0.2° here; 10° with facet normals).
  const double radius = 10e-3, degree = std::numbers::pi / 180.0;
  Mesh arc = make_box_mesh(uniform_axis(-40.0 * degree, 40.0 * degree, 8), uniform_axis(-1e-3, 1e-3, 2),
                           uniform_axis(-2e-3, 0.0, 2));
  for (std::size_t k = 0; k < arc.node_count(); ++k) {  // (angle, y, depth) -> the cylinder
    const double angle = arc.x[k], r = radius + arc.z[k];
    arc.x[k] = r * std::sin(angle);
    arc.z[k] = r * std::cos(angle) - radius;
  }
  // A point of the faceted surface at angle a: on the chord of its facet.
  auto on_surface = [&](double a) {
    const double lo = std::floor(a / 10.0) * 10.0 * degree, hi = lo + 10.0 * degree, t = (a * degree - lo) / (hi - lo);
    const std::array<double, 3> p{radius * ((1 - t) * std::sin(lo) + t * std::sin(hi)), 0.0,
                                  radius * ((1 - t) * std::cos(lo) + t * std::cos(hi)) - radius};
    const double mid = 0.5 * (lo + hi);
    return std::pair{p, std::array<double, 3>{std::sin(mid), 0.0, std::cos(mid)}};  // the facet's normal
  };
  for (const double centre : {5.0, 15.0, -25.0}) {
    const auto [p, n] = on_surface(centre);
    EXPECT_NEAR(push_angle(push_on_node(arc, p, n)), centre, 1e-6) << "facet centre " << centre;
  }
  for (const double edge : {10.0, 20.0, -10.0}) {
    const auto [p_before, n_before] = on_surface(edge - 0.1);
    const auto [p_after, n_after] = on_surface(edge + 0.1);
    const double before = push_angle(push_on_node(arc, p_before, n_before));
    const double after = push_angle(push_on_node(arc, p_after, n_after));
    EXPECT_NEAR(before, edge - 0.1, 0.01) << "just before the edge at " << edge;
    EXPECT_NEAR(after, edge + 0.1, 0.01) << "just after the edge at " << edge;
  }
}

TEST(ContactSmoothNormals, SharpEdgeKeepsTheFaceNormal) {
  // A flat block's top face meets its side at 90°, beyond the feature
  // angle: a node pressed in next to the edge is pushed straight up.
  Mesh block = make_box_mesh(uniform_axis(-2e-3, 2e-3, 4), uniform_axis(-1e-3, 1e-3, 2), uniform_axis(-2e-3, 0.0, 2));
  const std::array<double, 3> f = push_on_node(block, {1.95e-3, 0.0, 0.0}, {0.0, 0.0, 1.0});
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  EXPECT_NEAR(f[2], 1.0, 1e-12);
}

TEST(ContactContinuity, NodePressedDeeperThanAThinLayerKeepsItsFace) {
  // Half the top layer's depth is 0.1 mm: the depth limit of a new pair.
  // The bottom face's 9 nodes, pressed in steadily from 0 to 0.195 mm, stay
  // in contact all the way (each step adds 5 µm to a penetration of at
  // least 5 µm, well inside the continuing reach of twice the last one).
  const std::vector<std::size_t> pressed = drive_into_thin_layer(0.0, 40);
  for (std::size_t call = 1; call < pressed.size(); ++call)
    EXPECT_EQ(pressed[call], 9u) << "at " << 5.0 * call << " um";
  // A block that starts 0.15 mm inside is a new overlap beyond the limit
  // (nearer the layer's far side): no pair.
  EXPECT_EQ(drive_into_thin_layer(0.15e-3, 1)[0], 0u);
}

// A block pressed through the 0.2 mm top layer of a target and on past the
// layer below (target nodes held where they are: only the contact acts).
// The 3 × 3 nodes of that second layer under the block lie on no exterior
// face: a surface-only contact never sees them, and a nose that has pressed
// through a crushed layer coasts on through the target's interior (the
// EROSION_OFF 1400 m/s shot, README "Subcycling"). Every one of them must be
// a pair once the block's bottom has passed it, pushed out through that
// face (−z), with a penetration of the block's travel past the layer.
TEST(ContactContinuity, InteriorNodesInsideTheProjectileArePushedOut) {
  const double step = kDriveStep, dt = kDriveDt, layer = kThinLayer;
  Domain domain;
  assemble_block_over_thin_layer(domain, 0.3e-3, 1.7e-3, 0.0);
  PenetrationContact contact(domain, 0, 1, 0.0);
  State state = testing::fixed_step_state(domain, dt);
  const Body& body = domain.bodies[0];
  const Body& target_body = domain.bodies[1];
  std::vector<int> interior;  // the second layer's nodes under the block
  for (int j = 1; j <= 3; ++j)
    for (int i = 1; i <= 3; ++i)
      interior.push_back(static_cast<int>(target_body.first_node) + (1 * 5 + j) * 5 + i);
  const int calls = 60;  // the bottom travels to −0.3 mm
  for (int call = 0; call < calls; ++call) {
    contact.add_forces(state);
    contact.after_velocity(state);
    const double bottom = -step * call;
    int found = 0;
    for (std::size_t s = 0; s < contact.target_slaves().size(); ++s) {
      const int node = contact.target_slaves()[s];
      if (std::find(interior.begin(), interior.end(), node) == interior.end()) continue;
      const PenetrationContact::Pair& pair = contact.target_pairs()[s];
      if (pair.face < 0) continue;
      ++found;
      EXPECT_LT(pair.force[2], 0.0) << "node " << node << " at call " << call;
      EXPECT_NEAR(pair.penetration, layer - bottom, 1e-9) << "node " << node << " at call " << call;
    }
    // Past the layer by at least one step: every node under the block pairs.
    if (bottom < layer - 0.5 * step) EXPECT_EQ(found, 9) << "bottom at " << bottom << " m";
    if (bottom > layer) EXPECT_EQ(found, 0) << "bottom at " << bottom << " m";
    for (std::size_t n = body.first_node; n < body.last_node; ++n) domain.nodes.z[n] -= step;
  }
}

TEST(ContactImpact, BlockOnBlockConservesMomentumAndBoundsPenetration) {
  const DropResult r = drop_block(0.3);
  ASSERT_GT(r.cycles_in_contact, 3);  // the blocks did meet
  EXPECT_EQ(r.final_pairs, 0u);       // and have separated again
  // Momentum: the pair forces are equal and opposite with weights summing to
  // one, so Σ m v is conserved to round-off (measured ~1e-15); 0.1% of |p0|
  // is the brief's bound.
  EXPECT_LT(r.worst_momentum, 1e-3);
  // Penetration below 20% of the element depth, both ways and as the
  // contact itself reports it: the pass ignores pairs deeper than 50% (the
  // far-side rule), so a node past 20% is on its way to leaking. For 50 m/s
  // steel on steel the soft penalty (0.1 m/Δt²) allows ~3%.
  EXPECT_LT(r.projectile_depth, 0.2);
  EXPECT_LT(r.target_depth, 0.2);
  EXPECT_LT(r.reported_ratio, 0.2);
  // The impulse went through, and no more than energy allows: at least half
  // the striker's momentum (1-D wave theory for a shorter striker of the
  // same steel: all of it), at most what a rigid elastic bounce hands over,
  // 2 m_t/(m_p + m_t) — the most any energy-conserving collision can.
  EXPECT_GT(r.target_momentum_ratio, 0.5);
  EXPECT_LT(r.target_momentum_ratio, r.elastic_collision_ratio);
}

TEST(ContactImpact, FrictionlessPenaltyReturnsItsEnergy) {
  const DropResult r = drop_block(0.0);
  ASSERT_EQ(r.final_pairs, 0u);
  // While pressed the springs hold a large part of the impact energy...
  EXPECT_GT(r.peak_contact_work, 0.3 * r.initial_kinetic);
  // ...and give it back on separation: without friction the contact's net
  // work is what a discrete spring whose k changes with Δt and whose pairs
  // open and close between cycles leaves, measured 0.8% of the impact energy
  // (1.5% of what the springs held at their peak); 3% allows for it. A leaking
  // contact, or the one-sided booking −f·v_{n+1/2}·Δt (−24% here), fails.
  EXPECT_LT(std::abs(r.final_contact_work), 0.03 * r.initial_kinetic);
  EXPECT_LT(r.worst_momentum, 1e-3);
}

// A block pressed onto a held larger block by a constant body force g',
// sliding at 20 m/s: Coulomb friction decelerates it at μ·(m g')/m = μ g'.
TEST(ContactFriction, SlidingBlockDeceleratesAtMuTimesPressingForceOverMass) {
  const double mu = 0.3, g = 8.0e4, v0 = 20.0;  // g' in m/s²
  const BoxSpec slider{-15e-3, -5.2e-3, 0.0, 10e-3, 10e-3, 5e-3, 3, 3, 2};
  const BoxSpec base{-20e-3, -10e-3, -5e-3, 40e-3, 20e-3, 5e-3, 16, 8, 2};
  TwoBlockScene scene(slider, base, 0.0, mu);
  scene.set_velocity(0, v0, 0.0, 0.0);
  auto& nd = scene.domain.nodes;
  for (int j = 0; j <= base.cells_y; ++j)
    for (int i = 0; i <= base.cells_x; ++i) nd.constraint[scene.target_node(i, j, 0)] = kFixX | kFixY | kFixZ;
  scene.solver->initialize();
  const Body& body = scene.body(0);
  // Least-squares slope of the slider's centre-of-mass velocity after the
  // first 0.1 ms (the normal force rings about m g' while the slider
  // settles onto the penalty springs; the fit averages it over ~20 periods).
  const double t_start = 1e-4, t_end = 4e-4;
  double st = 0, sv = 0, stt = 0, stv = 0, samples = 0, min_velocity = v0;
  while (scene.solver->time() < t_end) {
    for (std::size_t n = body.first_node; n < body.last_node; ++n) nd.fz[n] -= nd.mass[n] * g;
    const StepFailure failure = scene.solver->step();
    ASSERT_FALSE(failure.failed) << failure.message;
    const double t = scene.solver->time(), v = scene.centre_velocity_x(0);
    min_velocity = std::min(min_velocity, v);
    if (t < t_start) continue;
    st += t;
    sv += v;
    stt += t * t;
    stv += t * v;
    samples += 1;
  }
  ASSERT_GT(samples, 100);
  ASSERT_GT(min_velocity, 0.0);  // still sliding: the kinetic law applies throughout
  const double slope = (samples * stv - st * sv) / (samples * stt - st * st);
  const double expected = -mu * g;
  // 5%: the brief's bound. What is left is the unaveraged part of the
  // normal-force ringing and the slider's slight pitch (friction at the
  // base tips it forward), neither of which changes the mean normal force.
  EXPECT_NEAR(slope, expected, 0.05 * std::abs(expected));
  std::printf("[ friction ] deceleration %.1f m/s^2, mu g' %.1f, ratio %.4f, max penetration %.4f h\n", -slope,
              -expected, slope / expected, scene.contact->stats().max_penetration_ratio);
}

// The neighbourhood lists (rebuilt only when the relative travel may have
// used up their allowance) must never miss a face or node that a full search
// of the target surface every cycle finds: the pair forces of a slider
// crossing several cells of its base are bitwise the same with a full search
// every cycle, a small allowance (a rebuild every few cycles) and the
// default one.
std::vector<double> slide_with_allowance(double allowance, long& refreshes) {
  const double g = 8.0e4, v0 = 20.0;
  const BoxSpec slider{-15e-3, -5.2e-3, 0.0, 10e-3, 10e-3, 5e-3, 3, 3, 2};
  const BoxSpec base{-20e-3, -10e-3, -5e-3, 40e-3, 20e-3, 5e-3, 16, 8, 2};
  TwoBlockScene scene(slider, base, 0.0, 0.3);
  scene.contact->set_neighbourhood_allowance(allowance);
  scene.set_velocity(0, v0, 0.0, 0.0);
  auto& nd = scene.domain.nodes;
  for (int j = 0; j <= base.cells_y; ++j)
    for (int i = 0; i <= base.cells_x; ++i) nd.constraint[scene.target_node(i, j, 0)] = kFixX | kFixY | kFixZ;
  scene.solver->initialize();
  std::vector<double> forces;
  const Body& body = scene.body(0);
  for (int cycle = 0; cycle < 600; ++cycle) {
    for (std::size_t n = body.first_node; n < body.last_node; ++n) nd.fz[n] -= nd.mass[n] * g;
    const StepFailure failure = scene.solver->step();
    EXPECT_FALSE(failure.failed) << failure.message;
    for (const auto* pairs : {&scene.contact->projectile_pairs(), &scene.contact->target_pairs()})
      for (const auto& pair : *pairs) {
        if (pair.face < 0) continue;
        forces.push_back(pair.face);
        forces.insert(forces.end(), pair.force, pair.force + 3);
      }
  }
  refreshes = scene.contact->stats().neighbourhood_searches;
  return forces;
}

TEST(ContactSearch, NeighbourhoodListsMissNothingAFullSearchFinds) {
  long every_cycle = 0, small = 0, standard = 0;
  const std::vector<double> full = slide_with_allowance(0.0, every_cycle);
  const std::vector<double> few = slide_with_allowance(0.1, small);
  const std::vector<double> normal = slide_with_allowance(PenetrationContact::kDefaultNeighbourhoodAllowance, standard);
  EXPECT_EQ(every_cycle, 600);
  EXPECT_GT(small, 5);  // the lists were rebuilt along the way, the slider moving 4 mm
  EXPECT_LT(standard, small);
  ASSERT_GT(full.size(), 4u * 600u * 8u);  // at least 8 pairs a cycle on average
  EXPECT_TRUE(full.size() == few.size() && std::memcmp(full.data(), few.data(), full.size() * sizeof(double)) == 0);
  EXPECT_TRUE(full.size() == normal.size() &&
              std::memcmp(full.data(), normal.data(), full.size() * sizeof(double)) == 0);
  std::printf("[ search ] full searches: every cycle %ld, allowance 0.1 faces %ld, default %ld (of 600 cycles)\n",
              every_cycle, small, standard);
}

// A quarter model (mirror planes x = 0 and y = 0) of a symmetric drop gives
// the full model's answer: the mirror-plane faces are boundary conditions,
// not contact surfaces (a projectile node near x = 0 would otherwise be
// pushed sideways by the target's x = 0 faces).
struct SymmetryRun {
  std::size_t projectile_faces, target_faces;
  double target_momentum_z, projectile_momentum_z;  // whole problem
};

SymmetryRun symmetric_drop(bool quarter) {
  const double h = 1e-3;
  const double lo = quarter ? 0.0 : -1.0;
  const int cells = quarter ? 1 : 2;
  const BoxSpec projectile{lo * 1.6 * h, lo * 1.6 * h, 0.02 * h, (quarter ? 1.6 : 3.2) * h, (quarter ? 1.6 : 3.2) * h,
                           h, 2 * cells, 2 * cells, 1};
  const BoxSpec target{lo * 4 * h, lo * 4 * h, -3 * h, (quarter ? 4 : 8) * h, (quarter ? 4 : 8) * h, 3 * h, 4 * cells,
                       4 * cells, 3};
  Domain domain;
  std::vector<Material> materials =
      assemble_domain(domain,
                      {BodyMesh{projectile.mesh(), testing::elastic_steel(), BodyRole::projectile, -30.0},
                       BodyMesh{target.mesh(), testing::elastic_steel(), BodyRole::target, 0.0}},
                      quarter ? SymmetryPlanes::quarter() : SymmetryPlanes{});
  Solver solver(domain);
  auto owned = std::make_unique<PenetrationContact>(domain, 0, 1, 0.3);
  PenetrationContact* contact = owned.get();
  solver.add(std::move(owned));
  solver.add(std::make_unique<ElementForces>(std::move(materials)));
  solver.initialize();
  long in_contact = 0;
  for (int cycle = 0; cycle < 80; ++cycle) {
    const StepFailure failure = solver.step();
    EXPECT_FALSE(failure.failed) << failure.message;
    in_contact += contact->stats().active_pairs > 0 ? 1 : 0;
  }
  EXPECT_GT(in_contact, 5);
  SymmetryRun r{contact->projectile_faces().exterior_faces().size(), contact->target_faces().exterior_faces().size(),
                0.0, 0.0};
  for (int b = 0; b < 2; ++b) {
    double p = 0.0;
    for (std::size_t n = domain.bodies[b].first_node; n < domain.bodies[b].last_node; ++n)
      p += domain.nodes.mass[n] * domain.nodes.vz[n];
    (b == 0 ? r.projectile_momentum_z : r.target_momentum_z) = domain.symmetry.factor() * p;
  }
  return r;
}

TEST(ContactSymmetry, QuarterModelMatchesFullModel) {
  const SymmetryRun full = symmetric_drop(false), quarter = symmetric_drop(true);
  // Exterior faces without the mirror planes: the projectile's 2×2×1 quarter
  // has 2·4 + 2·2 of its 16 faces off the planes, the target's 4×4×3 quarter
  // 2·16 + 2·12 of its 80.
  EXPECT_EQ(quarter.projectile_faces, 12u);
  EXPECT_EQ(quarter.target_faces, 56u);
  EXPECT_EQ(full.projectile_faces, 2u * 16u + 4u * 4u);
  // The momentum handed over, ×4, is the full model's: the meshes are mirror
  // images node for node, so what differs is the round-off of the generated
  // coordinates (not exact mirrors) and of the sums, measured 6e-10 of the
  // momentum; 5e-9 bounds it. Treating the mirror faces as surfaces gives 5%,
  // taking min(m_s, m_f) from the quarter's halved plane masses 1e-5, a
  // kink normal taken from one face instead of the pair 1e-8.
  const double scale = std::abs(full.projectile_momentum_z) + std::abs(full.target_momentum_z);
  EXPECT_NEAR(quarter.target_momentum_z, full.target_momentum_z, 5e-9 * scale);
  EXPECT_NEAR(quarter.projectile_momentum_z, full.projectile_momentum_z, 5e-9 * scale);
  EXPECT_LT(full.target_momentum_z, -0.1 * scale);  // the impact did happen
  std::printf("[ symmetry ] target p_z full %.15e quarter x4 %.15e (difference %.2g of the scale)\n",
              full.target_momentum_z, quarter.target_momentum_z,
              std::abs(full.target_momentum_z - quarter.target_momentum_z) / scale);
}

// Eroding an element in the target's top layer exposes the five faces it
// covered and removes its own top face; eroding the one below exposes the
// next floor.
TEST(ContactErosion, FaceTableFollowsErosionAndNewFaceContacts) {
  const double h = 1e-3;
  const BoxSpec target{0.0, 0.0, -3 * h, 4 * h, 4 * h, 3 * h, 4, 4, 3};
  // One small element inside the cell of the element to be eroded, its
  // bottom 5% of h below that element's floor.
  const BoxSpec projectile{1.25 * h, 1.25 * h, -1.05 * h, 0.5 * h, 0.5 * h, 0.5 * h, 1, 1, 1};
  TwoBlockScene scene(projectile, target, 0.0, 0.0);
  Domain& domain = scene.domain;
  PenetrationContact& contact = *scene.contact;
  const SurfaceFaces& faces = contact.target_faces();
  // A box of 4×4×3 cells has 2·16 + 4·12 exterior faces.
  EXPECT_EQ(faces.exterior_faces().size(), 80u);
  auto face_of = [&](int i0, int j0, int k0, int i1, int j1, int k1, int i2, int j2, int k2, int i3, int j3,
                     int k3) {
    return faces.find_face({scene.target_node(i0, j0, k0), scene.target_node(i1, j1, k1),
                            scene.target_node(i2, j2, k2), scene.target_node(i3, j3, k3)});
  };
  // Element (1,1,2): top face at k = 3, floor at k = 2, sides between.
  const int top = face_of(1, 1, 3, 2, 1, 3, 2, 2, 3, 1, 2, 3);
  const int floor = face_of(1, 1, 2, 2, 1, 2, 2, 2, 2, 1, 2, 2);
  const int side = face_of(2, 1, 2, 2, 2, 2, 2, 2, 3, 2, 1, 3);
  const int next_floor = face_of(1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1);
  ASSERT_GE(top, 0);
  ASSERT_GE(floor, 0);
  ASSERT_GE(side, 0);
  ASSERT_GE(next_floor, 0);
  EXPECT_TRUE(faces.is_exterior(top));
  EXPECT_FALSE(faces.is_exterior(floor));
  EXPECT_FALSE(faces.is_exterior(side));
  EXPECT_EQ(faces.live_owners(floor), 2);
  EXPECT_FALSE(faces.on_surface(scene.target_node(1, 1, 2)));

  const double dt = 1e-7;
  State state = testing::fixed_step_state(domain, dt);
  // Before erosion the projectile's nodes sit 1.05 h under the top face
  // (beyond the half-depth rule) and against interior faces: no contact.
  contact.add_forces(state);
  EXPECT_EQ(contact.stats().active_pairs, 0u);
  contact.after_velocity(state);

  auto erode = [&](int i, int j, int k) {
    const std::size_t e = scene.body(1).first_element + static_cast<std::size_t>((k * 4 + j) * 4 + i);
    domain.elements.alive[e] = 0;
    for (int c = 0; c < 8; ++c) {
      domain.elements.corner_fx[8 * e + c] = domain.elements.corner_fy[8 * e + c] =
          domain.elements.corner_fz[8 * e + c] = 0.0;
    }
    contact.on_element_eroded(domain, e);
  };
  erode(1, 1, 2);
  EXPECT_FALSE(faces.is_exterior(top));
  EXPECT_EQ(faces.live_owners(top), 0);
  EXPECT_TRUE(faces.is_exterior(floor));
  EXPECT_TRUE(faces.is_exterior(side));
  EXPECT_EQ(faces.exterior_faces().size(), 80u - 1u + 5u);
  EXPECT_TRUE(faces.on_surface(scene.target_node(1, 1, 2)));
  // The exposed floor is oriented from the element below it: outward is +z.
  {
    const int* f = faces.face_nodes(floor);
    const auto& nd = domain.nodes;
    const double ax = nd.x[f[2]] - nd.x[f[0]], ay = nd.y[f[2]] - nd.y[f[0]];
    const double bx = nd.x[f[3]] - nd.x[f[1]], by = nd.y[f[3]] - nd.y[f[1]];
    EXPECT_GT(ax * by - ay * bx, 0.0);
  }

  // The projectile's four bottom nodes now lie behind the exposed floor. At
  // rest they are in contact with it but not pushed: the overlap was made by
  // the erosion, not by an approach, and pushing it out would create energy.
  auto& nd = domain.nodes;
  contact.add_forces(state);
  EXPECT_EQ(contact.stats().projectile_pairs, 4u);
  EXPECT_EQ(contact.stats().normal_force, 0.0);
  contact.after_velocity(state);
  // Moving down into it (2 Δt v = 1e-4 m > the 5e-5 m overlap) they press it.
  const Body& striker = scene.body(0);
  for (std::size_t n = striker.first_node; n < striker.last_node; ++n) nd.vz[n] = -500.0;
  std::fill(nd.fz.begin(), nd.fz.end(), 0.0);
  contact.add_forces(state);
  EXPECT_EQ(contact.stats().projectile_pairs, 4u);
  EXPECT_EQ(contact.stats().target_pairs, 0u);
  int on_floor = 0;
  for (std::size_t s = 0; s < contact.projectile_slaves().size(); ++s) {
    const auto& pair = contact.projectile_pairs()[s];
    if (pair.face < 0) continue;
    EXPECT_EQ(pair.face, floor);
    EXPECT_NEAR(pair.penetration, 0.05 * h, 1e-9 * h);  // the floor is at −h, the nodes at −1.05 h
    EXPECT_GT(nd.fz[contact.projectile_slaves()[s]], 0.0);
    ++on_floor;
  }
  EXPECT_EQ(on_floor, 4);
  double sum[3] = {0, 0, 0};
  for (std::size_t n = 0; n < nd.size(); ++n) {
    sum[0] += nd.fx[n];
    sum[1] += nd.fy[n];
    sum[2] += nd.fz[n];
  }
  double magnitude = 0.0;
  for (int n = 0; n < 4; ++n) magnitude += std::abs(nd.fz[scene.projectile_node(n % 2, n / 2, 0)]);
  // Equal and opposite: the sum is round-off of the magnitude.
  EXPECT_LT(std::abs(sum[0]) + std::abs(sum[1]) + std::abs(sum[2]), 1e-12 * magnitude);
  EXPECT_LT(nd.fz[scene.target_node(1, 1, 2)], 0.0);  // the floor is pushed down
  contact.after_velocity(state);
  std::fill(nd.fx.begin(), nd.fx.end(), 0.0);
  std::fill(nd.fy.begin(), nd.fy.end(), 0.0);
  std::fill(nd.fz.begin(), nd.fz.end(), 0.0);

  // Eroding the element below removes the floor (no live owner) and exposes
  // the next one, 0.95 h under the projectile: contact ends.
  erode(1, 1, 1);
  EXPECT_FALSE(faces.is_exterior(floor));
  EXPECT_EQ(faces.live_owners(floor), 0);
  EXPECT_TRUE(faces.is_exterior(next_floor));
  EXPECT_EQ(faces.exterior_faces().size(), 84u - 1u + 5u);
  contact.add_forces(state);
  EXPECT_EQ(contact.stats().active_pairs, 0u);
  contact.after_velocity(state);
}

struct RunRecord {
  std::vector<double> x, vx, vy, vz, work, forces;
  std::vector<double> normal_force;  // per cycle
};

RunRecord contact_heavy_run(int threads) {
  omp_set_num_threads(threads);
  // Fine enough that the element pass exceeds its serial threshold (904
  // elements > 512): 506 projectile surface nodes, ~170 target nodes near it.
  const BoxSpec projectile{-7.1e-3, -6.8e-3, 0.02e-3, 14e-3, 14e-3, 2e-3, 14, 14, 2};
  const BoxSpec target{-10e-3, -10e-3, -2.5e-3, 20e-3, 20e-3, 2.5e-3, 16, 16, 2};
  TwoBlockScene scene(projectile, target, -200.0, 0.3);
  scene.set_velocity(0, 20.0, 10.0, -200.0);
  // Below its default (1024 slaves, the size at which two threads pay off
  // on shared cores) so that both passes run on the threads here.
  scene.contact->set_parallel_threshold(64);
  scene.solver->initialize();
  RunRecord record;
  std::size_t most_target_nodes = 0, most_pairs = 0;
  auto append = [&](const std::vector<PenetrationContact::Pair>& pairs) {
    for (const auto& pair : pairs) {
      if (pair.face < 0) continue;
      record.forces.push_back(pair.face);
      record.forces.insert(record.forces.end(), pair.force, pair.force + 3);
    }
  };
  for (int cycle = 0; cycle < 40; ++cycle) {
    const StepFailure failure = scene.solver->step();
    EXPECT_FALSE(failure.failed) << failure.message;
    // Every pair force of the cycle, in slave order.
    append(scene.contact->projectile_pairs());
    append(scene.contact->target_pairs());
    record.normal_force.push_back(scene.contact->stats().normal_force);
    most_target_nodes = std::max(most_target_nodes, scene.contact->stats().candidate_target_nodes);
    most_pairs = std::max(most_pairs, scene.contact->stats().active_pairs);
  }
  EXPECT_GT(scene.contact->projectile_slaves().size(), 64u);
  EXPECT_GT(most_target_nodes, 64u);
  EXPECT_GT(most_pairs, 100u);
  const auto& nd = scene.domain.nodes;
  record.x = nd.x;
  record.vx = nd.vx;
  record.vy = nd.vy;
  record.vz = nd.vz;
  record.work = scene.contact->work();
  return record;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ContactReproducibility, BitwiseIdenticalOnOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  const RunRecord one = contact_heavy_run(1);
  const RunRecord two = contact_heavy_run(2);
  omp_set_num_threads(saved);
  // Bitwise, not to a tolerance: DESIGN §7 asks for the same bits on any
  // thread count.
  EXPECT_TRUE(bitwise_equal(one.forces, two.forces));
  EXPECT_TRUE(bitwise_equal(one.normal_force, two.normal_force));
  EXPECT_TRUE(bitwise_equal(one.x, two.x));
  EXPECT_TRUE(bitwise_equal(one.vx, two.vx));
  EXPECT_TRUE(bitwise_equal(one.vy, two.vy));
  EXPECT_TRUE(bitwise_equal(one.vz, two.vz));
  EXPECT_TRUE(bitwise_equal(one.work, two.work));
  EXPECT_GT(one.forces.size(), 4000u);  // contact-heavy: > 1000 pair forces compared
}

}  // namespace
}  // namespace crater
