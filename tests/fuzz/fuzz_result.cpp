// Fuzz harness: a result file's bytes through the result loader (root
// attributes, /history, /summary) and its spec_json attribute through the
// spec path, as a tool that reruns a result would. Every input must end in
// contents or a ResultReadError / SpecError; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "result_reader.hpp"
#include "scene/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const crater::fuzz::ResultContents contents = crater::fuzz::read_result_image(data, size);
    const auto spec = contents.text_attributes.find("spec_json");
    if (spec != contents.text_attributes.end()) (void)crater::resolve_spec(crater::parse_spec_json(spec->second));
  } catch (const crater::fuzz::ResultReadError&) {
  } catch (const crater::SpecError&) {
  }
  return 0;
}
