// SPH neighbour search (core/sph/neighbour_grid, SphSystem): the pairs equal
// a brute-force O(N²) search, for a random cloud with active, bound and
// inactive particles, with mirror images, and for clusters 1 km apart.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "materials/elastic.hpp"
#include "sph/sph_system.hpp"

namespace crater {
namespace {

using Partner = std::pair<int, int>;  // (particle, mirror bits)

const ElasticMaterial kSteel{7850.0, 2.0e11, 0.3};

void fill_particle(ParticleArrays& p, std::size_t i, double x, double y, double z, double h) {
  p.x[i] = x;
  p.y[i] = y;
  p.z[i] = z;
  p.h[i] = p.h0[i] = h;
  p.mass[i] = 7850.0 * 1e-9;
  p.density[i] = 7850.0;
  p.sound_speed[i] = kSteel.initial_sound_speed();
}

// Neighbours of every real entry, in particle terms. Only active entries
// have lists; a bound particle's partners are the active lists that hold
// it: active a finding the image M(b) of bound b is b's pair with M(a).
std::vector<std::set<Partner>> lists_of(const SphSystem& system) {
  std::vector<std::set<Partner>> out(system.particles().size());
  const SphEntries& e = system.entries();
  const NeighbourLists& lists = system.neighbour_lists();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!e.real[i] || e.bound[i]) {
      EXPECT_EQ(lists.begin(i), lists.end(i)) << "only active entries get a list";
      continue;
    }
    for (int k = lists.begin(i); k < lists.end(i); ++k) {
      const int j = lists.neighbours[k];
      const bool inserted = out[e.source[i]].insert({e.source[j], e.mirror[j]}).second;
      EXPECT_TRUE(inserted) << "duplicate neighbour";
      if (e.bound[j]) EXPECT_TRUE(out[e.source[j]].insert({e.source[i], e.mirror[j]}).second) << "duplicate pair";
    }
  }
  return out;
}

// The same by testing every pair: i active finds every other active and
// bound particle and every image, i bound finds active particles and their
// images, within factor·(h_i + h_j).
std::vector<std::set<Partner>> brute_force(const ParticleArrays& p, const SphControls& c) {
  std::vector<std::set<Partner>> out(p.size());
  const double factor = 1.0 + c.search_skin;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.state[i] == ParticleState::inactive) continue;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p.state[j] == ParticleState::inactive) continue;
      if (p.state[i] == ParticleState::bound && p.state[j] == ParticleState::bound) continue;
      for (int mirror = 0; mirror < 4; ++mirror) {
        if ((mirror & kMirrorX) && !c.symmetry.x) continue;
        if ((mirror & kMirrorY) && !c.symmetry.y) continue;
        if (mirror == 0 && i == j) continue;
        const double xj = (mirror & kMirrorX) ? -p.x[j] : p.x[j];
        const double yj = (mirror & kMirrorY) ? -p.y[j] : p.y[j];
        const double dx = p.x[i] - xj, dy = p.y[i] - yj, dz = p.z[i] - p.z[j];
        const double reach = factor * (p.h[i] + p.h[j]);
        if (dx * dx + dy * dy + dz * dz < reach * reach) out[i].insert({static_cast<int>(j), mirror});
      }
    }
  }
  return out;
}

void expect_equal_lists(const SphSystem& system) {
  const auto found = lists_of(system);
  const auto expected = brute_force(system.particles(), system.controls());
  std::set<int> bound_expected;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i], expected[i]) << "particle " << i;
    pairs += expected[i].size();
    if (system.particles().state[i] == ParticleState::bound && !expected[i].empty())
      bound_expected.insert(static_cast<int>(i));
    for (const Partner& partner : found[i])
      EXPECT_FALSE(system.particles().state[i] == ParticleState::bound &&
                   system.particles().state[partner.first] == ParticleState::bound)
          << "bound-bound pair " << i << "-" << partner.first;
  }
  EXPECT_GT(pairs, 0u);
  const std::set<int> participants(system.bound_participants().begin(),
                                   system.bound_participants().end());
  EXPECT_EQ(participants, bound_expected) << "bound participants = bound within reach of an active";
  EXPECT_EQ(participants.size(), system.bound_participants().size());
}

