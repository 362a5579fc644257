#include "scene/model_symmetry.hpp"

#include "base/angles.hpp"

namespace crater {

SymmetryPlanes model_symmetry(const v1::JobSpec& spec) {
  if (spec.numerics().full_model()) return SymmetryPlanes{};
  if (obliquity_radians(spec) > 0.0) return SymmetryPlanes{false, true};
  return SymmetryPlanes{true, true};
}

double obliquity_radians(const v1::JobSpec& spec) {
  return spec.has_penetration() ? radians(spec.penetration().obliquity()) : 0.0;
}

}  // namespace crater
