#pragma once
// The bounded job queue and the worker threads that drain it: each worker
// runs one Simulation at a time with --threads-per-job OpenMP threads and
// feeds its history rows into the job's log. Every state change is written
// to the store before anyone can observe it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "job_log.hpp"
#include "job_store.hpp"

#include "api/simulation.hpp"

namespace craterd {

struct SchedulerOptions {
  int workers = 1;
  int threads_per_job = 1;       // passed to Simulation; 0 = the spec's numerics.threads
  std::size_t max_queue = 1000;  // queued (not running) jobs accepted at once
  std::filesystem::path results_dir;
  // DESIGN §6: a running job checkpoints every checkpoint_interval seconds of
  // wall time into checkpoints_dir/<id>; 0 = never (an interrupted job then
  // runs again from the start).
  double checkpoint_interval = 60.0;
  std::filesystem::path checkpoints_dir;
};

class QueueFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class NotAccepting : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CancelOutcome { not_found, cancelled_while_queued, stopping_running, already_finished };

class Scheduler {
 public:
  Scheduler(JobStore& store, SchedulerOptions options);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Re-queues the jobs a dead daemon left RUNNING, queues every QUEUED job in
  // submission order, and starts the workers.
  void start();
  // Queues the spec of a simulation built to validate it. The simulation is
  // kept for the run when a worker is free to start it at once (no second
  // build), else dropped so that queued jobs hold no model memory.
  // Throws QueueFull or NotAccepting.
  JobRecord submit(std::unique_ptr<crater::Simulation> simulation);
  CancelOutcome cancel(const std::string& id);

  // The log of a job, live (queued or running) or rebuilt from the store;
  // nullptr for an unknown id.
  std::shared_ptr<JobLog> open_log(const std::string& id);
  // The live log of a queued or running job, else nullptr.
  std::shared_ptr<JobLog> live_log(const std::string& id) const;
  // 1 = next to run; 0 if the job is not queued.
  std::uint64_t queue_position(const std::string& id) const;

  // Shutdown, in order: refuse new jobs; give running jobs up to `grace` to
  // finish; interrupt the rest (each writes a checkpoint and goes back to
  // QUEUED, to go on from it on the next start) and join the workers.
  void stop_accepting();
  void wait_for_running(std::chrono::milliseconds grace);
  void shutdown();
  bool stopping() const;

 private:
  struct QueuedJob {
    std::string id;
    crater::v1::JobSpec spec;
    std::shared_ptr<JobLog> log;
    std::unique_ptr<crater::Simulation> prebuilt;  // only while a worker is idle
    std::int64_t start_us = 0;  // stamped when dequeued: start times follow queue order
  };
  struct RunningJob {
    std::shared_ptr<JobLog> log;
    crater::Simulation* simulation = nullptr;
    bool cancel_requested = false;
  };

  void work(int worker);
  void run(int worker, QueuedJob job);
  // The job's simulation, restored from its checkpoint if it has a usable
  // one; `resumed_from` is then the simulated time it goes on from.
  std::unique_ptr<crater::Simulation> prepare(QueuedJob& job, std::optional<double>& resumed_from);
  void record_end(const std::string& id, JobLog& log, const crater::RunResult& result,
                  const std::filesystem::path& result_path, double seconds);
  std::optional<crater::CheckpointPolicy> checkpoint_policy(const std::string& id) const;
  // Registers the simulation so that cancel() can reach it; false if the
  // job was cancelled or the daemon is stopping already.
  void attach(const std::string& id, crater::Simulation* simulation);
  bool detach(const std::string& id);  // returns whether a user cancelled it

  JobStore& store_;
  SchedulerOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable work_available_;
  std::condition_variable job_ended_;
  std::deque<QueuedJob> queue_;
  std::map<std::string, RunningJob> running_;
  std::map<std::string, std::shared_ptr<JobLog>> logs_;  // queued and running jobs
  std::vector<std::thread> workers_;
  bool accepting_ = true;
  bool stopping_ = false;
};

}  // namespace craterd
