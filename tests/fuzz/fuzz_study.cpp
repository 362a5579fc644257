// Fuzz harness: a campaign's study file (DESIGN §6) through expand_study,
// which `crater campaign run` and crater.Campaign both use. Every input must
// end in a list of resolved points or a SpecError naming the field; anything
// else escaping is a finding. Each point it returns must be a spec that the
// core's validation accepts on its own.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  try {
    const crater::cli::Study study = crater::cli::expand_study(json);
    for (const auto& point : study.points) {
      try {
        crater::resolve_spec(point.spec);
      } catch (const crater::SpecError& error) {
        std::fprintf(stderr, "point %s was expanded but its spec is refused: %s\n", point.name.c_str(), error.what());
        std::abort();
      }
    }
  } catch (const crater::SpecError&) {
  }
  return 0;
}
