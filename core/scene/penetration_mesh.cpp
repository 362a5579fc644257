#include "scene/penetration_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "base/angles.hpp"
#include "mesh/mesh.hpp"
#include "scene/expected_penetration.hpp"

namespace crater {

double projectile_diameter(const v1::PenetrationScene& scene) {
  const auto& p = scene.projectile();
  if (p.has_cylinder()) return p.cylinder().diameter();
  return std::max(p.box().size_x(), p.box().size_y());
}

double impact_zone_depth(const v1::PenetrationScene& scene) {
  const double d = projectile_diameter(scene);
  const std::optional<ForrestalShot> shot = forrestal_shot(scene);
  if (!shot) return kZoneDepthInDiameters * d;
  return forrestal_upper_depth(*shot) + kZoneDepthMarginInDiameters * d;
}

namespace {

// 0 .. half, uniform to the zone then graded, when mirrored by a plane at 0;
// otherwise -half .. half, uniform from -zone_negative to zone_positive.
std::vector<double> lateral_axis(double half, double zone_negative, double zone_positive, double h, bool mirrored) {
  std::vector<double> positive = graded_axis(half, zone_positive, h, kGradingGrowth);
  if (mirrored) return positive;
  const std::vector<double> negative =
      zone_negative == zone_positive ? positive : graded_axis(half, zone_negative, h, kGradingGrowth);
  std::vector<double> axis;
  for (auto it = negative.rbegin(); it != negative.rend(); ++it) axis.push_back(-*it);
  axis.insert(axis.end(), positive.begin() + 1, positive.end());
  return axis;
}

}  // namespace

TargetAxes penetration_target_axes(const v1::PenetrationScene& scene, double h, const SymmetryPlanes& planes) {
  const auto& box = scene.target().box();
  const double d = projectile_diameter(scene), zone = kZoneRadiusInDiameters * d;
  const double zone_depth = impact_zone_depth(scene);
  // An oblique shot drifts toward +x as it goes down: the zone reaches as far
  // along x as its path would at the zone's depth.
  const double drift = zone_depth * std::tan(radians(scene.obliquity()));
  TargetAxes axes;
  axes.x = lateral_axis(0.5 * box.size_x(), zone, std::min(zone + drift, 0.5 * box.size_x()), h, planes.x);
  axes.y = lateral_axis(0.5 * box.size_y(), zone, zone, h, planes.y);
  const std::vector<double> depth = graded_axis(box.size_z(), zone_depth, h, kGradingGrowth);
  for (auto it = depth.rbegin(); it != depth.rend(); ++it) axes.z.push_back(-*it);
  return axes;
}

}  // namespace crater
