// Nose shapes (DESIGN §4 Cylinder.nose): the meshed body against the
// analytic solid of revolution, every element sound, and the spec's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <cmath>
#include <cstdio>
#include <string>

#include "fem/hex_geometry.hpp"
#include "scene/body_shape.hpp"
#include "scene/spec.hpp"

namespace crater {
namespace {

constexpr double kDiameter = 5.385e-3, kRadius = 0.5 * kDiameter;  // m, the default FSP's
constexpr double kShank = 6.16e-3;                                 // m, behind the nose
constexpr double kDefaultElement = 7.5e-4;                         // m, the default mesh

struct Shape {
  std::string name, nose_json;
  double nose_length, nose_volume;        // analytic, computed here
  std::function<double(double)> radius;  // of the nose at height z above the tip
};

// Tangent ogive by Simpson's rule on π r(z)², r = √(ρ² − (L − z)²) − (ρ − R):
// independent of the closed form the library uses.
Shape ogive(double psi) {
  const double rho = psi * kDiameter, L = std::sqrt(2.0 * rho * kRadius - kRadius * kRadius);
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double z = L * i / n, r = std::sqrt(std::max(0.0, rho * rho - (L - z) * (L - z))) - (rho - kRadius);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * M_PI * r * r;
  }
  return {"ogive " + std::to_string(psi), R"({"ogive": {"caliberRadiusHead": )" + std::to_string(psi) + "}}", L,
          sum * L / (3.0 * n),
          [=](double z) { return std::sqrt(std::max(0.0, rho * rho - (L - z) * (L - z))) - (rho - kRadius); }};
}

Shape cone(double degrees) {
  const double L = kRadius / std::tan(degrees * M_PI / 180.0);
  return {"cone " + std::to_string(degrees), R"({"cone": {"halfAngle": )" + std::to_string(degrees) + "}}", L,
          M_PI * kRadius * kRadius * L / 3.0, [=](double z) { return kRadius * z / L; }};
}

std::vector<Shape> shapes() {
  return {{"hemisphere", R"({"hemisphere": {}})", kRadius, 2.0 / 3.0 * M_PI * kRadius * kRadius * kRadius,
           [](double z) { return std::sqrt(std::max(0.0, kRadius * kRadius - (kRadius - z) * (kRadius - z))); }},
          ogive(0.5), ogive(1.0), ogive(3.0), ogive(6.0), cone(20.0), cone(45.0), cone(70.0)};
}

v1::Body projectile(const Shape& shape) {
  const double length = shape.nose_length + kShank;
  const std::string json = R"({"penetration": {"projectile": {"cylinder": {"diameter": )" + std::to_string(kDiameter) +
                           R"(, "length": )" + std::to_string(length) + R"(, "nose": )" + shape.nose_json + "}}}}";
  return resolve_spec(parse_spec_json(json)).penetration().projectile();
}

double analytic_volume(const Shape& shape) {
  const double length = std::stod(std::to_string(shape.nose_length + kShank));  // as the spec wrote it
  return M_PI * kRadius * kRadius * (length - shape.nose_length) + shape.nose_volume;
}

// Corner Jacobians scaled by their edge lengths (1 for a cube, ≤ 0 inverted),
// the worst over the elements that touch the tip node and over the rest.
struct Quality {
  double tip = 1.0, rest = 1.0;
};
Quality scaled_jacobians(const Mesh& mesh) {
  static constexpr std::array<std::array<int, 3>, 8> kEdges{
      {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}}};
  Quality q;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* n = &mesh.connectivity[8 * e];
    bool touches_tip = false;
    double worst = 1.0;
    for (int c = 0; c < 8; ++c) {
      touches_tip |= std::hypot(mesh.x[n[c]], mesh.y[n[c]]) < 1e-12 && mesh.z[n[c]] < 1e-6;
      std::array<std::array<double, 3>, 3> v{};
      double lengths = 1.0;
      for (int k = 0; k < 3; ++k) {
        const int o = n[kEdges[c][k]];
        v[k] = {mesh.x[o] - mesh.x[n[c]], mesh.y[o] - mesh.y[n[c]], mesh.z[o] - mesh.z[n[c]]};
        lengths *= std::sqrt(v[k][0] * v[k][0] + v[k][1] * v[k][1] + v[k][2] * v[k][2]);
      }
      const double det = v[0][0] * (v[1][1] * v[2][2] - v[1][2] * v[2][1]) -
                         v[0][1] * (v[1][0] * v[2][2] - v[1][2] * v[2][0]) +
                         v[0][2] * (v[1][0] * v[2][1] - v[1][1] * v[2][0]);
      worst = std::min(worst, det / lengths);
    }
    (touches_tip ? q.tip : q.rest) = std::min(touches_tip ? q.tip : q.rest, worst);
  }
  return q;
}

