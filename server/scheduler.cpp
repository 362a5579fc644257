#include "scheduler.hpp"

#include <spdlog/spdlog.h>

#include <malloc.h>

#include <random>

#include "api/simulation.hpp"
#include "file_digest.hpp"

namespace craterd {

using crater::v1::JobState;

namespace {

// 12 hex digits: short enough to type, 48 random bits so ids do not repeat.
std::string new_job_id() {
  static std::mutex mutex;
  static std::mt19937_64 generator{std::random_device{}()};
  std::lock_guard lock(mutex);
  constexpr char digits[] = "0123456789abcdef";
  std::uint64_t bits = generator();
  std::string id(12, '0');
  for (auto& c : id) {
    c = digits[bits & 0xf];
    bits >>= 4;
  }
  return id;
}

JobState to_state(crater::RunStatus status) {
  switch (status) {
    case crater::RunStatus::completed: return crater::v1::SUCCEEDED;
    case crater::RunStatus::cancelled: return crater::v1::CANCELLED;
    case crater::RunStatus::failed:
    case crater::RunStatus::suspended: break;  // never recorded as an end: it is re-queued
  }
  return crater::v1::FAILED;
}

// Feeds the solver's history rows into the job's log: a push under a short
// lock, never a wait for a watcher.
class LogObserver final : public crater::RunObserver {
 public:
  LogObserver(JobLog& log, const std::string& id) : log_(log), id_(id) {}
  void on_sample(const crater::HistoryRow& row) override { log_.append(row); }
  void on_checkpoint(double time, double wall_seconds, std::uintmax_t bytes) override {
    spdlog::debug("job {} checkpoint at t = {:.9g} s: {:.1f} MB in {:.3f} s", id_, time, static_cast<double>(bytes) / 1e6, wall_seconds);
  }

 private:
  JobLog& log_;
  const std::string& id_;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Scheduler::Scheduler(JobStore& store, SchedulerOptions options)
    : store_(store), options_(std::move(options)) {}

Scheduler::~Scheduler() { shutdown(); }

void Scheduler::start() {
  for (const auto& id : store_.requeue_running()) {
    spdlog::warn("job {} re-queued: the daemon stopped while it ran", id);
  }
  {
    std::lock_guard lock(mutex_);
    for (auto& record : store_.queued()) {
      auto log = std::make_shared<JobLog>(crater::v1::QUEUED);
      logs_[record.id] = log;
      queue_.push_back({record.id, std::move(record.spec), std::move(log), nullptr});
    }
    if (!queue_.empty()) spdlog::info("{} queued jobs from the store", queue_.size());
  }
  for (int worker = 0; worker < options_.workers; ++worker) {
    workers_.emplace_back([this, worker] { work(worker); });
  }
}

JobRecord Scheduler::submit(std::unique_ptr<crater::Simulation> simulation) {
  const crater::v1::JobSpec& resolved_spec = simulation->spec();
  std::lock_guard lock(mutex_);
  if (!accepting_) throw NotAccepting("the daemon is shutting down");
  if (queue_.size() >= options_.max_queue) {
    throw QueueFull("the queue is full: " + std::to_string(queue_.size()) +
                    " jobs waiting (--max-queue " + std::to_string(options_.max_queue) + ")");
  }
  JobRecord record;
  record.name = resolved_spec.name();
  record.labels.insert(resolved_spec.labels().begin(), resolved_spec.labels().end());
  record.state = crater::v1::QUEUED;
  record.spec = resolved_spec;
  record.create_us = now_us();
  for (int attempt = 0;; ++attempt) {
    record.id = new_job_id();
    if (!store_.get(record.id)) break;
    if (attempt == 10) throw StoreError("cannot find a free job id");
  }
  store_.insert(record);
  auto log = std::make_shared<JobLog>(crater::v1::QUEUED);
  logs_[record.id] = log;
  const bool starts_now = running_.size() + queue_.size() < static_cast<std::size_t>(options_.workers);
  queue_.push_back({record.id, resolved_spec, std::move(log),
                    starts_now ? std::move(simulation) : nullptr});
  work_available_.notify_one();
  return record;
}

CancelOutcome Scheduler::cancel(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (it->id != id) continue;
      const std::string message = "cancelled before it ran";
      store_.mark_cancelled_queued(id, message);
      it->log->set_state(crater::v1::CANCELLED, message, "cancelled");
      queue_.erase(it);
      logs_.erase(id);
      spdlog::info("job {} cancelled while queued", id);
      return CancelOutcome::cancelled_while_queued;
    }
    if (auto running = running_.find(id); running != running_.end()) {
      running->second.cancel_requested = true;
      if (running->second.simulation) running->second.simulation->cancel();
      spdlog::info("job {} cancel requested; it stops at its next history sample", id);
      return CancelOutcome::stopping_running;
    }
  }
  return store_.get(id) ? CancelOutcome::already_finished : CancelOutcome::not_found;
}

std::shared_ptr<JobLog> Scheduler::live_log(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = logs_.find(id);
  return it == logs_.end() ? nullptr : it->second;
}

std::shared_ptr<JobLog> Scheduler::open_log(const std::string& id) {
  // A job leaves logs_ only after its terminal state is in the store, so a
  // miss followed by a non-terminal record means it is being (re)queued
  // right now: look again.
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (auto log = live_log(id)) return log;
    const auto record = store_.get(id);
    if (!record) return nullptr;
    if (is_terminal(record->state)) {
      return std::make_shared<JobLog>(store_.history(id), record->state, record->message,
                                      record->end_reason);
    }
  }
  return std::make_shared<JobLog>(crater::v1::QUEUED);
}

