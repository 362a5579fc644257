#pragma once
// The history row of DESIGN §5: one value per name, in this order. The HDF5
// writer, the service's stream and the clients all key on these names.
#include <array>
#include <cstddef>
#include <string_view>

namespace crater {

inline constexpr std::array<std::string_view, 35> kHistoryNames = {
    "time",           "dt",                "projectile_velocity", "penetration_depth",
    "target_mass",    "sph_mass",          "lost_mass",           "active_particles",
    "eroded_elements", "kinetic_energy",   "internal_energy",     "hourglass_energy",
    "contact_energy", "eroded_energy",     "conversion_energy",   "external_work",
    "total_energy",   "energy_error",      "wall_time",           "cycle",
    // The resistance budget (penetration scene; 0 in rigid_wall). Axial
    // impulse on the projectile so far by source, N·s, positive against the
    // shot (its time derivative is the force): normal contact on the nose
    // face, on the shank, contact friction, SPH particle contact.
    "impulse_nose_contact", "impulse_shank_contact", "impulse_friction", "impulse_particle_contact",
    // Work done in the target's elements so far, J: hourglass forces, bulk
    // viscosity, the deviatoric stress (plastic flow) and the mean stress
    // (compaction), in elements within one projectile diameter of the nose
    // and in the rest.
    "work_hourglass_near", "work_hourglass_far", "work_viscosity_near", "work_viscosity_far",
    "work_deviatoric_near",   "work_deviatoric_far",   "work_volumetric_near", "work_volumetric_far",
    // The projectile in the target's frame (an oblique shot's drift and
    // turn): its centre-of-mass velocity into the target along the normal
    // (-z) and along the face toward +x, m/s, and its pitch, degrees: its
    // best-fit rotation about y since the start, positive turning its axis
    // away from the target normal.
    "projectile_velocity_normal", "projectile_velocity_tangential", "projectile_pitch"};

inline constexpr std::size_t kHistoryCount = kHistoryNames.size();

// Index of a history name, usable in constant expressions.
constexpr std::size_t history_index(std::string_view name) {
  for (std::size_t i = 0; i < kHistoryCount; ++i) {
    if (kHistoryNames[i] == name) return i;
  }
  return kHistoryCount;
}

using HistoryRow = std::array<double, kHistoryCount>;

}  // namespace crater