// Smoothing lengths uniform in [h_lo, h_hi], or log-uniform when `log_h`.
SphSystem random_cloud(std::size_t count, SphControls controls, unsigned seed, double h_lo = 1.0e-3,
                       double h_hi = 1.6e-3, bool log_h = false) {
  SphSystem system(count, controls);
  ParticleArrays& p = system.particles();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> where(0.0, 0.02), size(h_lo, h_hi), u(0.0, 1.0);
  for (std::size_t i = 0; i < count; ++i) {
    const double h = log_h ? h_lo * std::pow(h_hi / h_lo, u(random)) : size(random);
    fill_particle(p, i, where(random), where(random), where(random) - 0.01, h);
    const double roll = u(random);
    if (roll < 0.3) system.activate(i);
    else if (roll < 0.85) p.state[i] = ParticleState::bound;
  }
  return system;
}

TEST(SphNeighbours, RandomCloudMatchesBruteForce) {
  // 1500 particles (above the parallel threshold), 30% active, 55% bound.
  SphControls controls;
  SphSystem system = random_cloud(1500, controls, 7);
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  expect_equal_lists(system);
  EXPECT_FALSE(system.grid().hashed());
  // Every bound participant passes the coupling code's pre-test.
  const ParticleArrays& p = system.particles();
  for (const int b : system.bound_participants())
    EXPECT_TRUE(system.within_reach_of_active(p.x[b], p.y[b], p.z[b], p.h[b])) << b;
}

TEST(SphNeighbours, ExactSupportWithoutSkinAndWithMirrorPlanes) {
  SphControls controls;
  controls.search_skin = 0.0;  // lists are then exactly the pairs with r < 2 h_ij
  controls.symmetry.x = controls.symmetry.y = true;
  SphSystem system = random_cloud(1200, controls, 11);
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  expect_equal_lists(system);
}

TEST(SphNeighbours, SmoothingLengthsOverAFactorOfTwentyMatchBruteForce) {
  // h log-uniform over 0.3–6 mm (a graded mesh, compressed and expanded
  // particles): five levels of the grid, each scanned by every searcher,
  // fine ones by coarse searchers over many of their cells. With and
  // without mirror planes.
  for (const bool mirrors : {false, true}) {
    SphControls controls;
    controls.symmetry.x = controls.symmetry.y = mirrors;
    SphSystem system = random_cloud(1500, controls, 23, 0.3e-3, 6.0e-3, true);
    ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
    EXPECT_GE(system.grid().level_count(), 4);
    expect_equal_lists(system);
  }
}

TEST(SphNeighbours, AFewCoarseParticlesAmongFineOnesMatchBruteForce) {
  // Every 60th particle at 3.5 × the others' h (3.5–5.6 mm): two levels
  // of about 10 points, tested point by point rather than scanned.
  SphSystem system = random_cloud(1200, SphControls{}, 29);
  ParticleArrays& p = system.particles();
  for (std::size_t i = 0; i < p.size(); i += 60) p.h[i] = p.h0[i] = 3.5 * p.h[i];
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  EXPECT_EQ(system.grid().level_count(), 3);
  expect_equal_lists(system);
}

TEST(SphNeighbours, BoundParticlesFarFromActiveOnesTakeNoPart) {
  // An active pair and two rows of bound particles: one row within reach,
  // one far beyond it.
  SphSystem system(8);
  ParticleArrays& p = system.particles();
  const double h = 1.2e-3;
  fill_particle(p, 0, 0.0, 0.0, 0.0, h);
  fill_particle(p, 1, 1e-3, 0.0, 0.0, h);
  system.activate(0);
  system.activate(1);
  for (std::size_t i = 2; i < 5; ++i) {
    fill_particle(p, i, (static_cast<double>(i) - 2.0) * 1e-3, 1e-3, 0.0, h);  // near
    p.state[i] = ParticleState::bound;
  }
  for (std::size_t i = 5; i < 8; ++i) {
    fill_particle(p, i, (static_cast<double>(i) - 5.0) * 1e-3, 0.05, 0.0, h);  // 50 mm away
    p.state[i] = ParticleState::bound;
  }
  ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
  EXPECT_EQ(std::set<int>(system.bound_participants().begin(), system.bound_participants().end()),
            (std::set<int>{2, 3, 4}));
  for (std::size_t k = 0; k < system.entries().size(); ++k)
    EXPECT_LT(system.entries().source[k], 5) << "far bound particles are not even candidates";
  expect_equal_lists(system);
  // The coupling code's O(1) pre-test agrees.
  for (std::size_t i = 2; i < 8; ++i)
    EXPECT_EQ(system.within_reach_of_active(p.x[i], p.y[i], p.z[i], p.h[i]), i < 5) << i;
}

