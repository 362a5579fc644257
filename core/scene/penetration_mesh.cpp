#include "scene/penetration_mesh.hpp"

#include <algorithm>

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

// 0 .. half, uniform to the zone then graded; mirrored for a full model.
std::vector<double> lateral_axis(double half, double zone, double h, bool quarter) {
  std::vector<double> positive = graded_axis(half, zone, h, kGradingGrowth);
  if (quarter) return positive;
  std::vector<double> axis;
  for (auto it = positive.rbegin(); it != positive.rend(); ++it) axis.push_back(-*it);
  axis.insert(axis.end(), positive.begin() + 1, positive.end());
  return axis;
}

}  // namespace

TargetAxes penetration_target_axes(const v1::PenetrationScene& scene, double h, bool quarter) {
  const auto& box = scene.target().box();
  const double d = projectile_diameter(scene);
  TargetAxes axes;
  axes.x = lateral_axis(0.5 * box.size_x(), kZoneRadiusInDiameters * d, h, quarter);
  axes.y = lateral_axis(0.5 * box.size_y(), kZoneRadiusInDiameters * d, h, quarter);
  const std::vector<double> depth = graded_axis(box.size_z(), impact_zone_depth(scene), h, kGradingGrowth);
  for (auto it = depth.rbegin(); it != depth.rend(); ++it) axes.z.push_back(-*it);
  return axes;
}

}  // namespace crater
