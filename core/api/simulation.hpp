#pragma once
// The narrow API of the solver core (DESIGN §1): build a Simulation from a
// JobSpec, run it with an observer, cancel it from another thread. The core
// knows nothing of gRPC or of the server's threads.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <vector>

#include "io/field_snapshot.hpp"
#include "scene/spec.hpp"
#include "state/history.hpp"

namespace crater {

// suspended: stopped by suspend() with a checkpoint to go on from; no result
// file is written.
enum class RunStatus { completed, cancelled, failed, suspended };
std::string_view to_string(RunStatus status);

struct RunResult {
  RunStatus status = RunStatus::failed;
  std::string message;     // why it failed or was cancelled; empty when completed
  std::string end_reason;  // e.g. "end_time", "projectile_at_rest", "cancelled"
  std::size_t history_rows = 0;
};

// Receives every history row as it is recorded (on the solver's thread:
// keep it short and never block).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_sample(const HistoryRow& row) = 0;
  // A checkpoint was written: the simulated time it holds, what writing it
  // cost and its size.
  virtual void on_checkpoint(double /*time*/, double /*wall_seconds*/, std::uintmax_t /*bytes*/) {}
};

// Where and how often run() checkpoints (DESIGN §6). The directory holds the
// checkpoint and the field snapshots taken so far; a run restored from it
// goes on to the same result file as an uninterrupted one. run() removes it
// once the result is written.
struct CheckpointPolicy {
  std::filesystem::path directory;
  double interval = 60.0;  // s of wall time between checkpoints
  std::filesystem::path checkpoint_file() const { return directory / "state.ckpt"; }
};

struct Model;

class Simulation {
 public:
  // Resolves and validates the spec and builds the model; throws SpecError.
  // threads <= 0 takes the spec's numerics.threads.
  explicit Simulation(const v1::JobSpec& spec, int threads = 0);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The spec with every default filled in.
  const v1::JobSpec& spec() const;
  std::size_t element_count() const;
  std::size_t node_count() const;

  // Runs to the end and writes the HDF5 result (temporary name, then
  // renamed) plus an XDMF file beside it. Never throws for a physical
  // failure: that is a RunResult with status failed. The file is written in
  // every outcome. After restore() the run continues from the checkpoint.
  // With a CheckpointPolicy it also checkpoints every policy.interval, and
  // suspend() ends it with a checkpoint.
  RunResult run(const std::filesystem::path& result_path, RunObserver* observer = nullptr,
                const CheckpointPolicy* checkpoints = nullptr);

  // One cycle, then the history sample and the stop rules when due (the
  // first call also takes the first step and the first row). Returns false
  // once the run has ended; result() then says how. Field snapshots are
  // run()'s: step() writes no file.
  bool step();
  bool finished() const;
  const RunResult& result() const;
  // Every history row recorded so far (after restore(), the rows before the
  // checkpoint too).
  const std::vector<HistoryRow>& history() const;

  // Thread-safe: the run stops at its next history sample, status cancelled.
  void cancel();
  // Thread-safe: a run() with a CheckpointPolicy stops after its current
  // cycle, writes a checkpoint and returns suspended; without one this is
  // cancel().
  void suspend();

  // s and cycles so far.
  double time() const;
  long cycle() const;
  // The current history row (for tests and progress reports).
  HistoryRow sample() const;
  // The current fields (DESIGN §5 /fields).
  FieldSnapshot snapshot() const;

  // Writes every array the next cycle reads, the history so far and the
  // run's counters to `path` (a temporary name, then renamed: a reader
  // never sees half a checkpoint).
  void checkpoint(const std::filesystem::path& path) const;
  // Continues from a checkpoint written by a Simulation of the same spec;
  // throws std::runtime_error for another spec or a damaged file, after
  // which this Simulation is partly overwritten and must be discarded. The
  // run then goes on bitwise as the checkpointed one would have; run() after
  // restore() writes the field snapshots from the checkpoint on only.
  void restore(const std::filesystem::path& path);

  struct Impl;

 private:
  friend Model& model_of(Simulation&);
  std::unique_ptr<Impl> impl_;
};

}  // namespace crater
