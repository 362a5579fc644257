#pragma once
// Which mirror planes a shot's model keeps (DESIGN §4): the meshes, the
// memory estimate and the assembled domain all take it from here.
#include "crater/v1/job.pb.h"
#include "state/symmetry_planes.hpp"

namespace crater {

// None for a full model; y = 0 alone for an oblique penetration shot (the
// plane that holds the velocity and the projectile's axis); otherwise the
// quarter model's x = 0 and y = 0. `spec` must be resolved.
SymmetryPlanes model_symmetry(const v1::JobSpec& spec);

// The projectile's tilt from the target normal, rad (0 outside penetration).
double obliquity_radians(const v1::JobSpec& spec);

}  // namespace crater
