// The fuzzed result loader reads real result files (the seed corpus, written
// by coarse runs of `crater run`) completely: a loader that refused them
// would make the fuzzing of it pointless.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "result_reader.hpp"

namespace crater::fuzz {
namespace {

std::vector<char> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ResultReader, ReadsEverySeedResult) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CRATER_RESULT_CORPUS)) {
    SCOPED_TRACE(entry.path().string());
    const std::vector<char> bytes = file_bytes(entry.path());
    const ResultContents contents = read_result_image(bytes.data(), bytes.size());
    EXPECT_EQ(contents.text_attributes.at("status"), "completed");
    EXPECT_FALSE(contents.text_attributes.at("spec_json").empty());
    EXPECT_GT(contents.number_attributes.at("symmetry_factor"), 0.0);
    ASSERT_GE(contents.history.count("time"), 1u);
    EXPECT_GE(contents.history.at("time").size(), 2u);
    EXPECT_GE(contents.history.size(), 20u);
    EXPECT_FALSE(contents.summary_texts.at("end_reason").empty());
    EXPECT_GE(contents.summary_numbers.at("cycles"), 1.0);
    ++files;
  }
  EXPECT_GE(files, 1);
}

TEST(ResultReader, RefusesWhatIsNotAResultFile) {
  const std::string text = "{\"penetration\": {}}";
  EXPECT_THROW(read_result_image(text.data(), text.size()), ResultReadError);
  EXPECT_THROW(read_result_image(nullptr, 0), ResultReadError);
  // A result cut short: the superblock points past the end.
  const auto bytes = file_bytes(std::filesystem::path(CRATER_RESULT_CORPUS) / "rigid-wall-cube-delete.h5");
  EXPECT_THROW(read_result_image(bytes.data(), bytes.size() / 2), ResultReadError);
}

// The same result re-saved by h5py, whose strings are variable-length: refused
// by name, never read through the global heap (see result_reader.cpp).
TEST(ResultReader, RefusesVariableLengthStrings) {
  const auto bytes = file_bytes(CRATER_FUZZ_TESTDATA "/rigid-wall-cube-vlen-strings.h5");
  try {
    read_result_image(bytes.data(), bytes.size());
    ADD_FAILURE() << "read";
  } catch (const ResultReadError& error) {
    EXPECT_NE(std::string(error.what()).find("variable-length"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace crater::fuzz
