// SPH particle-step grind time (DESIGN §7): a block of active HJC concrete
// particles (default 37³ = 50 653, spacing 1 mm, h = 1.2 mm) under a
// converging velocity field, a ring of bound particles around it, run
// through the full cycle (pair forces, leapfrog, neighbour search + state).
// Reports µs per particle-step and the share of the neighbour search, on
// one thread and on two (or on --threads only), and the two-thread speed-up;
// each figure also as one JSON line (`make bench`, CRATER_COMMIT names the build).
//
//   bench_sph [--side N] [--cycles N] [--threads N]
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "materials/hjc.hpp"
#include "scene/defaults.hpp"
#include "scene/model.hpp"
#include "sph/sph_system.hpp"

namespace {

const char* commit() {
  const char* c = std::getenv("CRATER_COMMIT");
  return c ? c : "";
}

// µs per particle-step of `cycles` full cycles on `threads`; < 0 on failure.
double particle_step(int side, int cycles, int threads) {
  omp_set_num_threads(threads);
  using namespace crater;
  const HjcMaterial concrete = std::get<HjcMaterial>(to_material(defaults::table1_concrete()));
  // The block plus two layers of bound particles on its four sides and bottom.
  const int outer = side + 4;
  const std::size_t count = static_cast<std::size_t>(outer) * outer * (side + 2);
  SphControls controls;
  controls.symmetry = SymmetryPlanes{};
  SphSystem system(count, controls);
  ParticleArrays& p = system.particles();
  const double spacing = 1e-3, centre = 0.5 * side * spacing;
  std::size_t n = 0;
  for (int i = -2; i < side + 2; ++i)
    for (int j = -2; j < side + 2; ++j)
      for (int k = -2; k < side; ++k, ++n) {
        p.x[n] = (i + 0.5) * spacing;
        p.y[n] = (j + 0.5) * spacing;
        p.z[n] = (k + 0.5) * spacing;
        p.density[n] = concrete.density;
        p.mass[n] = concrete.density * spacing * spacing * spacing;
        p.h[n] = p.h0[n] = 1.2 * spacing;
        p.sound_speed[n] = concrete.initial_sound_speed();
        const bool inside = i >= 0 && i < side && j >= 0 && j < side && k >= 0;
        if (inside) {
          p.vx[n] = -200.0 * (p.x[n] - centre) / centre;
          p.vy[n] = -200.0 * (p.y[n] - centre) / centre;
          p.vz[n] = -200.0 * (p.z[n] - centre) / centre;
          system.activate(n);
        } else {
          p.state[n] = ParticleState::bound;
        }
      }
  SphStateResult state = system.update_state(0.0, Material{concrete});
  double dt = state.stable_dt, previous = dt;
  const double start = omp_get_wtime();
  double best_cycle = 1e300;
  for (int c = 0; c < cycles; ++c) {
    const double cycle_start = omp_get_wtime();
    system.add_pair_forces();
    system.integrate_active(0.5 * (previous + dt), dt);
    state = system.update_state(dt, Material{concrete});
    if (!state.ok()) {
      std::fprintf(stderr, "failed: %s (particle %ld)\n", state.message.c_str(), state.first_bad_particle);
      return -1.0;
    }
    previous = dt;
    dt = state.stable_dt;
    best_cycle = std::min(best_cycle, omp_get_wtime() - cycle_start);
  }
  const double wall = omp_get_wtime() - start;
  const double steps = static_cast<double>(system.active_count()) * cycles;
  const double neighbours = system.time_neighbours(), forces = system.time_forces();
  std::printf("threads %d  active %zu  bound participants %zu  entries %zu  neighbours/particle %.1f\n",
              omp_get_max_threads(), system.active_count(), system.bound_participants().size(),
              system.entries().size(),
              static_cast<double>(system.neighbour_lists().neighbours.size()) /
                  static_cast<double>(system.entries().size()));
  // The best cycle filters out interference from other work on shared cores.
  std::printf("grind %.3f us/particle-step (best cycle %.3f)  neighbour search %.0f%%, forces+state %.0f%%  wall %.3f s\n",
              1e6 * wall / steps, 1e6 * best_cycle / static_cast<double>(system.active_count()),
              100.0 * neighbours / (neighbours + forces), 100.0 * forces / (neighbours + forces), wall);
  const double us = 1e6 * wall / steps;
  std::printf(R"({"benchmark": "sph", "commit": "%s", "threads": %d, "active": %zu, "us_per_particle_step": %.4f, )"
              R"("neighbour_share": %.3f})"
              "\n",
              commit(), threads, system.active_count(), us, neighbours / (neighbours + forces));
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  int side = 37, cycles = 20, threads = 0;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--side")) side = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--cycles")) cycles = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--threads")) threads = std::atoi(argv[a + 1]);
  }
  if (threads > 0) return particle_step(side, cycles, threads) < 0.0 ? 1 : 0;
  const double one = particle_step(side, cycles, 1), two = particle_step(side, cycles, 2);
  if (one < 0.0 || two < 0.0) return 1;
  std::printf(R"({"benchmark": "sph_speedup", "commit": "%s", "speedup_2_threads": %.3f})"
              "\n",
              commit(), one / two);
  return 0;
}
