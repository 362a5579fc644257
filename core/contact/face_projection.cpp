#include "contact/face_projection.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

namespace {
// Parametric tolerance of "the projection lies on the face".
constexpr double kOnFaceTolerance = 5e-3;

// The face's tangents x_ξ, x_η at (ξ, η) and the residual p − x(ξ, η).
void tangents_and_residual(const double p[3], const double x[4][3], double xi, double eta, double* t_xi,
                           double* t_eta, double* r) {
  for (int d = 0; d < 3; ++d) {
    t_xi[d] = 0.25 * ((1 - eta) * (x[1][d] - x[0][d]) + (1 + eta) * (x[2][d] - x[3][d]));
    t_eta[d] = 0.25 * ((1 - xi) * (x[3][d] - x[0][d]) + (1 + xi) * (x[2][d] - x[1][d]));
    const double point = 0.25 * ((1 - xi) * (1 - eta) * x[0][d] + (1 + xi) * (1 - eta) * x[1][d] +
                                 (1 + xi) * (1 + eta) * x[2][d] + (1 - xi) * (1 + eta) * x[3][d]);
    r[d] = p[d] - point;
  }
}

}  // namespace

bool project_on_face(const double p[3], const double x[4][3], Projection& out) {
  double xi = 0.0, eta = 0.0;
  double t_xi[3], t_eta[3], r[3];
  for (int iteration = 0; iteration < 8; ++iteration) {
    tangents_and_residual(p, x, xi, eta, t_xi, t_eta, r);
    const double a = t_xi[0] * t_xi[0] + t_xi[1] * t_xi[1] + t_xi[2] * t_xi[2];
    const double b = t_xi[0] * t_eta[0] + t_xi[1] * t_eta[1] + t_xi[2] * t_eta[2];
    const double c = t_eta[0] * t_eta[0] + t_eta[1] * t_eta[1] + t_eta[2] * t_eta[2];
    const double g_xi = t_xi[0] * r[0] + t_xi[1] * r[1] + t_xi[2] * r[2];
    const double g_eta = t_eta[0] * r[0] + t_eta[1] * r[1] + t_eta[2] * r[2];
    const double det = a * c - b * b;
    if (!(det > 0.0)) return false;
    const double d_xi = (c * g_xi - b * g_eta) / det;
    const double d_eta = (a * g_eta - b * g_xi) / det;
    xi += d_xi;
    eta += d_eta;
    if (std::abs(xi) > 2.0 || std::abs(eta) > 2.0) return false;
    if (std::abs(d_xi) + std::abs(d_eta) < 1e-10) break;
  }
  const double limit = 1.0 + kOnFaceTolerance;
  if (std::abs(xi) > limit || std::abs(eta) > limit) return false;
  xi = std::clamp(xi, -1.0, 1.0);
  eta = std::clamp(eta, -1.0, 1.0);
  tangents_and_residual(p, x, xi, eta, t_xi, t_eta, r);
  double n[3] = {t_xi[1] * t_eta[2] - t_xi[2] * t_eta[1], t_xi[2] * t_eta[0] - t_xi[0] * t_eta[2],
                 t_xi[0] * t_eta[1] - t_xi[1] * t_eta[0]};
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(length > 0.0)) return false;
  for (double& component : n) component /= length;
  out.xi = xi;
  out.eta = eta;
  out.gap = r[0] * n[0] + r[1] * n[1] + r[2] * n[2];
  for (int d = 0; d < 3; ++d) out.normal[d] = n[d];
  return true;
}

}  // namespace crater
