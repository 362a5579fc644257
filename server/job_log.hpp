#pragma once
// The per-job log of history samples and state changes. The solver thread
// appends under a short lock and never waits for anyone; each watcher keeps
// its own read index and copies out what it has not seen yet, so a slow or
// vanished watcher can neither block the solver nor miss a sample.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/simulation.hpp"
#include "crater/v1/service.pb.h"

namespace craterd {

bool is_terminal(crater::v1::JobState state);

class JobLog {
 public:
  explicit JobLog(crater::v1::JobState state) : state_(state) {}
  // A closed log of a job that ended in an earlier run of the daemon.
  JobLog(std::vector<crater::HistoryRow> rows, crater::v1::JobState state, std::string message,
         std::string end_reason);

  // Solver thread: one history row, in order.
  void append(const crater::HistoryRow& row);
  // A new state; a terminal state closes the log (nothing is appended after).
  void set_state(crater::v1::JobState state, std::string message = {},
                 std::string end_reason = {});
  // A new attempt: the rows are those it goes on from (a checkpoint's), none
  // if it begins again at t = 0.
  void restart(crater::v1::JobState state, std::vector<crater::HistoryRow> rows = {});

  struct Snapshot {
    std::vector<crater::HistoryRow> rows;  // rows [from, total)
    std::uint64_t total = 0;
    std::uint64_t version = 0;             // changes with every state change
    crater::v1::JobState state = crater::v1::JOB_STATE_UNSPECIFIED;
    std::string message;
    std::string end_reason;
  };
  // Rows from index `from` on. Waits up to `wait` when there is nothing new:
  // no row at or beyond `from` and the state version is still `seen_version`.
  Snapshot read(std::uint64_t from, std::uint64_t seen_version,
                std::chrono::milliseconds wait) const;
  // Wakes every waiting reader (daemon shutdown).
  void wake_all() const { changed_.notify_all(); }

  std::uint64_t size() const;
  std::optional<crater::HistoryRow> last() const;
  std::vector<crater::HistoryRow> rows() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<crater::HistoryRow> rows_;
  std::uint64_t version_ = 0;
  crater::v1::JobState state_;
  std::string message_;
  std::string end_reason_;
};

}  // namespace craterd