TEST(NoseMesh, VolumeOfEveryNoseWithinHalfAPercentAtTheDefaultMesh) {
  for (const Shape& shape : shapes()) {
    const v1::Body body = projectile(shape);
    const Mesh quarter = mesh_body_shape(body, kDefaultElement, SymmetryPlanes::quarter());
    const double exact = analytic_volume(shape);
    // 0.5%: the issue's bound; a faceted nose without the κℓ²/12 offset and
    // the area-preserving rings misses by 1-3% at this mesh.
    EXPECT_NEAR(4.0 * mesh_volume(quarter) / exact, 1.0, 5e-3) << shape.name;
    std::printf("%-12s nose %.3f mm: meshed/analytic volume %.5f, %zu elements (quarter)\n", shape.name.c_str(),
                1e3 * shape.nose_length, 4.0 * mesh_volume(quarter) / exact, quarter.element_count());
    // The library's closed form agrees with the quadrature here.
    EXPECT_NEAR(body_volume(body) / exact, 1.0, 1e-6) << shape.name;
    EXPECT_DOUBLE_EQ(nose_profile(body.cylinder()).length(), shape.nose_length) << shape.name;
  }
}

TEST(NoseMesh, VolumeConvergesUnderRefinement) {
  for (const Shape& shape : shapes()) {
    const v1::Body body = projectile(shape);
    const double exact = analytic_volume(shape);
    const double coarse = std::abs(4.0 * mesh_volume(mesh_body_shape(body, 1.5e-3, SymmetryPlanes::quarter())) / exact - 1.0);
    const double fine = std::abs(4.0 * mesh_volume(mesh_body_shape(body, 3.75e-4, SymmetryPlanes::quarter())) / exact - 1.0);
    EXPECT_LT(fine, 2e-3) << shape.name << " coarse " << coarse;
  }
}

TEST(NoseMesh, NoElementIsInvertedOrFlattened) {
  for (const Shape& shape : shapes()) {
    const v1::Body body = projectile(shape);
    for (double h : {1.5e-3, kDefaultElement, 3.75e-4}) {
      const Quality q = scaled_jacobians(mesh_body_shape(body, h, SymmetryPlanes::quarter()));
      // 0.1: no corner closes below ~6° of a right angle's Jacobian; a
      // cylinder extruded onto a tangent nose (two faces of one element on
      // the smooth surface) reaches 0 at its shoulder. The elements at a
      // sharp tip are as pointed as the body is there: positive, and no
      // flatter than the tip's own solid angle allows (a 20° cone: ~0.13).
      EXPECT_GT(q.rest, 0.1) << shape.name << " h " << h;
      EXPECT_GT(q.tip, 0.1) << shape.name << " h " << h;
    }
  }
}

TEST(NoseMesh, HalfModelIsTwoQuartersOnThePositiveSideOfYZero) {
  // The oblique shot's half model: the whole body's y > 0 half, so exactly
  // two quarters' elements and volume, every node at y >= 0, and the nodes
  // the generators put at y ~ 1e-16 exactly on the plane.
  const SymmetryPlanes half{false, true};
  for (const Shape& shape : shapes()) {
    const v1::Body body = projectile(shape);
    const Mesh quarter = mesh_body_shape(body, kDefaultElement, SymmetryPlanes::quarter());
    const Mesh mesh = mesh_body_shape(body, kDefaultElement, half);
    EXPECT_EQ(mesh.element_count(), 2 * quarter.element_count()) << shape.name;
    EXPECT_EQ(static_cast<double>(mesh.element_count()), body_element_count(body, kDefaultElement, half));
    EXPECT_NEAR(mesh_volume(mesh), 2.0 * mesh_volume(quarter), 1e-12 * mesh_volume(mesh)) << shape.name;
    std::size_t on_plane = 0;
    for (std::size_t n = 0; n < mesh.node_count(); ++n) {
      EXPECT_GE(mesh.y[n], 0.0) << shape.name;
      on_plane += mesh.y[n] == 0.0 ? 1 : 0;
    }
    EXPECT_GT(on_plane, 0u) << shape.name;
  }
}

