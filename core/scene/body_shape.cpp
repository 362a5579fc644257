#include "scene/body_shape.hpp"

#include <numbers>

#include "mesh/nosed_cylinder.hpp"
#include "scene/spec_estimates.hpp"

namespace crater {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}

NoseProfile nose_profile(const v1::Cylinder& cylinder) {
  const double radius = 0.5 * cylinder.diameter();
  const auto& nose = cylinder.nose();
  switch (nose.shape_case()) {
    case v1::Nose::kOgive:
      return NoseProfile::ogive(radius, nose.ogive().caliber_radius_head());
    case v1::Nose::kHemisphere:
      return NoseProfile::hemisphere(radius);
    case v1::Nose::kCone:
      return NoseProfile::cone(radius, nose.cone().half_angle() * kDegree);
    default:
      return NoseProfile::flat(radius);
  }
}

double body_volume(const v1::Body& body) {
  if (!body.has_cylinder()) return body.box().size_x() * body.box().size_y() * body.box().size_z();
  const NoseProfile nose = nose_profile(body.cylinder());
  const double r = nose.radius();
  return std::numbers::pi * r * r * (body.cylinder().length() - nose.length()) + nose.volume();
}

Mesh mesh_body_shape(const v1::Body& body, double h, bool quarter) {
  if (body.has_cylinder()) {
    const auto& c = body.cylinder();
    const CylinderCells cells = cylinder_cells(c.diameter(), c.length(), h);
    const NoseProfile nose = nose_profile(c);
    if (!nose.is_flat()) return make_nosed_cylinder_mesh(nose, c.length(), h, cells.across, cells.radial, quarter);
    return make_cylinder_mesh(0.5 * c.diameter(), uniform_axis(0.0, c.length(), cells.axial), cells.across,
                              cells.radial, quarter);
  }
  const auto& b = body.box();
  // A quarter model keeps x >= 0, y >= 0 of a box centred on the z axis.
  auto axis = [&](double size) {
    return quarter ? uniform_axis(0.0, 0.5 * size, cells_for(0.5 * size, h))
                   : uniform_axis(-0.5 * size, 0.5 * size, cells_for(size, h));
  };
  return make_box_mesh(axis(b.size_x()), axis(b.size_y()), uniform_axis(0.0, b.size_z(), cells_for(b.size_z(), h)));
}

double body_element_count(const v1::Body& body, double h, bool quarter) {
  if (body.has_cylinder()) {
    const auto& cyl = body.cylinder();
    const CylinderCells c = cylinder_cells(cyl.diameter(), cyl.length(), h);
    const NoseProfile nose = nose_profile(cyl);
    if (!nose.is_flat())
      return static_cast<double>(
          nosed_cylinder_element_count(nose_layout(nose, cyl.length(), h, c.radial), c.across, c.radial, quarter));
    return (quarter ? 1.0 : 4.0) * (c.across * c.across + 2.0 * c.across * c.radial) * c.axial;
  }
  const double f = quarter ? 0.5 : 1.0;
  return static_cast<double>(cells_for(f * body.box().size_x(), h)) * cells_for(f * body.box().size_y(), h) *
         cells_for(body.box().size_z(), h);
}

}  // namespace crater
