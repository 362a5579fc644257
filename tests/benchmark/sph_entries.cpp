// What the SPH neighbour search of a shot holds (issue 11, README
// "Performance"): per printed cycle the search's entries by kind — active
// particles, bound ones (and how many of them have an active partner),
// mirror images (and how many are of bound particles) — and the pairs in
// the active and the bound entries' lists. The pair loops' cost follows
// these counts, not the active particles alone.
//
//   build/bin/sph_entries [SPEC_JSON] [EVERY_CYCLES]
//   build/bin/sph_entries '{"penetration": {}, "numerics": {"threads": 2}}' 100
#include <cstdio>
#include <cstdlib>
#include <string>

#include "api/simulation.hpp"
#include "api/white_box.hpp"
#include "coupling/sph_coupling.hpp"
#include "scene/spec.hpp"

namespace {

void print_counts(long cycle, const crater::SphSystem& system) {
  const crater::SphEntries& e = system.entries();
  const crater::NeighbourLists& lists = system.neighbour_lists();
  std::size_t active = 0, bound = 0, partnered = 0, images = 0, bound_images = 0, active_pairs = 0, bound_pairs = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const std::size_t pairs = static_cast<std::size_t>(lists.end(k) - lists.begin(k));
    if (!e.real[k]) {
      ++images;
      bound_images += e.bound[k];
    } else if (e.bound[k]) {
      ++bound;
      partnered += pairs > 0 ? 1 : 0;
      bound_pairs += pairs;
    } else {
      ++active;
      active_pairs += pairs;
    }
  }
  std::printf("cycle %ld: entries %zu = active %zu + bound %zu (%zu with an active partner) + images %zu (%zu of bound"
              " particles); pairs in active lists %zu, in bound lists %zu\n",
              cycle, e.size(), active, bound, partnered, images, bound_images, active_pairs, bound_pairs);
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
    while (simulation.step()) {
      if (simulation.cycle() % every == 0 && model.packages.sph->system().active_count() > 0)
        print_counts(simulation.cycle(), model.packages.sph->system());
    }
    print_counts(simulation.cycle(), model.packages.sph->system());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "sph_entries: %s\n", error.what());
    return 2;
  }
  return 0;
}
