// The closest point of a bilinear contact face (contact/face_projection):
// against a brute-force search over the face's parametric square.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/face_projection.hpp"

namespace crater {
namespace {

// |p − x(ξ, η)| minimised over a 401 × 401 grid of the square, then the
// spacing (0.005) bounds how far the grid's best is from the true one.
double brute_force_distance(const double p[3], const double x[4][3]) {
  double best = INFINITY;
  for (int a = 0; a <= 400; ++a)
    for (int b = 0; b <= 400; ++b) {
      const double xi = -1.0 + a * 0.005, eta = -1.0 + b * 0.005;
      const double w[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                           0.25 * (1 - xi) * (1 + eta)};
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double point = w[0] * x[0][d] + w[1] * x[1][d] + w[2] * x[2][d] + w[3] * x[3][d];
        d2 += (p[d] - point) * (p[d] - point);
      }
      best = std::min(best, std::sqrt(d2));
    }
  return best;
}

// The tip cap of the coarse (1.5 mm) CRH 3 ogive's quarter model, mm: the
// tip and three corners on the first ring, a strongly warped face.
constexpr double kCap[4][3] = {
    {0.0, 0.0, -6.10115}, {0.0, 2.232013, -2.091399}, {1.563169, 1.563169, -2.011448}, {2.232013, 0.0, -2.091399}};

TEST(FaceProjection, AnAcceptedProjectionIsTheClosestPointOfAWarpedFace) {
  // Points around the cap: near it, far off its diagonal corner (where
  // Gauss-Newton wandered and gave a gap of 0.05 mm for a point 2 mm away),
  // and inside.
  const double points[][3] = {{2.355264, 2.355264, -0.3317845}, {1.0, 1.0, -3.0}, {0.5, 0.8, -4.5},
                              {1.2, 1.2, -2.4},                 {0.3, 0.3, -5.0}, {1.9, 1.9, -1.2},
                              {0.8, 0.2, -3.3},                 {2.0, 2.0, -2.0}};
  int accepted = 0;
  for (const auto& p : points) {
    Projection proj;
    if (!project_on_face(p, kCap, proj)) continue;
    ++accepted;
    // The clamped (on-face) point differs from the grid's by at most
    // 0.005 of the parametric square times the longest tangent, ~0.03 mm.
    EXPECT_NEAR(std::abs(proj.gap), brute_force_distance(p, kCap), 0.03)
        << "point " << p[0] << " " << p[1] << " " << p[2];
  }
  EXPECT_GE(accepted, 5);  // most of them do project onto the face
}

}  // namespace
}  // namespace crater
