#include "contact/face_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crater {

namespace {
// Parametric tolerance of "the projection lies on the face".
constexpr double kOnFaceTolerance = 5e-3;
// Steps are capped at half the square, so a far point cannot jump off it:
// on a parallelogram Newton's step is exact, and a projection at |ξ| or
// |η| up to 2 takes at most 4 capped steps and one to confirm; a warped
// face takes a few more.
constexpr int kProjectionIterations = 16;
constexpr double kLongestStep = 0.5;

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
  // The closest point minimises |r|²/2. Its Hessian is the metric [a b; b c]
  // less r·x_ξη off the diagonal (x_ξξ = x_ηη = 0 on a bilinear face).
  // Gauss-Newton drops that term and converges only while |r|·|x_ξη| is
  // below the metric: a point a face size off a warped face (an ogive's tip
  // cap) leaves it wandering, and its last iterate gave a gap along a
  // normal that does not pass through the point. Full Newton, steps capped
  // at half the square, and no answer unless it settles.
  double twist[3];
  for (int d = 0; d < 3; ++d) twist[d] = 0.25 * (x[0][d] - x[1][d] + x[2][d] - x[3][d]);
  double xi = 0.0, eta = 0.0;
  double t_xi[3], t_eta[3], r[3];
  bool settled = false;
  for (int iteration = 0; iteration < kProjectionIterations && !settled; ++iteration) {
    tangents_and_residual(p, x, xi, eta, t_xi, t_eta, r);
    const double a = t_xi[0] * t_xi[0] + t_xi[1] * t_xi[1] + t_xi[2] * t_xi[2];
    const double c = t_eta[0] * t_eta[0] + t_eta[1] * t_eta[1] + t_eta[2] * t_eta[2];
    const double metric_b = t_xi[0] * t_eta[0] + t_xi[1] * t_eta[1] + t_xi[2] * t_eta[2];
    const double g_xi = t_xi[0] * r[0] + t_xi[1] * r[1] + t_xi[2] * r[2];
    const double g_eta = t_eta[0] * r[0] + t_eta[1] * r[1] + t_eta[2] * r[2];
    double b = metric_b - (r[0] * twist[0] + r[1] * twist[1] + r[2] * twist[2]);
    double det = a * c - b * b;
    if (!(det > 0.0)) {  // not convex here: the Gauss-Newton (metric) step
      b = metric_b;
      det = a * c - b * b;
    }
    if (!(det > 0.0) || !(a > 0.0)) return false;
    double d_xi = (c * g_xi - b * g_eta) / det;
    double d_eta = (a * g_eta - b * g_xi) / det;
    const double longest = std::max(std::abs(d_xi), std::abs(d_eta));
    if (longest > kLongestStep) {
      d_xi *= kLongestStep / longest;
      d_eta *= kLongestStep / longest;
    }
    xi += d_xi;
    eta += d_eta;
    if (std::abs(xi) > 2.0 || std::abs(eta) > 2.0) return false;
    settled = std::abs(d_xi) + std::abs(d_eta) < 1e-10;
  }
  if (!settled) return false;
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

bool project_on_boundary(const double p[3], const double x[4][3], const double outward[3], Projection& out) {
  // Edge k runs from corner k to corner k+1; along it (ξ, η) go from the
  // first corner's to the second's.
  static constexpr double kCornerXi[4] = {-1, 1, 1, -1}, kCornerEta[4] = {-1, -1, 1, 1};
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const double* a = x[k];
    const double* b = x[(k + 1) % 4];
    const double edge[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double length2 = edge[0] * edge[0] + edge[1] * edge[1] + edge[2] * edge[2];
    if (!(length2 > 0.0)) continue;
    const double t =
        std::clamp(((p[0] - a[0]) * edge[0] + (p[1] - a[1]) * edge[1] + (p[2] - a[2]) * edge[2]) / length2, 0.0, 1.0);
    const double r[3] = {p[0] - a[0] - t * edge[0], p[1] - a[1] - t * edge[1], p[2] - a[2] - t * edge[2]};
    const double distance = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (!(distance < best)) continue;
    best = distance;
    const int next = (k + 1) % 4;
    out.xi = kCornerXi[k] + t * (kCornerXi[next] - kCornerXi[k]);
    out.eta = kCornerEta[k] + t * (kCornerEta[next] - kCornerEta[k]);
    out.gap = distance;
    for (int d = 0; d < 3; ++d) out.normal[d] = distance > 0.0 ? r[d] / distance : 0.0;
  }
  if (!(best > 0.0) || !std::isfinite(best)) return false;
  return out.normal[0] * outward[0] + out.normal[1] * outward[1] + out.normal[2] * outward[2] > 0.0;
}

}  // namespace crater
