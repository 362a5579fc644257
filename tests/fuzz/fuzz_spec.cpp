// Fuzz harness: a job spec's JSON through parse_spec_json and resolve_spec,
// the one validation path of `crater run` and craterd. Every input must end
// in a resolved spec or a SpecError; anything else escaping is a finding.
#include <google/protobuf/util/message_differencer.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "scene/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  try {
    const crater::v1::JobSpec resolved = crater::resolve_spec(crater::parse_spec_json(json));
    // What craterd stores and a result file carries: the resolved spec's JSON,
    // which must read back as the same spec.
    const crater::v1::JobSpec again = crater::resolve_spec(crater::parse_spec_json(crater::spec_to_json(resolved)));
    if (!google::protobuf::util::MessageDifferencer::Equals(again, resolved)) {
      std::fprintf(stderr, "resolved spec does not survive its JSON:\n%s\n%s\n", crater::spec_to_json(resolved).c_str(),
                   crater::spec_to_json(again).c_str());
      std::abort();
    }
  } catch (const crater::SpecError&) {
  }
  return 0;
}
