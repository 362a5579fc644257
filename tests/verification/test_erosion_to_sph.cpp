// Erosion into SPH: conversion conserves mass and momentum, the transition
// layer exchanges equal and opposite momentum, the paper's Figure 4
// specimen behaves as in Figures 4-5, and a run in which nothing erodes
// does no SPH work at all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "coupling/sph_coupling.hpp"
#include "erosion/element_erosion.hpp"
#include "fem/element_forces.hpp"
#include "solver/solver.hpp"
#include "verification/model_runner.hpp"

namespace crater {
namespace {

using testing::ModelRunner;

struct Totals {
  double mass = 0.0, px = 0.0, py = 0.0, pz = 0.0, kinetic = 0.0;
};

Totals totals(const Domain& d, const SphSystem& sph) {
  Totals t;
  const auto& n = d.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n.active[i]) continue;
    t.mass += n.mass[i];
    t.px += n.mass[i] * n.vx[i];
    t.py += n.mass[i] * n.vy[i];
    t.pz += n.mass[i] * n.vz[i];
    t.kinetic += 0.5 * n.mass[i] * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i] + n.vz[i] * n.vz[i]);
  }
  const auto& p = sph.particles();
  for (const int a : sph.active_particles()) {
    t.mass += p.mass[a];
    t.px += p.mass[a] * p.vx[a];
    t.py += p.mass[a] * p.vy[a];
    t.pz += p.mass[a] * p.vz[a];
    t.kinetic += 0.5 * p.mass[a] * (p.vx[a] * p.vx[a] + p.vy[a] * p.vy[a] + p.vz[a] * p.vz[a]);
  }
  return t;
}

// A 4x4x4 block of Table 1 concrete (full model, no wall) with a solver
// that converts into SPH.
struct Block {
  Domain domain;
  std::unique_ptr<Solver> solver;
  SphCoupling* sph = nullptr;
  ElementErosion* erosion = nullptr;

  Block() {
    BodyMesh body;
    body.mesh = make_box_mesh(uniform_axis(0, 4e-3, 4), uniform_axis(0, 4e-3, 4), uniform_axis(-4e-3, 0, 4));
    body.material = to_material(resolve_spec(parse_spec_json(R"({"rigidWall": {}})")).rigid_wall().body().material());
    std::vector<Material> materials = assemble_domain(domain, {body}, SymmetryPlanes{});
    solver = std::make_unique<Solver>(domain);
    auto s = std::make_shared<SphCoupling>(domain, 0, materials[0], RigidWall{});
    sph = s.get();
    auto e = std::make_unique<ElementErosion>(domain, std::vector<int>{0}, ErosionCriteria{});
    erosion = e.get();
    erosion->convert_into(sph);
    // The scene's cycle order (scene/model.cpp make_solver).
    solver->add(std::make_unique<SphForcesPackage>(s));
    solver->add(std::make_unique<ElementForces>(std::move(materials)));
    solver->add(std::move(e));
    solver->add(std::make_unique<SphStatePackage>(s));
    solver->initialize();
  }
  // Erodes one element through the real erosion path (its D_s set to 0).
  void erode(std::size_t element) {
    domain.elements.damage_strength[element] = 0.0;
    erosion->erode(domain, solver->initial_dt());
  }
};

TEST(SphConversion, ConservesMassAndMomentumToRoundOff) {
  Block block;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> speed(-50.0, 50.0);
  auto& n = block.domain.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) {
    n.vx[i] = speed(rng);
    n.vy[i] = speed(rng);
    n.vz[i] = speed(rng);
  }
  const Totals before = totals(block.domain, block.sph->system());
  block.erode(21);  // an interior element
  block.erode(63);  // a corner element: some of its nodes leave the model
  const Totals after = totals(block.domain, block.sph->system());
  ASSERT_EQ(block.sph->system().active_count(), 2u);
  const double p_scale = before.mass * 50.0;
  // Sums of a few hundred terms: round-off is ~1e-16 of the scale.
  EXPECT_NEAR(after.mass, before.mass, 1e-14 * before.mass);
  EXPECT_NEAR(after.px, before.px, 1e-14 * p_scale);
  EXPECT_NEAR(after.py, before.py, 1e-14 * p_scale);
  EXPECT_NEAR(after.pz, before.pz, 1e-14 * p_scale);
  // The internal motion a single particle cannot carry is booked.
  const double conversion = block.domain.erosion.conversion_energy;
  EXPECT_GT(conversion, 0.0);
  EXPECT_NEAR(after.kinetic + conversion, before.kinetic, 1e-12 * before.kinetic);
}

TEST(SphCoupling, ActiveParticleAndIntactElementsExchangeEqualAndOppositeMomentum) {
  Block block;
  // A top-corner element becomes a particle moving down into the block
  // at 100 m/s; the rest is at rest.
  block.erode(60);
  auto& p = block.sph->system().particles();
  const std::size_t particle = block.sph->particle_of(60);
  p.vz[particle] = -100.0;
  const Totals before = totals(block.domain, block.sph->system());
  for (int c = 0; c < 40; ++c) {
    const StepFailure f = block.solver->step();
    ASSERT_FALSE(f.failed) << f.message;
  }
  const Totals after = totals(block.domain, block.sph->system());
  const double scale = std::abs(before.pz);
  // The particle slowed down and the block took the momentum it lost.
  EXPECT_GT(p.vz[particle], -99.0);
  // Pair forces are antisymmetric and go to the nodes whole: round-off.
  EXPECT_NEAR(after.pz, before.pz, 1e-12 * scale);
  EXPECT_NEAR(after.px, before.px, 1e-12 * scale);
  EXPECT_NEAR(after.py, before.py, 1e-12 * scale);
}

