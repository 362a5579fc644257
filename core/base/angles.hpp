#pragma once
// Angles: specs speak degrees (obliquity, a cone's half-angle), the solver radians.
#include <numbers>

namespace crater {

inline constexpr double radians(double degrees) { return degrees * (std::numbers::pi / 180.0); }

}  // namespace crater
