#pragma once
// Jobs and their states in an embedded SQLite database (data-dir/jobs.db),
// so that a restarted daemon forgets nothing. WAL journal, synchronous=FULL,
// every state transition in one transaction. One connection behind a mutex:
// transitions are a few per job, never on the solver's path.
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/simulation.hpp"
#include "crater/v1/service.pb.h"

struct sqlite3;

namespace craterd {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One row of the jobs table.
struct JobRecord {
  std::int64_t seq = 0;  // submission order
  std::string id;
  std::string name;
  std::map<std::string, std::string> labels;
  crater::v1::JobState state = crater::v1::QUEUED;
  crater::v1::JobSpec spec;  // resolved: every default filled in
  std::int64_t create_us = 0;  // microseconds since the Unix epoch, 0 = unset
  std::int64_t start_us = 0;
  std::int64_t end_us = 0;
  std::uint32_t attempts = 0;
  std::optional<double> resumed_from;  // s simulated, if this attempt resumed from a checkpoint
  std::string message;
  std::string end_reason;
  std::uint64_t result_size = 0;
  std::string result_sha256;
  std::uint64_t sample_count = 0;
  std::optional<crater::HistoryRow> last_sample;
};

struct JobFilter {
  crater::v1::JobState state = crater::v1::JOB_STATE_UNSPECIFIED;
  std::map<std::string, std::string> labels;
  std::int64_t after_seq = 0;
  int limit = 100;
};

// How a run ended, as the store records it.
struct JobOutcome {
  crater::v1::JobState state = crater::v1::FAILED;
  std::string message;
  std::string end_reason;
  std::uint64_t result_size = 0;
  std::string result_sha256;
  std::vector<crater::HistoryRow> history;
};

std::int64_t now_us();

class JobStore {
 public:
  explicit JobStore(const std::filesystem::path& database);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts a QUEUED job; fills record.seq. Throws StoreError if the id exists.
  void insert(JobRecord& record);
  std::optional<JobRecord> get(const std::string& id);
  std::vector<JobRecord> list(const JobFilter& filter);

  // QUEUED -> RUNNING at start_us, from the beginning or from a checkpoint
  // at simulated time `resumed_from`; returns the attempt number (1 for the
  // first run).
  std::uint32_t mark_running(const std::string& id, std::int64_t start_us,
                             std::optional<double> resumed_from = std::nullopt);
  // RUNNING -> a terminal state, with its result and full history.
  void mark_finished(const std::string& id, const JobOutcome& outcome);
  // QUEUED -> CANCELLED before it ever ran.
  void mark_cancelled_queued(const std::string& id, const std::string& message);
  // RUNNING -> QUEUED: interrupted by a shutdown, runs again on the next start.
  void mark_requeued(const std::string& id, const std::string& message);
  // At start-up: every RUNNING job (the daemon died) back to QUEUED; returns
  // the ids re-queued. Then every QUEUED job in submission order.
  std::vector<std::string> requeue_running();
  std::vector<JobRecord> queued();

  // The history recorded for a finished job (empty if none).
  std::vector<crater::HistoryRow> history(const std::string& id);

 private:
  class Statement;
  void execute(const char* sql);
  void add_column_if_missing(const char* column, const char* type);
  void transition(const std::string& id, crater::v1::JobState from, crater::v1::JobState to,
                  const std::string& message);
  JobRecord read_row(Statement& statement);
  void load_labels(JobRecord& record);

  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

}  // namespace craterd
