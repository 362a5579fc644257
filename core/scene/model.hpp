#pragma once
// JobSpec (resolved) -> the solver's model: meshes, parts, initial state,
// walls, symmetry planes and the run's times. The only place that reads the
// proto on the solver side.
#include <array>
#include <memory>

#include <vector>

#include "contact/rigid_wall.hpp"
#include "crater/v1/job.pb.h"
#include "materials/material.hpp"
#include "mesh/mesh.hpp"
#include "state/domain.hpp"

namespace crater {

enum class SceneKind { penetration, rigid_wall };

class ElementForces;
class RigidWallContact;
class PenetrationContact;
class SphCoupling;
class ElementErosion;
class TargetWorkBudget;

// Typed views of the packages a scene built (null: not in this scene), for
// the sampler, the stop rules and the tests. The solver owns them.
struct ScenePackages {
  ElementForces* elements = nullptr;
  RigidWallContact* wall = nullptr;
  PenetrationContact* contact = nullptr;
  SphCoupling* sph = nullptr;
  ElementErosion* erosion = nullptr;
  TargetWorkBudget* budget = nullptr;
};

struct Model {
  SceneKind scene = SceneKind::rigid_wall;
  Domain domain;
  std::vector<Material> materials;  // one per part of the domain
  ScenePackages packages;           // filled by make_solver
  RigidWall wall;
  v1::ErosionMode erosion = v1::EROSION_OFF;
  double impact_velocity = 0.0;  // m/s
  double end_time = 0.0, history_interval = 0.0, field_interval = 0.0;  // s
  double min_step_fraction = 1e-3;
  double energy_error_limit = 0.5;
  int projectile_body = 0;  // the body whose velocity and depth are reported
  int target_body = -1;     // the eroding body of the penetration scene
  double friction = 0.0;
  double target_depth = 0.0;  // m, thickness of the target along z (perforation)
  // The projectile's node positions in the x-z plane as built, from its
  // first node: the reference of its pitch.
  std::vector<double> projectile_start_x, projectile_start_z;
  // Per body: the density its mesh ran with and the density its material
  // was written with (they differ when Body.mass scaled it).
  std::vector<double> density, written_density;
};

// Throws SpecError for a spec the solver cannot build (e.g. a scene not yet
// available). `resolved` must come from resolve_spec.
std::unique_ptr<Model> build_model(const v1::JobSpec& resolved);

Material to_material(const v1::Material& spec);

class Solver;
// The solver for a model with the packages its scene needs, in cycle order:
// SPH forces (EROSION_TO_SPH), penetration contact (penetration), element
// forces, the rigid wall (rigid_wall), erosion (unless EROSION_OFF), SPH
// state; and the step floor. Fills model.packages.
std::unique_ptr<Solver> make_solver(Model& model);

// One body's mesh with its material and initial velocity, before assembly.
struct BodyMesh {
  Mesh mesh;
  Material material;
  BodyRole role = BodyRole::target;
  double velocity_z = 0.0;  // m/s
  double written_density = 0.0;  // kg/m^3, the spec's, before Body.mass scaled it
  double nose_length = 0.0;      // m, of a curved nose (0: flat or a box)
  bool rigid = false;            // Body.rigid
  std::array<double, 3> axis{0.0, 0.0, -1.0};  // unit, from its tail to its nose
  double velocity_x = 0.0;       // m/s, an oblique shot's drift toward +x
};

// Assembles bodies into the domain: arrays, parts, masses, symmetry planes.
// Returns the material of each part.
std::vector<Material> assemble_domain(Domain& domain, const std::vector<BodyMesh>& bodies,
                                      const SymmetryPlanes& planes);

}  // namespace crater
