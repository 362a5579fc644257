#pragma once
// Small two-block scenes for the penetration contact tests: box meshes
// assembled into a Domain as projectile and target, a Solver with the
// contact attached, and the sums the tests compare against.
#include <cmath>
#include <memory>
#include <vector>

#include "contact/penetration_contact.hpp"
#include "fem/element_forces.hpp"
#include "mesh/mesh.hpp"
#include "scene/model.hpp"
#include "solver/solver.hpp"

namespace crater::testing {

inline constexpr double kSteelDensity = 7850.0, kSteelYoung = 2.0e11, kSteelPoisson = 0.3;

// A clock of a constant step dt, for driving one package by hand.
inline State fixed_step_state(Domain& domain, double dt) { return State{domain, Clock{0.0, dt, dt, dt, dt, 0}}; }

inline ElasticMaterial elastic_steel() { return ElasticMaterial{kSteelDensity, kSteelYoung, kSteelPoisson}; }

// A box of cells×cells×cells elements: [x0, x0+sx] × [y0, y0+sy] × [z0, z0+sz].
struct BoxSpec {
  double x0, y0, z0, size_x, size_y, size_z;
  int cells_x, cells_y, cells_z;
  Mesh mesh() const {
    return make_box_mesh(uniform_axis(x0, x0 + size_x, cells_x), uniform_axis(y0, y0 + size_y, cells_y),
                         uniform_axis(z0, z0 + size_z, cells_z));
  }
  int node(int i, int j, int k) const { return (k * (cells_y + 1) + j) * (cells_x + 1) + i; }
  double h_x() const { return size_x / cells_x; }
  double h_y() const { return size_y / cells_y; }
  double h_z() const { return size_z / cells_z; }
};

// Projectile (body 0) above target (body 1), both elastic steel.
struct TwoBlockScene {
  Domain domain;
  std::unique_ptr<Solver> solver;
  PenetrationContact* contact = nullptr;
  BoxSpec projectile_box, target_box;

  TwoBlockScene(const BoxSpec& projectile, const BoxSpec& target, double velocity_z, double friction)
      : projectile_box(projectile), target_box(target) {
    BodyMesh p{projectile.mesh(), elastic_steel(), BodyRole::projectile, velocity_z};
    BodyMesh t{target.mesh(), elastic_steel(), BodyRole::target, 0.0};
    std::vector<Material> materials = assemble_domain(domain, {p, t}, SymmetryPlanes{});
    solver = std::make_unique<Solver>(domain);
    auto owned = std::make_unique<PenetrationContact>(domain, 0, 1, friction);
    contact = owned.get();
    solver->add(std::move(owned));
    solver->add(std::make_unique<ElementForces>(std::move(materials)));
  }

  const Body& body(int index) const { return domain.bodies[static_cast<std::size_t>(index)]; }
  // Global node id of a node of one body's box.
  int projectile_node(int i, int j, int k) const {
    return static_cast<int>(body(0).first_node) + projectile_box.node(i, j, k);
  }
  int target_node(int i, int j, int k) const {
    return static_cast<int>(body(1).first_node) + target_box.node(i, j, k);
  }

  void set_velocity(int body_index, double vx, double vy, double vz) {
    const Body& b = body(body_index);
    for (std::size_t n = b.first_node; n < b.last_node; ++n) {
      domain.nodes.vx[n] = vx;
      domain.nodes.vy[n] = vy;
      domain.nodes.vz[n] = vz;
    }
  }

  // Σ m v over the active nodes of [first, last).
  std::array<double, 3> momentum(std::size_t first, std::size_t last) const {
    const NodeArrays& n = domain.nodes;
    std::array<double, 3> p{0.0, 0.0, 0.0};
    for (std::size_t i = first; i < last; ++i) {
      if (!n.active[i]) continue;
      p[0] += n.mass[i] * n.vx[i];
      p[1] += n.mass[i] * n.vy[i];
      p[2] += n.mass[i] * n.vz[i];
    }
    return p;
  }
  std::array<double, 3> total_momentum() const { return momentum(0, domain.nodes.size()); }
  double body_mass(int index) const {
    double m = 0.0;
    for (std::size_t i = body(index).first_node; i < body(index).last_node; ++i) m += domain.nodes.mass[i];
    return m;
  }
  double centre_velocity_x(int index) const {
    return momentum(body(index).first_node, body(index).last_node)[0] / body_mass(index);
  }
};

}  // namespace crater::testing
