#pragma once
// The meridional profile of a projectile's nose: a curve of revolution from
// the tip (r = 0, z = 0) to the shoulder (r = R, z = nose length), where it
// meets the cylindrical shank. Flat, tangent ogive (the hemisphere is the
// ogive of CRH 0.5) and cone.
namespace crater {

struct NosePoint {
  double r, z;
};

class NoseProfile {
 public:
  static NoseProfile flat(double radius);
  // Tangent ogive of caliber-radius-head ψ = ogive radius / diameter (≥ 0.5).
  static NoseProfile ogive(double radius, double caliber_radius_head);
  static NoseProfile hemisphere(double radius) { return ogive(radius, 0.5); }
  // Cone of the given half-angle (radians) at the tip.
  static NoseProfile cone(double radius, double half_angle);

  bool is_flat() const { return kind_ == Kind::flat; }
  double radius() const { return radius_; }
  double length() const { return length_; }
  // Volume of the nose alone (tip to shoulder), analytic.
  double volume() const;
  // Point at arc-length fraction u ∈ [0, 1] (0: tip, 1: shoulder).
  NosePoint point(double u) const;
  // Outward unit normal and meridional curvature at u.
  NosePoint normal(double u) const;
  double curvature() const;
  // Arc-length fraction at height z ∈ [0, length] (bisection: z(u) rises).
  double fraction_at_height(double z) const;

 private:
  enum class Kind { flat, ogive, cone };
  Kind kind_ = Kind::flat;
  double radius_ = 0.0, length_ = 0.0;
  double ogive_radius_ = 0.0, tip_angle_ = 0.0;  // ogive: ρ and the arc's angle φ0
};

}  // namespace crater