std::uint64_t Scheduler::queue_position(const std::string& id) const {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    if (queue_[i].id == id) return i + 1;
  }
  return 0;
}

void Scheduler::work(int worker) {
  for (;;) {
    QueuedJob job;
    {
      std::unique_lock lock(mutex_);
      work_available_.wait(lock, [&] { return stopping_ || (accepting_ && !queue_.empty()); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      job.start_us = now_us();
      running_[job.id] = RunningJob{job.log, nullptr, false};
    }
    run(worker, std::move(job));
  }
}

void Scheduler::attach(const std::string& id, crater::Simulation* simulation) {
  std::lock_guard lock(mutex_);
  auto& running = running_.at(id);
  running.simulation = simulation;
  if (running.cancel_requested) simulation->cancel();
  if (stopping_) simulation->suspend();
}

bool Scheduler::detach(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& running = running_.at(id);
  running.simulation = nullptr;
  return running.cancel_requested;
}

std::optional<crater::CheckpointPolicy> Scheduler::checkpoint_policy(const std::string& id) const {
  if (options_.checkpoint_interval <= 0.0 || options_.checkpoints_dir.empty()) return std::nullopt;
  return crater::CheckpointPolicy{options_.checkpoints_dir / id, options_.checkpoint_interval};
}

std::unique_ptr<crater::Simulation> Scheduler::prepare(QueuedJob& job, std::optional<double>& resumed_from) {
  std::unique_ptr<crater::Simulation> simulation = std::move(job.prebuilt);
  if (!simulation) simulation = std::make_unique<crater::Simulation>(job.spec, options_.threads_per_job);
  const auto policy = checkpoint_policy(job.id);
  std::error_code error;
  if (!policy || !std::filesystem::exists(policy->checkpoint_file(), error)) {
    if (policy) std::filesystem::remove_all(policy->directory, error);  // a start's staged fields
    return simulation;
  }
  try {
    const auto started = std::chrono::steady_clock::now();
    simulation->restore(policy->checkpoint_file());
    resumed_from = simulation->time();
    spdlog::info("job {} resumes from its checkpoint at t = {:.9g} s (cycle {}, {} samples) in {:.3f} s", job.id,
                 *resumed_from, simulation->cycle(), simulation->history().size(), seconds_since(started));
    return simulation;
  } catch (const std::exception& restore_error) {
    // A damaged checkpoint costs the work it held, never the job.
    spdlog::warn("job {} cannot resume ({}); it runs again from the start", job.id, restore_error.what());
    std::filesystem::remove_all(policy->directory, error);
    return std::make_unique<crater::Simulation>(job.spec, options_.threads_per_job);
  }
}

namespace {

crater::RunResult failure(const std::exception& error) {
  crater::RunResult result;
  result.status = crater::RunStatus::failed;
  if (dynamic_cast<const crater::SpecError*>(&error)) {
    result.message = std::string("spec refused: ") + error.what();
    result.end_reason = "refused";
  } else {
    result.message = std::string("internal error: ") + error.what();
    result.end_reason = "error";
  }
  return result;
}

}  // namespace

void Scheduler::run(int worker, QueuedJob job) {
  const auto& id = job.id;
  const auto started = std::chrono::steady_clock::now();
  const auto result_path = options_.results_dir / (id + ".h5");
  crater::RunResult result;
  std::optional<double> resumed_from;
  std::unique_ptr<crater::Simulation> built;
  try {
    built = prepare(job, resumed_from);
  } catch (const std::exception& error) {
    result = failure(error);  // recorded as the attempt's end below
  }
  std::uint32_t attempt = 0;
  try {
    attempt = store_.mark_running(id, job.start_us, resumed_from);
  } catch (const std::exception& error) {
    spdlog::error("job {} cannot start: {}", id, error.what());
    std::lock_guard lock(mutex_);
    running_.erase(id);
    logs_.erase(id);
    return;
  }
  job.log->restart(crater::v1::RUNNING, resumed_from ? built->history() : std::vector<crater::HistoryRow>{});
  spdlog::info("job {} running on worker {} (attempt {}, {} threads{})", id, worker, attempt,
               options_.threads_per_job, resumed_from ? ", resumed" : "");

  bool user_cancelled = false;
  if (built) {
    try {
      attach(id, built.get());
      struct Detach {
        Scheduler& scheduler;
        const std::string& id;
        bool& cancelled;
        ~Detach() { cancelled = scheduler.detach(id); }
      } detach_on_exit{*this, id, user_cancelled};
      LogObserver observer(*job.log, id);
      const auto policy = checkpoint_policy(id);
      result = built->run(result_path, &observer, policy ? &*policy : nullptr);
    } catch (const std::exception& error) {
      result = failure(error);
    }
  }
  if (result.status == crater::RunStatus::suspended ||
      (result.status == crater::RunStatus::cancelled && !user_cancelled && stopping())) {
    const std::string message =
        result.status == crater::RunStatus::suspended
            ? "interrupted by a daemon shutdown; goes on from its checkpoint on the next start (" + result.message + ")"
            : "interrupted by a daemon shutdown; runs again on the next start";
    try {
      store_.mark_requeued(id, message);
    } catch (const std::exception& error) {
      spdlog::error("job {} cannot be re-queued: {}", id, error.what());
    }
    job.log->set_state(crater::v1::QUEUED, message);
    spdlog::info("job {} interrupted by shutdown after {:.3f} s; queued again: {}", id, seconds_since(started),
                 message);
  } else {
    record_end(id, *job.log, result, result_path, seconds_since(started));
  }
  built.reset();
  // The model's memory back to the system, not kept by the allocator for a
  // next job that may be far smaller: the daemon's footprint follows the
  // jobs running now, not the largest one it ever ran.
  malloc_trim(0);
  std::lock_guard lock(mutex_);
  running_.erase(id);
  logs_.erase(id);
  job_ended_.notify_all();
}

void Scheduler::record_end(const std::string& id, JobLog& log, const crater::RunResult& result,
                           const std::filesystem::path& result_path, double seconds) {
  JobOutcome outcome;
  outcome.state = to_state(result.status);
  outcome.message = result.message;
  outcome.end_reason = result.end_reason;
  outcome.history = log.rows();
  std::error_code error;
  if (std::filesystem::is_regular_file(result_path, error)) {
    try {
      outcome.result_size = std::filesystem::file_size(result_path);
      outcome.result_sha256 = sha256_file(result_path);
    } catch (const std::exception& digest_error) {
      spdlog::error("job {} result unreadable: {}", id, digest_error.what());
      outcome.result_size = 0;
    }
  }
  try {
    store_.mark_finished(id, outcome);
  } catch (const std::exception& store_error) {
    spdlog::error("job {} cannot record its end: {}", id, store_error.what());
  }
  // The job has ended: whatever it staged for a resumption is of no use now.
  if (const auto policy = checkpoint_policy(id)) std::filesystem::remove_all(policy->directory, error);
  log.set_state(outcome.state, outcome.message, outcome.end_reason);
  const auto level = outcome.state == crater::v1::FAILED ? spdlog::level::warn : spdlog::level::info;
  spdlog::log(level, "job {} {} after {:.3f} s: {} samples, end_reason {}, result {} bytes{}{}", id,
              crater::v1::JobState_Name(outcome.state), seconds, outcome.history.size(),
              outcome.end_reason.empty() ? "-" : outcome.end_reason, outcome.result_size,
              outcome.message.empty() ? "" : ": ", outcome.message);
}

void Scheduler::stop_accepting() {
  std::lock_guard lock(mutex_);
  accepting_ = false;
}

void Scheduler::wait_for_running(std::chrono::milliseconds grace) {
  std::unique_lock lock(mutex_);
  job_ended_.wait_for(lock, grace, [&] { return running_.empty(); });
}

void Scheduler::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    accepting_ = false;
    stopping_ = true;
    for (auto& [id, running] : running_) {
      if (running.simulation) running.simulation->suspend();
      spdlog::info("job {} interrupted by shutdown", id);
    }
    for (auto& [id, log] : logs_) log->wake_all();
  }
  work_available_.notify_all();
  for (auto& worker : workers_) worker.join();
  workers_.clear();
}

bool Scheduler::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

}  // namespace craterd
