// `crater run`: one simulation in this process, no daemon. The same
// validation as craterd (building a crater::Simulation), a live progress
// line on stderr, and the HDF5 result the core writes.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <new>
#include <optional>
#include <thread>


#include "commands.hpp"
#include "json_text.hpp"
#include "progress_line.hpp"

namespace crater::cli {

namespace {

volatile std::sig_atomic_t interrupted = 0;

extern "C" void on_interrupt(int) {
  interrupted = 1;
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

// Keeps the latest row for the reporter thread; the solver thread only
// copies 20 doubles under a lock that nobody holds for long.
class LatestSample final : public RunObserver {
 public:
  void on_sample(const HistoryRow& row) override {
    std::lock_guard lock(mutex_);
    row_ = row;
  }
  std::optional<HistoryRow> latest() const {
    std::lock_guard lock(mutex_);
    return row_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<HistoryRow> row_;
};

int refused(const SpecError& error, bool json) {
  if (json) {
    std::printf("{\"status\":\"refused\",\"field\":%s,\"message\":%s}\n", json_quote(error.field()).c_str(),
                json_quote(error.what()).c_str());
  }
  std::fprintf(stderr, "crater: spec refused: %s\n", one_line(error.what()).c_str());
  return kSpecRefused;
}

}  // namespace

int run_in_process(const RunOptions& options) {
  std::unique_ptr<Simulation> simulation;
  try {
    const v1::JobSpec spec = parse_spec_json(read_spec_file(options.spec_path));
    simulation = std::make_unique<Simulation>(spec, options.threads);
  } catch (const SpecError& error) {
    return refused(error, options.json);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "crater: not enough memory to build this model\n");
    return kLocalError;
  }

  const std::filesystem::path out(options.out);
  const auto directory = out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    std::fprintf(stderr, "crater: cannot write %s: %s is not a directory\n", options.out.c_str(),
                 directory.c_str());
    return kLocalError;
  }

  LatestSample observer;
  ProgressLine line(stderr, simulation->spec().numerics().end_time());
  std::fprintf(stderr, "crater: %zu elements, %zu nodes -> %s\n", simulation->element_count(),
               simulation->node_count(), options.out.c_str());
  std::signal(SIGINT, on_interrupt);
  std::atomic<bool> done{false};
  std::thread reporter([&] {
    bool cancelled = false;
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (interrupted && !cancelled) {
        simulation->cancel();
        cancelled = true;
      }
      if (const auto row = observer.latest()) line.update(progress_values(*row));
    }
  });
  const RunResult result = simulation->run(out, &observer);
  done = true;
  reporter.join();
  std::signal(SIGINT, SIG_DFL);
  if (const auto row = observer.latest()) line.update(progress_values(*row), true);
  line.finish();

  const std::string status(to_string(result.status));
  if (options.json) {
    std::printf("{\"status\":%s,\"end_reason\":%s,\"message\":%s,\"history_rows\":%zu,\"out\":%s}\n",
                json_quote(status).c_str(), json_quote(result.end_reason).c_str(),
                json_quote(result.message).c_str(), result.history_rows,
                json_quote(options.out).c_str());
  }
  std::fprintf(stderr, "crater: %s (%s), %zu history rows%s%s, result %s\n", status.c_str(),
               result.end_reason.c_str(), result.history_rows, result.message.empty() ? "" : ": ",
               result.message.c_str(), options.out.c_str());
  switch (result.status) {
    case RunStatus::completed: return kOk;
    case RunStatus::cancelled: return kJobCancelled;
    case RunStatus::failed:
    case RunStatus::suspended: break;  // only a run with a CheckpointPolicy suspends
  }
  return kJobFailed;
}

}  // namespace crater::cli