TEST(NoseMesh, FullModelIsFourQuartersAndItsOnlyOpenFacesAreTheSurface) {
  for (const Shape& shape : shapes()) {
    const v1::Body body = projectile(shape);
    const Mesh quarter = mesh_body_shape(body, kDefaultElement, SymmetryPlanes::quarter());
    const Mesh full = mesh_body_shape(body, kDefaultElement, SymmetryPlanes{});
    EXPECT_EQ(full.element_count(), 4 * quarter.element_count()) << shape.name;
    EXPECT_NEAR(mesh_volume(full), 4.0 * mesh_volume(quarter), 1e-12 * mesh_volume(full)) << shape.name;
    EXPECT_EQ(static_cast<double>(quarter.element_count()), body_element_count(body, kDefaultElement, SymmetryPlanes::quarter()));
    // A face that belongs to one element only is on the outside: the tail
    // plane, or the nose and shank within the surface's offsets (a few % of
    // R). A node the blocks failed to share would open faces inside.
    std::map<std::array<int, 4>, int> faces;
    static constexpr std::array<std::array<int, 4>, 6> kFaces{
        {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
    for (std::size_t e = 0; e < full.element_count(); ++e)
      for (const auto& f : kFaces) {
        std::array<int, 4> key{};
        for (int k = 0; k < 4; ++k) key[k] = full.connectivity[8 * e + f[k]];
        std::sort(key.begin(), key.end());
        ++faces[key];
      }
    const double length = body.cylinder().length();
    int open = 0;
    for (const auto& [key, count] : faces) {
      ASSERT_LE(count, 2) << shape.name;
      if (count == 2) continue;
      ++open;
      for (int node : key) {
        const double z = full.z[node], r = std::hypot(full.x[node], full.y[node]);
        if (z > length - 1e-12) continue;
        // Distance to the profile (nose sampled finely, then the shank).
        double distance = z >= shape.nose_length ? std::abs(r - kRadius) : 1.0;
        for (int i = 0; i <= 4000; ++i) {
          const double zi = shape.nose_length * i / 4000;
          distance = std::min(distance, std::hypot(r - shape.radius(zi), z - zi));
        }
        EXPECT_LT(distance, 0.05 * kRadius) << shape.name << " open face node at r " << r << ", z " << z;
      }
    }
    EXPECT_GT(open, 0);
  }
}

TEST(NoseMesh, BadNoseIsRefusedNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"({"ogive": {"caliberRadiusHead": 0.3}})", "penetration.projectile.cylinder.nose.ogive.caliber_radius_head"},
      {R"({"ogive": {}})", "penetration.projectile.cylinder.nose.ogive.caliber_radius_head"},
      {R"({"cone": {"halfAngle": 5}})", "penetration.projectile.cylinder.nose.cone.half_angle"},
      {R"({"cone": {"halfAngle": 0}})", "penetration.projectile.cylinder.nose.cone.half_angle"},
      // CRH 3 on the FSP is 8.9 mm long: longer than the 6.16 mm body.
      {R"({"ogive": {"caliberRadiusHead": 3}})", "penetration.projectile.cylinder.length"},
  };
  for (const auto& [nose, field] : cases) {
    try {
      resolve_spec(parse_spec_json(R"({"penetration": {"projectile": {"cylinder": {"nose": )" + nose + "}}}}"));
      ADD_FAILURE() << nose << " was accepted";
    } catch (const SpecError& error) {
      EXPECT_EQ(error.field(), field) << error.what();
    }
  }
}

}  // namespace
}  // namespace crater
