// What the SPH neighbour search of a shot holds (issue 11, README
// "Performance"): per printed cycle the search's entries by kind — active
// particles, bound ones (and how many of them have an active partner),
// mirror images (and how many are of bound particles) — and the pairs in
// the active entries' lists, of them those with a bound partner (each is
// also the bound particle's pair, summed from the active side). Only active
// entries have lists. The pair loops' cost follows
// these counts, not the active particles alone. Each printed cycle also
// gives the images no list uses, the largest smoothing lengths, and the
// step the elements and the particles would each allow; the last line says
// in how many cycles particles were activated (a neighbour list kept over
// several cycles, a Verlet list, would have to take them in), and the
// active and bound participants' particle-steps over the run.
//
//   build/bin/sph_entries [SPEC_JSON] [EVERY_CYCLES]
//   build/bin/sph_entries '{"penetration": {}, "numerics": {"threads": 2}}' 100
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "api/simulation.hpp"
#include "api/white_box.hpp"
#include "coupling/sph_coupling.hpp"
#include "scene/spec.hpp"

namespace {

// The smallest step the live elements allow (× the element scale), as the
// element package votes it without subcycling.
double element_step(const crater::Domain& domain) {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < domain.elements.size(); ++e)
    if (domain.elements.alive[e]) smallest = std::min(smallest, domain.elements.stable_dt[e]);
  return domain.controls.time_step_scale * smallest;
}

void print_counts(long cycle, const crater::Model& model) {
  const crater::SphSystem& system = model.packages.sph->system();
  const crater::SphEntries& e = system.entries();
  const crater::NeighbourLists& lists = system.neighbour_lists();
  std::size_t active = 0, bound = 0, images = 0, bound_images = 0, active_pairs = 0, bound_pairs = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (!e.real[k]) {
      ++images;
      bound_images += e.bound[k];
    } else if (e.bound[k]) {
      ++bound;
    } else {
      ++active;
      active_pairs += static_cast<std::size_t>(lists.end(k) - lists.begin(k));
      for (int n = lists.begin(k); n < lists.end(k); ++n) bound_pairs += e.bound[static_cast<std::size_t>(lists.neighbours[n])];
    }
  }
  const std::size_t partnered = system.bound_participants().size();
  std::printf("cycle %ld: entries %zu = active %zu + bound %zu (%zu with an active partner) + images %zu (%zu of bound"
              " particles); pairs in active lists %zu, %zu of them with a bound partner\n",
              cycle, e.size(), active, bound, partnered, images, bound_images, active_pairs, bound_pairs);
  std::vector<char> used(e.size(), 0);
  for (const int j : lists.neighbours) used[static_cast<std::size_t>(j)] = 1;
  std::size_t unused_images = 0, unused_active_images = 0;
  double h_active = 0.0, h_all = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (!e.real[k]) {
      unused_images += used[k] ? 0 : 1;
      unused_active_images += used[k] || e.bound[k] ? 0 : 1;
      continue;
    }
    h_all = std::max(h_all, e.h[k]);
    if (!e.bound[k]) h_active = std::max(h_active, e.h[k]);
  }
  std::printf("  images in no list %zu (%zu of active particles); largest h %.3g m of an active particle, %.3g m of"
              " any\n",
              unused_images, unused_active_images, h_active, h_all);
  std::printf("  step allowed by the elements %.4g s, by the particles %.4g s\n", element_step(model.domain),
              model.packages.sph->stable_dt());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string spec = argc > 1 ? argv[1] : R"({"penetration": {}})";
  const long every = argc > 2 ? std::atol(argv[2]) : 100;
  if (every <= 0) {
    std::fprintf(stderr, "sph_entries: EVERY_CYCLES must be a positive number of cycles, got %s\n", argv[2]);
    return 2;
  }
  try {
    crater::Simulation simulation(crater::parse_spec_json(spec));
    crater::Model& model = crater::model_of(simulation);
    if (!model.packages.sph) {
      std::fprintf(stderr, "sph_entries: the spec's scene has no SPH (erosion must be EROSION_TO_SPH)\n");
      return 2;
    }
    long cycles_with_particles = 0, cycles_activating = 0;
    std::size_t active_before = 0;
    double active_steps = 0.0, participant_steps = 0.0;  // over the run
    while (simulation.step()) {
      const std::size_t active = model.packages.sph->system().active_count();
      active_steps += static_cast<double>(active);
      participant_steps += static_cast<double>(model.packages.sph->system().bound_participants().size());
      if (active_before > 0) {
        ++cycles_with_particles;
        cycles_activating += active > active_before ? 1 : 0;
      }
      active_before = active;
      if (simulation.cycle() % every == 0 && active > 0) print_counts(simulation.cycle(), model);
    }
    print_counts(simulation.cycle(), model);
    std::printf("cycles with active particles %ld, of them activating more %ld\n", cycles_with_particles,
                cycles_activating);
    // What grind_time_particle divides by (active particle-steps), and the
    // bound participants' steps beside them: the SPH time per step of every
    // particle the sums touch is grind_time_particle × active / (active +
    // bound).
    std::printf("particle steps: active %.0f, bound participants %.0f (%.2f per active)\n", active_steps,
                participant_steps, active_steps > 0.0 ? participant_steps / active_steps : 0.0);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "sph_entries: %s\n", error.what());
    return 2;
  }
  return 0;
}
