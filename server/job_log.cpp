#include "job_log.hpp"

namespace craterd {

using crater::v1::JobState;

bool is_terminal(JobState state) {
  return state == crater::v1::SUCCEEDED || state == crater::v1::FAILED ||
         state == crater::v1::CANCELLED;
}

JobLog::JobLog(std::vector<crater::HistoryRow> rows, JobState state, std::string message,
               std::string end_reason)
    : rows_(std::move(rows)),
      version_(1),
      state_(state),
      message_(std::move(message)),
      end_reason_(std::move(end_reason)) {}

void JobLog::append(const crater::HistoryRow& row) {
  {
    std::lock_guard lock(mutex_);
    rows_.push_back(row);
  }
  changed_.notify_all();
}

void JobLog::set_state(JobState state, std::string message, std::string end_reason) {
  {
    std::lock_guard lock(mutex_);
    state_ = state;
    message_ = std::move(message);
    end_reason_ = std::move(end_reason);
    ++version_;
  }
  changed_.notify_all();
}

void JobLog::restart(JobState state, std::vector<crater::HistoryRow> rows) {
  {
    std::lock_guard lock(mutex_);
    rows_ = std::move(rows);
    state_ = state;
    message_.clear();
    end_reason_.clear();
    ++version_;
  }
  changed_.notify_all();
}

JobLog::Snapshot JobLog::read(std::uint64_t from, std::uint64_t seen_version,
                              std::chrono::milliseconds wait) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, wait, [&] { return rows_.size() > from || version_ != seen_version; });
  Snapshot snapshot;
  if (rows_.size() > from) {
    snapshot.rows.assign(rows_.begin() + static_cast<std::ptrdiff_t>(from), rows_.end());
  }
  snapshot.total = rows_.size();
  snapshot.version = version_;
  snapshot.state = state_;
  snapshot.message = message_;
  snapshot.end_reason = end_reason_;
  return snapshot;
}

std::uint64_t JobLog::size() const {
  std::lock_guard lock(mutex_);
  return rows_.size();
}

std::optional<crater::HistoryRow> JobLog::last() const {
  std::lock_guard lock(mutex_);
  if (rows_.empty()) return std::nullopt;
  return rows_.back();
}

std::vector<crater::HistoryRow> JobLog::rows() const {
  std::lock_guard lock(mutex_);
  return rows_;
}

}  // namespace craterd
