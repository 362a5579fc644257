// A single hexahedron of Table 2 steel pulled, reversed and pushed in
// uniaxial stress, against the 1-D bilinear isotropic-hardening curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem/hex_geometry.hpp"
#include "scene/model.hpp"
#include "fem/element_forces.hpp"
#include "solver/solver.hpp"

namespace crater {
namespace {

// The 1-D bilinear model with isotropic hardening, integrated exactly on a
// piecewise-linear strain path: the analytic curve of the test.
struct Bilinear1D {
  double young, yield, plastic_modulus;
  double stress = 0.0, plastic = 0.0, hardening = 0.0;  // hardening: accumulated |ε_p|
  void strain_by(double d_strain) {
    const double trial = stress + young * d_strain;
    const double flow = yield + plastic_modulus * hardening;
    if (std::abs(trial) <= flow) {
      stress = trial;
      return;
    }
    const double d_plastic = (std::abs(trial) - flow) / (young + plastic_modulus);
    stress = std::copysign(flow + plastic_modulus * d_plastic, trial);
    hardening += d_plastic;
  }
};

TEST(J2Element, UniaxialLoadUnloadReverseFollowsBilinearCurve) {
  const double e = 2.0e11, nu = 0.3, yield = 9.9e8, tangent = 1.5e10, side = 1e-3;
  BodyMesh body;
  body.mesh = make_box_mesh(uniform_axis(0, side, 1), uniform_axis(0, side, 1), uniform_axis(0, side, 1));
  body.material = BilinearPlasticMaterial{7850.0, e, nu, yield, tangent};
  Domain domain;
  std::vector<Material> materials = assemble_domain(domain, {body}, SymmetryPlanes{});
  auto& n = domain.nodes;
  std::vector<int> top;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (n.x[i] == 0.0) n.constraint[i] |= kFixX;  // symmetry planes: free lateral contraction
    if (n.y[i] == 0.0) n.constraint[i] |= kFixY;
    n.constraint[i] |= kFixZ;                      // z prescribed on every node: bottom 0, top driven
    if (n.z[i] > 0.5 * side) top.push_back(static_cast<int>(i));
  }
  Solver solver(domain);
  solver.add(std::make_unique<ElementForces>(std::move(materials)));
  solver.initialize();
  // Strain rate 10/s: the top moves at 1 cm/s, so the ringing of the sudden
  // start is ρ c v ≈ 0.4 MPa, 4e-4 of yield.
  const double rate = 10.0;
  Bilinear1D reference{e, yield, e * tangent / (e - tangent)};
  const double targets[] = {0.02, -0.01, 0.005};
  double worst = 0.0;
  double log_strain = 0.0;
  for (double target : targets) {
    const double direction = target > log_strain ? 1.0 : -1.0;
    while ((target - log_strain) * direction > 0.0) {
      const double length = n.z[top[0]];
      for (int t : top) n.vz[t] = direction * rate * length;
      for (std::size_t i = 0; i < n.size(); ++i) if (n.z[i] < 0.5 * side) n.vz[i] = 0.0;
      const StepFailure failure = solver.step();
      ASSERT_FALSE(failure.failed) << failure.message;
      const double new_log_strain = std::log(n.z[top[0]] / side);
      reference.strain_by(new_log_strain - log_strain);
      log_strain = new_log_strain;
      const double sz = domain.elements.stress[2][0];
      worst = std::max(worst, std::abs(sz - reference.stress) / std::max(std::abs(reference.stress), yield));
    }
  }
  // 0.5%: the bound. The hypoelastic Jaumann rate under coaxial
  // stretching integrates exactly to log strain, so what remains is the
  // dynamic ringing (4e-4) and the one-step lag of the explicit update.
  EXPECT_LT(worst, 0.005);
  // The path really went plastic both ways.
  EXPECT_GT(reference.hardening, 0.02);
  EXPECT_NEAR(domain.elements.plastic_strain[0], reference.hardening, 0.005 * reference.hardening);
  std::printf("J2 element: worst relative stress error %.2e, plastic strain %.4f (analytic %.4f)\n", worst,
              domain.elements.plastic_strain[0], reference.hardening);
}

}  // namespace
}  // namespace crater
