#pragma once
// Reading back the /summary of a result file (DESIGN §5): the figures a
// campaign tabulates, one row per point. The reader of the core's own
// writer, so that no client parses HDF5 differently.
#include <map>
#include <string>

namespace crater {

struct SummaryFigures {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
};

// Every attribute of /summary; throws std::runtime_error naming the file if
// it cannot be opened or has no /summary.
SummaryFigures read_result_summary(const std::string& path);

// Writes the XDMF beside a result file from its /fields (DESIGN §5: every
// tool that leaves a result where a user opens it writes one). Throws
// std::runtime_error naming the file if it cannot be read.
void write_xdmf_beside(const std::string& path);

}  // namespace crater
