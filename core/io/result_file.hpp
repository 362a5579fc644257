#pragma once
// The HDF5 result of one run (DESIGN §5), written to "<path>.tmp" and
// renamed to <path> only when complete, so a reader never sees half a file.
// Field snapshots go in as the run reaches them; the history (buffered in
// memory by the caller) and the summary go in at commit. An XDMF file beside
// it lets ParaView open the snapshot series.
//
// A run that checkpoints stages its snapshots instead: each one a complete
// file of its own in a stage directory, flushed to disk before it is named,
// so a run resumed from a checkpoint after a crash still has every snapshot
// taken before the checkpoint. They are copied into the result at commit.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/field_snapshot.hpp"
#include "state/history.hpp"

namespace crater {

struct ResultAttributes {
  std::string spec_json;
  std::string status;   // completed | cancelled | failed
  std::string message;
  double symmetry_factor = 1.0;
};

struct ResultSummary {
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> texts;
};

class ResultFile {
 public:
  explicit ResultFile(std::filesystem::path path);
  // Stages the snapshots in `stage` (created if missing), numbering from
  // `first_snapshot`: the snapshots [0, first_snapshot) are staged already.
  ResultFile(std::filesystem::path path, std::filesystem::path stage, int first_snapshot);
  ~ResultFile();
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;

  void write_fields(const FieldSnapshot& snapshot);
  void commit(const ResultAttributes& attributes, const std::vector<HistoryRow>& history,
              const ResultSummary& summary);
  const std::filesystem::path& path() const { return path_; }

 private:
  void stage_fields(const FieldSnapshot& snapshot);
  void copy_staged_fields();

  std::filesystem::path path_, temporary_, stage_;
  long file_ = -1;
  int snapshots_ = 0;
  std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> snapshot_sizes_;  // time, nodes, elements
};

}  // namespace crater
