#pragma once
// Every default of DESIGN §4 lives here, and nowhere else.
#include <optional>
#include <string>
#include <string_view>

#include "crater/v1/job.pb.h"
#include "state/domain.hpp"

namespace crater::defaults {

// The paper's penetration shot.
inline constexpr double kPenetrationVelocity = 500.0;        // m/s
inline constexpr double kPenetrationFriction = 0.2;
inline constexpr double kPenetrationObliquity = 0.0;  // degrees: normal incidence
inline constexpr double kMaxObliquity = 80.0;        // degrees: beyond it the shot grazes the face
inline constexpr double kProjectileDiameter = 5.385e-3;      // m, STANAG 2920 FSP
inline constexpr double kProjectileLength = 6.16e-3;         // m, gives 1.102 g of Table 2 steel
inline constexpr double kTargetSize = 0.1;                   // m, concrete cube
inline constexpr double kPenetrationElementSize = 7.5e-4;    // m, impact zone (README: convergence)
inline constexpr double kPenetrationEndTime = 1.5e-4;        // s

// The rigid-wall scene: the paper's Figure 4 concrete specimen on a rigid base.
inline constexpr double kWallVelocity = 100.0;               // m/s
inline constexpr double kWallFriction = 0.0;
inline constexpr double kSpecimenDiameter = 0.05;            // m
inline constexpr double kSpecimenLength = 0.1;               // m
inline constexpr int kCellsAcrossBody = 10;                  // default element size = smallest dimension / 10

inline constexpr double kTimeStepScale = 0.9;                // LS-DYNA TSSFAC
inline constexpr double kHourglassCoefficient = 0.1;         // LS-DYNA QH
inline constexpr double kPhysicalHourglassCoefficient = 1.0; // HOURGLASS_PHYSICAL: exact bending
inline constexpr double kBulkQ1 = 1.5, kBulkQ2 = 0.06;      // LS-DYNA bulk viscosity
inline constexpr double kMinStepFraction = 1e-3;
inline constexpr double kEnergyErrorLimit = 0.5;
inline constexpr double kMaxMemoryGb = 8.0;
inline constexpr double kHistoryInterval = 1e-6;             // s

// The element numerics above, for a domain assembled before (or without)
// a spec's numerics are applied.
FemControls fem_controls();

v1::Material table2_steel();
v1::Material table1_concrete();

// Named materials a spec may select with Material.preset (their sources are
// in defaults.cpp); nullopt for a name that is not one of them.
std::optional<v1::Material> named_material(std::string_view name);
// The names, comma-separated, for an error message.
std::string material_names();

}  // namespace crater::defaults
