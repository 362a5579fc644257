#include "mesh/nose_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crater {

NoseProfile NoseProfile::flat(double radius) {
  NoseProfile p;
  p.radius_ = radius;
  return p;
}

NoseProfile NoseProfile::ogive(double radius, double caliber_radius_head) {
  NoseProfile p;
  p.kind_ = Kind::ogive;
  p.radius_ = radius;
  // The arc of radius ρ = 2ψR is centred at (R − ρ, L) and tangent to the
  // shank at the shoulder, so L = √(2ρR − R²) = R √(4ψ − 1).
  p.ogive_radius_ = 2.0 * caliber_radius_head * radius;
  p.length_ = std::sqrt(2.0 * p.ogive_radius_ * radius - radius * radius);
  p.tip_angle_ = std::asin(std::min(1.0, p.length_ / p.ogive_radius_));
  return p;
}

NoseProfile NoseProfile::cone(double radius, double half_angle) {
  NoseProfile p;
  p.kind_ = Kind::cone;
  p.radius_ = radius;
  p.length_ = radius / std::tan(half_angle);
  return p;
}

double NoseProfile::volume() const {
  const double R = radius_, L = length_;
  switch (kind_) {
    case Kind::flat:
      return 0.0;
    case Kind::cone:
      return std::numbers::pi * R * R * L / 3.0;
    case Kind::ogive: {
      // π ∫ r² dz with r = c + √(ρ² − w²), w = L − z, c = R − ρ.
      const double rho = ogive_radius_, c = R - rho;
      const double circle_area = L * std::sqrt(rho * rho - L * L) + rho * rho * std::asin(L / rho);
      return std::numbers::pi * (c * c * L + c * circle_area + rho * rho * L - L * L * L / 3.0);
    }
  }
  return 0.0;
}

NosePoint NoseProfile::point(double u) const {
  switch (kind_) {
    case Kind::flat:
      return {u * radius_, 0.0};
    case Kind::cone:
      return {u * radius_, u * length_};
    case Kind::ogive: {
      const double phi = tip_angle_ * (1.0 - u);
      return {radius_ - ogive_radius_ + ogive_radius_ * std::cos(phi), length_ - ogive_radius_ * std::sin(phi)};
    }
  }
  return {0.0, 0.0};
}

NosePoint NoseProfile::normal(double u) const {
  switch (kind_) {
    case Kind::flat:
      return {0.0, -1.0};
    case Kind::cone: {
      const double norm = std::hypot(length_, radius_);
      return {length_ / norm, -radius_ / norm};
    }
    case Kind::ogive: {
      const double phi = tip_angle_ * (1.0 - u);
      return {std::cos(phi), -std::sin(phi)};
    }
  }
  return {0.0, -1.0};
}

double NoseProfile::curvature() const { return kind_ == Kind::ogive ? 1.0 / ogive_radius_ : 0.0; }

double NoseProfile::fraction_at_height(double z) const {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (point(mid).z < z ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace crater
