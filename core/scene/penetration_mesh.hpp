#pragma once
// Sizing of the penetration scene's meshes, shared by the builder and the
// memory estimate (DESIGN §4): the target is uniform at element_size in an
// impact zone around the shot line, graded geometrically to its faces; the
// projectile is an O-grid cylinder at the same size.
#include <vector>

#include "crater/v1/job.pb.h"
#include "state/symmetry_planes.hpp"

namespace crater {

struct TargetAxes {
  std::vector<double> x, y, z;  // m, node coordinates along each axis
};

// Impact zone relative to the projectile diameter: wide enough for the
// crater around the shot line (3.6 d across in the 500 m/s shot, README).
// Its depth is the expected penetration, the upper edge of the Forrestal
// band (DESIGN §8.1, with the projectile's own nose factor), plus a margin
// for the crushed layer ahead of the nose, or the whole slab when that is
// thinner. A target Forrestal does not cover (not HJC, or a box projectile)
// takes the fixed depth.
inline constexpr double kZoneRadiusInDiameters = 2.5;
inline constexpr double kZoneDepthMarginInDiameters = 1.0;
inline constexpr double kZoneDepthInDiameters = 6.0;

// The impact zone's depth below the target's top face (m), before the
// target's own thickness clips it.
double impact_zone_depth(const v1::PenetrationScene& scene);
// Cell-to-cell growth outside the zone: 15% keeps the graded elements
// smooth enough not to reflect the outgoing wave.
inline constexpr double kGradingGrowth = 1.15;

double projectile_diameter(const v1::PenetrationScene& scene);

// Target of a box shape (x, y centred on the shot line, top face z = 0),
// the positive side of each of `planes`. An oblique shot's zone reaches
// further toward +x, where its path drifts.
TargetAxes penetration_target_axes(const v1::PenetrationScene& scene, double element_size,
                                   const SymmetryPlanes& planes);

}  // namespace crater
