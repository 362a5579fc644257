#pragma once
// Reads what a client takes from a result file (DESIGN §5): the attributes on
// `/`, the 1-D float64 datasets of /history and the attributes of /summary,
// from an in-memory file image. It reads the way client/python's
// `crater.results.load` reads through h5py (the same Debian libhdf5), and it
// is the HDF5 result loader the fuzzer drives: no C++ tool of crater reads a
// result file back. Anything malformed is a ResultReadError, never a crash,
// a read out of bounds or an allocation the file's size does not justify.
// It reads the layout crater writes and nothing wider: strings are
// fixed-length (a variable-length one is refused, see result_reader.cpp).
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace crater::fuzz {

class ResultReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ResultContents {
  std::map<std::string, std::string> text_attributes;    // on `/`
  std::map<std::string, double> number_attributes;       // on `/`
  std::map<std::string, std::vector<double>> history;    // /history/<name>
  std::map<std::string, std::string> summary_texts;      // /summary attributes
  std::map<std::string, double> summary_numbers;
};

// The most values one dataset or attribute may hold: a run's history is a few
// thousand rows; a header claiming more is refused before anything is read.
inline constexpr std::size_t kMaxResultValues = std::size_t{1} << 22;

// Throws ResultReadError for an image that is not a result file.
ResultContents read_result_image(const void* image, std::size_t size);

}  // namespace crater::fuzz