TEST(SphNeighbours, ClustersOneKilometreApartStayBoundedInMemory) {
  // Two 10×10×10 lattices of 1 mm spacing, 1 km apart along every axis: a
  // dense grid would need (1000 m / 2.5 mm)³ ≈ 6e16 cells.
  // With one smoothing length; with every fourth particle at 2.5× it (two
  // levels, each hashed); and with the second cluster all at 2.5× (two
  // dense levels 1 km apart: each searcher passes over the other by its box).
  for (const int variant : {0, 1, 2}) {
    const double coarse = variant == 0 ? 1.2e-3 : 3.0e-3;
    const int side = 10;
    const std::size_t count = 2 * side * side * side;
    SphSystem system(count);
    ParticleArrays& p = system.particles();
    std::size_t n = 0;
    for (int cluster = 0; cluster < 2; ++cluster)
      for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j)
          for (int k = 0; k < side; ++k, ++n) {
            const double offset = cluster * 1000.0;
            const bool is_coarse = variant == 2 ? cluster == 1 : (i + 2 * j) % 4 == 0;
            const double h = is_coarse ? coarse : 1.2e-3;
            fill_particle(p, n, offset + i * 1e-3, offset + j * 1e-3, offset + k * 1e-3, h);
            if ((i + j + k) % 3 == 0) p.state[n] = ParticleState::bound;
            else system.activate(n);
          }
    ASSERT_TRUE(system.update_state(0.0, Material{kSteel}).ok());
    EXPECT_EQ(system.grid().hashed(), variant != 2);
    EXPECT_EQ(system.grid().level_count(), variant == 0 ? 1 : 2);
    // Each level's hash table is the next power of two at or above 2·its points (at least 1024).
    EXPECT_LE(system.grid().bucket_count(), 4 * system.entries().size() + 1024 * system.grid().level_count());
    expect_equal_lists(system);
  }
}

TEST(SphNeighbours, AbsurdSpreadIsRefusedWithAMessage) {
  SphSystem system(2);
  fill_particle(system.particles(), 0, 0.0, 0.0, 0.0, 1e-3);
  fill_particle(system.particles(), 1, 1e7, 0.0, 0.0, 1e-3);  // 10 000 km
  system.activate(0);
  system.activate(1);
  const SphStateResult result = system.update_state(0.0, Material{kSteel});
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.message.find("spread"), std::string::npos) << result.message;
}

TEST(SphNeighbours, UnwrittenBoundParticleInReachIsNamed) {
  SphSystem system(3);
  ParticleArrays& p = system.particles();
  fill_particle(p, 0, 0.0, 0.0, 0.0, 1.2e-3);
  fill_particle(p, 1, 1e-3, 0.0, 0.0, 1.2e-3);
  system.activate(0);
  system.activate(1);
  p.state[2] = ParticleState::bound;  // at the origin, density 0: never written
  p.h[2] = 1.2e-3;
  p.element[2] = 42;
  const SphStateResult result = system.update_state(0.0, Material{kSteel});
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.message.find("bound SPH particle 2 (element 42)"), std::string::npos)
      << result.message;
}

TEST(SphNeighbours, NothingActiveCostsNothing) {
  SphSystem system(1000);
  for (std::size_t i = 0; i < 1000; ++i) {
    fill_particle(system.particles(), i, 1e-3 * static_cast<double>(i), 0.0, 0.0, 1.2e-3);
    system.particles().state[i] = ParticleState::bound;
  }
  const SphStateResult result = system.update_state(1e-7, Material{kSteel});
  EXPECT_TRUE(result.ok());
  EXPECT_TRUE(std::isinf(result.stable_dt));
  EXPECT_EQ(system.entries().size(), 0u);
  EXPECT_TRUE(system.bound_participants().empty());
  system.add_pair_forces();
  EXPECT_EQ(system.integrate_active(1e-7, 1e-7), -1);
  EXPECT_EQ(system.particle_steps(), 0);
  for (std::size_t i = 0; i < 1000; ++i) EXPECT_EQ(system.particles().fx[i], 0.0);
}

}  // namespace
}  // namespace crater
