#pragma once
// The model's state: one structure of arrays for nodes, one for elements
// (LULESH's domain), plus the parts that say which material owns which
// contiguous range of elements. Everything is allocated once when the model
// is built; the cycle never allocates.
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <vector>

#include "base/archive.hpp"
#include "state/symmetry_planes.hpp"


namespace crater {

enum class BodyRole : std::uint8_t { projectile, target };

struct NodeArrays {
  std::vector<double> x, y, z;     // m, current position
  std::vector<double> vx, vy, vz;  // m/s, velocity at the half step
  std::vector<double> fx, fy, fz;  // N, total force of the step
  std::vector<double> mass;        // kg, lumped
  std::vector<std::uint8_t> constraint;
  std::vector<std::uint8_t> active;  // 0 once no live element holds the node
  // 1 where the element package advances the node itself (fem/subcycling):
  // the solver's update leaves it, and its force, alone. Derived state: the
  // package marks it again on a restore.
  std::vector<std::uint8_t> subcycled;
  // Node -> (element·8 + local corner) in a fixed order: the deterministic gather.
  std::vector<int> element_offsets, element_corners;

  std::size_t size() const { return x.size(); }
};

// One node's central-difference step with the force (fx, fy, fz):
// v += Δt_v f/m, a held component keeping its prescribed value, then
// x += Δt v. False when the velocity is not finite (it is stored anyway).
inline bool advance_node(NodeArrays& n, std::size_t i, double dt_velocity, double dt_position, double fx, double fy,
                         double fz) {
  const double inv_mass = 1.0 / n.mass[i];
  double vx = n.vx[i] + dt_velocity * fx * inv_mass;
  double vy = n.vy[i] + dt_velocity * fy * inv_mass;
  double vz = n.vz[i] + dt_velocity * fz * inv_mass;
  const std::uint8_t fixed = n.constraint[i];
  if (fixed & kFixX) vx = n.vx[i];
  if (fixed & kFixY) vy = n.vy[i];
  if (fixed & kFixZ) vz = n.vz[i];
  n.vx[i] = vx;
  n.vy[i] = vy;
  n.vz[i] = vz;
  n.x[i] += dt_position * vx;
  n.y[i] += dt_position * vy;
  n.z[i] += dt_position * vz;
  return std::isfinite(vx + vy + vz);
}

// The 2x2x2 Gauss points of selectively reduced elements: stress and
// history, point g of element e at 8e + g. Empty for one-point elements: the
// element package sizes it only when the formulation needs it.
struct GaussPointArrays {
  std::vector<double> stress[6];  // Pa
  std::vector<double> plastic_strain, damage, volumetric_strain_max, plastic_volumetric_strain;
  // One per element: 1 once a Gauss point of it inverted (det J ≤ 0 with the
  // element's volume still positive). Such an element is integrated at its
  // centre from then on, with the run's hourglass control, from the averages
  // its points left.
  std::vector<std::uint8_t> one_point;
  std::size_t size() const { return damage.size(); }
  void resize(std::size_t element_count) {
    one_point.assign(element_count, 0);
    for (auto& s : stress) s.assign(8 * element_count, 0.0);
    for (auto* a : {&plastic_strain, &damage, &volumetric_strain_max, &plastic_volumetric_strain})
      a->assign(8 * element_count, 0.0);
  }
};

struct ElementArrays {
  std::vector<int> connectivity;  // 8 per element
  std::vector<std::uint8_t> alive;
  std::vector<double> reference_volume, volume, mass, density;  // m^3, m^3, kg, kg/m^3
  std::vector<double> stress[6];                                  // Pa, xx yy zz xy yz zx
  std::vector<double> plastic_strain, damage, volumetric_strain_max, plastic_volumetric_strain;
  std::vector<double> pressure, sound_speed, damage_strength;  // Pa, m/s, Pa
  std::vector<double> internal_energy, hourglass_energy;       // J
  // J, the internal energy's work by mechanism, for the resistance budget
  // (booked, never read by the physics): bulk viscosity q, and the stress
  // power split into its deviatoric part (plastic flow, plus the small
  // elastic shear energy held) and its volumetric part (compaction, plus the
  // elastic volume energy held). Their sum is the internal energy's change.
  std::vector<double> viscous_work, deviatoric_work, volumetric_work;
  std::vector<double> stable_dt;                               // s
  std::vector<double> hourglass_force;  // N, 12 per element (stiffness forms; the physical one in the element frame)
  std::vector<double> corner_fx, corner_fy, corner_fz;         // N, 8 per element
  // Selectively reduced elements: the per-point state, of which the arrays
  // above hold the volume averages (stress, plastic strain, damage, μ
  // history, pressure, D_s) and the largest sound speed.
  GaussPointArrays points;
  std::size_t size() const { return alive.size(); }
};

// A contiguous range of elements of one material (the materials themselves
// are the element package's: state holds data only).
struct Part {
  std::size_t first_element = 0, last_element = 0;  // [first, last)
  int body = 0;
};

struct Body {
  BodyRole role = BodyRole::target;
  std::size_t first_node = 0, last_node = 0;
  std::size_t first_element = 0, last_element = 0;
  double initial_mass = 0.0;          // kg, of this model (not × symmetry)
  double initial_length = 0.0;        // m, extent along z
  double nose_length = 0.0;           // m, of a curved nose from its tip (0: flat)
  bool rigid = false;                 // moves as one rigid body; its elements do no work
  double axis[3] = {0.0, 0.0, -1.0};  // unit, from its tail to its nose at the start
};

enum class HourglassKind { viscous, stiffness, physical };
enum class ElementFormulation { one_point, selective_reduced };

// The element numerics of a run. No defaults here: the scene fills them,
// from the spec or from core/scene/defaults (defaults::fem_controls()),
// the one home of every default number.
struct FemControls {
  double time_step_scale = 0.0;
  double hourglass_coefficient = 0.0;
  HourglassKind hourglass = HourglassKind::viscous;
  ElementFormulation formulation = ElementFormulation::one_point;
  double bulk_q1 = 0.0, bulk_q2 = 0.0;
  double nonlocal_damage_length = 0.0;  // m, radius of the HJC damage average (fem/nonlocal_damage); 0: local
  // Elements whose step falls below this fraction of the median element
  // step at the start are subcycled (fem/subcycling); 0: one step for all.
  double subcycle_below = 0.0;
  double min_step_fraction = 1e-3;  // the step floor, × the run's first step (also of the subcycles' ticks)
};

// What erosion and conversion have taken out of the elements, whole model
// (not multiplied by the symmetry factor).
struct ErosionTotals {
  double lost_mass = 0.0;          // kg, removed with deleted elements
  double eroded_energy = 0.0;      // J, internal + kinetic energy of deleted elements
  double conversion_energy = 0.0;  // J, kinetic energy an SPH particle cannot carry
  long eroded_by_damage = 0, eroded_by_distortion = 0;
};

struct Domain {
  NodeArrays nodes;
  ElementArrays elements;
  std::vector<Part> parts;
  std::vector<Body> bodies;
  FemControls controls;
  ErosionTotals erosion;
  SymmetryPlanes symmetry;
};

// Every array and total of the domain, for checkpoints.
void persist(Archive& archive, Domain& domain);

// Sizes every array for the mesh's counts (zeros) and builds the node ->
// element gather table.
void allocate_domain(Domain& domain, std::size_t node_count, const std::vector<int>& connectivity);

}  // namespace crater