// The paper's Figure 4 experiment: the default rigid-wall specimen (a
// 50 x 100 mm Table 1 concrete cylinder) dropped at 150 m/s on a rigid base.
struct Specimen {
  double shortening = 0.0, worst_fem_sph_mass_error = 0.0, final_fem_mass = 0.0, initial_mass = 0.0;
  double worst_energy = 0.0;
};

Specimen drop_specimen(const char* erosion) {
  ModelRunner run(std::string(R"({"rigidWall": {"impactVelocity": 150, "erosion": ")") + erosion +
                  R"("}, "numerics": {"endTime": 6e-4}})");
  Specimen s;
  s.initial_mass = run.value(run.sample(), "target_mass");
  run.sample_every(6e-4, 1e-5, [&](const HistoryRow& row) {
    const double fem_sph = run.value(row, "target_mass") + run.value(row, "sph_mass");
    s.worst_fem_sph_mass_error = std::max(s.worst_fem_sph_mass_error, std::abs(fem_sph - s.initial_mass) / s.initial_mass);
    s.worst_energy = std::max(s.worst_energy, std::abs(run.value(row, "energy_error")));
    return false;
  });
  const HistoryRow end = run.sample();
  s.shortening = run.value(end, "penetration_depth");
  s.final_fem_mass = run.value(end, "target_mass");
  return s;
}

TEST(Figure4, SpecimenOnRigidBaseInAllThreeModes) {
  const Specimen off = drop_specimen("EROSION_OFF");
  const Specimen del = drop_specimen("EROSION_DELETE");
  const Specimen sph = drop_specimen("EROSION_TO_SPH");
  std::printf("Figure 4 at 150 m/s: shortening off %.1f mm, delete %.1f mm, sph %.1f mm of 100 mm\n",
              off.shortening * 1e3, del.shortening * 1e3, sph.shortening * 1e3);
  std::printf("  FEM mass at the end: off %.4f, delete %.4f, sph %.4f of %.4f kg; energy error off %.2e sph %.2e\n",
              off.final_fem_mass, del.final_fem_mass, sph.final_fem_mass, off.initial_mass, off.worst_energy,
              sph.worst_energy);
  // Figure 5's three behaviours. Without erosion nothing leaves (exact).
  EXPECT_EQ(off.final_fem_mass, off.initial_mass);
  // Plain deletion loses most of the specimen (the paper: "almost falls onto
  // the base"): more than 90% of its mass and of its height.
  EXPECT_LT(del.final_fem_mass, 0.1 * del.initial_mass);
  EXPECT_GT(del.shortening, 0.9 * 0.1);
  // Into SPH: elements convert, FEM + SPH mass stays the initial mass.
  EXPECT_LT(sph.final_fem_mass, 0.5 * sph.initial_mass);
  EXPECT_LT(sph.worst_fem_sph_mass_error, 1e-12);
  // Without erosion the top ends near half height (the paper's Figure 4).
  EXPECT_GT(off.shortening, 0.3 * 0.1);
  EXPECT_LT(off.shortening, 0.7 * 0.1);
  // With SPH it ends close to the no-erosion result: within 10% of that
  // shortening (the particles carry the crushed matter's strength through a
  // different discretisation), while plain deletion is off by ~90%.
  EXPECT_NEAR(sph.shortening, off.shortening, 0.10 * off.shortening);
  EXPECT_LT(off.worst_energy, 0.01);
  EXPECT_LT(sph.worst_energy, 0.02);
}

using Collect = testing::CollectRows;

TEST(SphSkip, NothingErodedMeansNoParticleWork) {
  // An elastic bar never erodes: EROSION_TO_SPH must do exactly what
  // EROSION_DELETE does, with no particle step and no neighbour search.
  auto run = [](const char* erosion, Collect& collect) {
    const std::string spec = std::string(R"({"rigidWall": {"impactVelocity": 10, "erosion": ")") + erosion +
                             R"(", "body": {"cylinder": {"diameter": 0.01, "length": 0.05}, "material": {"density": 7850,)"
                             R"( "elastic": {"youngsModulus": 2e11, "poissonRatio": 0.3}}}}, "numerics": {"elementSize": 0.00125, "endTime": 2e-5}})";
    Simulation simulation(parse_spec_json(spec));
    const auto path = testing::unique_result_path(std::string("crater-skip-") + erosion);
    const RunResult result = simulation.run(path, &collect);
    EXPECT_EQ(result.status, RunStatus::completed) << result.message;
    std::filesystem::remove(path);
    std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
  };
  Collect sph, del;
  run("EROSION_TO_SPH", sph);
  run("EROSION_DELETE", del);
  ASSERT_EQ(sph.rows.size(), del.rows.size());
  for (std::size_t r = 0; r < sph.rows.size(); ++r)
    for (std::size_t k = 0; k < kHistoryCount; ++k)
      if (kHistoryNames[k] != "wall_time") EXPECT_EQ(sph.rows[r][k], del.rows[r][k]) << kHistoryNames[k];
  EXPECT_EQ(sph.rows.back()[history_index("active_particles")], 0.0);
}

}  // namespace
}  // namespace crater
