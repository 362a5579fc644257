// `crater campaign run | status` (DESIGN §6, Campaigns): every point of a
// study over one or more daemons or in this process, a live table, and a
// directory that a rerun resumes.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include "campaign_record.hpp"
#include "commands.hpp"
#include "connection.hpp"
#include "io/result_summary.hpp"
#include "json_text.hpp"

namespace crater::cli {

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
extern "C" void on_campaign_interrupt(int) { g_interrupted = true; }

// A label that ties a daemon's job to this campaign directory, so that a
// rerun finds the jobs a crash left unrecorded and two campaigns of the same
// name never adopt each other's jobs.
std::string directory_tag(const std::filesystem::path& dir) {
  const std::string absolute = std::filesystem::absolute(dir).lexically_normal().string();
  char text[24];
  std::snprintf(text, sizeof text, "%016zx", std::hash<std::string>{}(absolute));
  return text;
}

// The live table: one row per point; redrawn in place on a terminal, a line
// per change otherwise (logs, CI).
class Table {
 public:
  explicit Table(bool json) : json_(json), terminal_(!json && isatty(STDOUT_FILENO)) {}

  void draw(const v1::CampaignRecord& record) {
    if (json_) return;
    std::vector<std::string> lines, keys;
    for (const auto& point : record.points()) {
      lines.push_back(row(point));
      keys.push_back(point_state_text(point.state()) + (" " + point.server()) + " " + point.job_id());
    }
    if (terminal_) {
      if (!previous_.empty()) std::printf("\033[%zuA", previous_.size());
      for (const auto& line : lines) std::printf("\r\033[K%s\n", line.c_str());
    } else {  // a log: a line when a point changes state or job, not per sample
      for (std::size_t i = 0; i < lines.size(); ++i)
        if (i >= keys_.size() || keys_[i] != keys[i]) std::printf("%s\n", lines[i].c_str());
    }
    std::fflush(stdout);
    previous_ = lines;
    keys_ = keys;
  }

  static std::string row(const v1::CampaignPoint& point) {
    char text[512];
    const std::string where = point.job_id().empty() ? point.server() : point.server() + " " + point.job_id();
    std::snprintf(text, sizeof text, "%-6s %-9s %5.1f%% depth %7.3f mm  %-40s %s", point.name().c_str(),
                  point_state_text(point.state()), 100.0 * point.progress(), 1e3 * point.depth(),
                  describe_params(point.params()).c_str(), where.c_str());
    std::string line = text;
    if (point.state() == v1::POINT_FAILED) line += "  " + one_line(point.message());
    return line;
  }

 private:
  bool json_, terminal_;
  std::vector<std::string> previous_, keys_;
};

// What a backend reports back about one point.
void record_failure(v1::CampaignPoint& point, const std::string& message, int retries) {
  point.set_failures(point.failures() + 1);
  point.set_message(message);
  point.set_job_id("");
  point.set_progress(0.0);
  point.set_state(static_cast<int>(point.failures()) > retries ? v1::POINT_FAILED : v1::POINT_PENDING);
}

// A new attempt of the point is with the backend under this id.
void mark_submitted(v1::CampaignPoint& point, const std::string& server, const std::string& id) {
  point.set_server(server);
  point.set_job_id(id);
  point.set_attempts(point.attempts() + 1);
  point.set_state(v1::POINT_SUBMITTED);
  point.set_progress(0.0);
}

int count_in_flight(const v1::CampaignRecord& record) {
  int count = 0;
  for (const auto& point : record.points()) count += point.state() == v1::POINT_SUBMITTED;
  return count;
}

v1::JobSpec labelled_spec(const Study& study, const v1::CampaignPoint& point, const std::string& tag) {
  for (const StudyPoint& candidate : study.points) {
    if (candidate.name != point.name()) continue;
    v1::JobSpec spec = candidate.spec;
    (*spec.mutable_labels())["campaign"] = study.name;
    (*spec.mutable_labels())["campaign_point"] = point.name();
    (*spec.mutable_labels())["campaign_dir"] = tag;
    if (spec.name().empty()) spec.set_name(study.name + "/" + point.name());
    return spec;
  }
  throw std::logic_error("no study point " + point.name());
}

// --- the daemon backend ----------------------------------------------------

class DaemonBackend {
 public:
  DaemonBackend(const RemoteOptions& remote, const CampaignOptions& options, const std::filesystem::path& dir,
                const Study& study, v1::CampaignRecord& record)
      : options_(options), dir_(dir), study_(study), record_(record), tag_(directory_tag(dir)) {
    std::vector<std::string> servers = options.servers;
    if (servers.empty()) servers.push_back(remote.server);
    for (const auto& server : servers) {
      RemoteOptions one = remote;
      one.server = server;
      daemons_[server].connection = std::make_unique<Connection>(one);
    }
  }

  // One pass: follow every submitted point, cancel abandoned jobs, place
  // pending points. Returns true when something in the record changed.
  bool step() {
    bool changed = false;
    for (auto& point : *record_.mutable_points())
      if (point.state() == v1::POINT_SUBMITTED) changed |= follow(point);
    changed |= cancel_abandoned();
    for (auto& point : *record_.mutable_points()) {
      if (point.state() != v1::POINT_PENDING || in_flight() >= max_in_flight()) continue;
      changed |= place(point);
    }
    return changed;
  }

 private:
  struct Daemon {
    std::unique_ptr<Connection> connection;
    bool reachable = true;
  };

  int max_in_flight() const {
    return options_.max_in_flight > 0 ? options_.max_in_flight : 2 * static_cast<int>(daemons_.size());
  }

  int in_flight() const { return count_in_flight(record_); }

  static bool lost(const grpc::Status& status) {
    return status.error_code() == grpc::StatusCode::UNAVAILABLE ||
           status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED ||
           status.error_code() == grpc::StatusCode::CANCELLED;
  }

  void short_deadline(grpc::ClientContext& context, const Daemon& daemon) const {
    daemon.connection->prepare(context);
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  }

  bool follow(v1::CampaignPoint& point) {
    auto found = daemons_.find(point.server());
    if (found == daemons_.end()) {  // a daemon this rerun was not given: submit afresh
      point.set_state(v1::POINT_PENDING);
      return true;
    }
    Daemon& daemon = found->second;
    grpc::ClientContext context;
    short_deadline(context, daemon);
    v1::GetJobRequest request;
    request.set_id(point.job_id());
    v1::Job job;
    const grpc::Status status = daemon.connection->stub().GetJob(&context, request, &job);
    if (!status.ok()) return detached(point, daemon, status);
    daemon.reachable = true;
    away_.erase(point.name());
    const double depth = job.has_last_sample() ? job.last_sample().penetration_depth() : 0.0;
    bool changed = point.progress() != job.progress() || point.depth() != depth;
    point.set_progress(job.progress());
    point.set_depth(depth);
    if (job.state() == v1::SUCCEEDED) return fetch(point, daemon) || changed;
    if (job.state() == v1::FAILED || job.state() == v1::CANCELLED) {
      record_failure(point, (job.state() == v1::CANCELLED ? "cancelled on the daemon: " : "") + job.message(),
                     options_.retries);
      return true;
    }
    return changed;
  }

  bool detached(v1::CampaignPoint& point, Daemon& daemon, const grpc::Status& status) {
    if (status.error_code() == grpc::StatusCode::NOT_FOUND) {  // the daemon lost its store
      point.set_state(v1::POINT_PENDING);
      point.set_job_id("");
      return true;
    }
    if (!lost(status)) return false;
    daemon.reachable = false;
    const auto now = Clock::now();
    const auto since = away_.emplace(point.name(), now).first->second;
    if (std::chrono::duration<double>(now - since).count() < options_.reattach_timeout) return false;
    // With nowhere else to run it, giving up would only cancel the job (and
    // its checkpoints) on the daemon it is waiting for: keep waiting.
    if (!another_answers(point.server())) return false;
    // Given up on: run it elsewhere, and cancel this job if its daemon returns.
    v1::AbandonedJob* abandoned = point.add_abandoned();
    abandoned->set_server(point.server());
    abandoned->set_job_id(point.job_id());
    point.set_state(v1::POINT_PENDING);
    point.set_job_id("");
    point.set_server("");
    away_.erase(point.name());
    return true;
  }

  bool another_answers(const std::string& away) {
    for (auto& [server, daemon] : daemons_) {
      if (server == away) continue;
      daemon.reachable = load(daemon) >= 0;
      if (daemon.reachable) return true;
    }
    return false;
  }

  bool fetch(v1::CampaignPoint& point, Daemon& daemon) {
    std::filesystem::create_directories(dir_ / "results");
    const FetchOutcome outcome = fetch_to_file(*daemon.connection, point.job_id(), result_path(dir_, point.name()));
    if (!outcome.ok()) return false;  // tried again next pass
    point.set_state(v1::POINT_SUCCEEDED);
    point.set_result("results/" + point.name() + ".h5");
    point.set_progress(1.0);
    return true;
  }

  bool cancel_abandoned() {
    bool changed = false;
    for (auto& point : *record_.mutable_points()) {
      auto* list = point.mutable_abandoned();
      for (int i = list->size() - 1; i >= 0; --i) {
        auto found = daemons_.find(list->Get(i).server());
        if (found == daemons_.end()) continue;
        grpc::ClientContext context;
        short_deadline(context, found->second);
        v1::CancelJobRequest request;
        request.set_id(list->Get(i).job_id());
        v1::Job job;
        const grpc::Status status = found->second.connection->stub().CancelJob(&context, request, &job);
        if (status.ok() || status.error_code() == grpc::StatusCode::NOT_FOUND ||
            status.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
          list->DeleteSubrange(i, 1);
          changed = true;
        }
      }
    }
    return changed;
  }

  // Jobs of this campaign point still alive on a daemon: a crash between
  // SubmitJob and saving the record left one unrecorded.
  bool adopt(v1::CampaignPoint& point) {
    for (auto& [server, daemon] : daemons_) {
      grpc::ClientContext context;
      short_deadline(context, daemon);
      v1::ListJobsRequest request;
      (*request.mutable_labels())["campaign_dir"] = tag_;
      (*request.mutable_labels())["campaign_point"] = point.name();
      v1::ListJobsResponse response;
      if (!daemon.connection->stub().ListJobs(&context, request, &response).ok()) continue;
      for (const v1::Job& job : response.jobs()) {
        bool abandoned = false;
        for (const auto& a : point.abandoned()) abandoned |= a.server() == server && a.job_id() == job.id();
        if (abandoned || job.state() == v1::FAILED || job.state() == v1::CANCELLED) continue;
        point.set_server(server);
        point.set_job_id(job.id());
        point.set_state(v1::POINT_SUBMITTED);
        return true;
      }
    }
    return false;
  }

  // Jobs queued or running on the daemon, ours or anyone's; -1 if unreachable.
  int load(Daemon& daemon) {
    int count = 0;
    for (const v1::JobState state : {v1::QUEUED, v1::RUNNING}) {
      grpc::ClientContext context;
      short_deadline(context, daemon);
      v1::ListJobsRequest request;
      request.set_state(state);
      request.set_page_size(1000);
      v1::ListJobsResponse response;
      if (!daemon.connection->stub().ListJobs(&context, request, &response).ok()) return -1;
      count += response.jobs_size();
    }
    return count;
  }

  bool place(v1::CampaignPoint& point) {
    if (adopt(point)) return true;
    std::string best;
    int best_load = 0;
    for (auto& [server, daemon] : daemons_) {
      const int jobs = load(daemon);
      daemon.reachable = jobs >= 0;
      if (jobs >= 0 && (best.empty() || jobs < best_load)) best = server, best_load = jobs;
    }
    if (best.empty()) return false;  // nobody reachable: wait
    Daemon& daemon = daemons_[best];
    grpc::ClientContext context;
    short_deadline(context, daemon);
    v1::Job job;
    const grpc::Status status =
        daemon.connection->stub().SubmitJob(&context, labelled_spec(study_, point, tag_), &job);
    if (status.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
      point.set_failures(static_cast<std::uint32_t>(options_.retries) + 1);
      point.set_message("refused by " + best + ": " + status.error_message());
      point.set_state(v1::POINT_FAILED);
      return true;
    }
    if (!status.ok()) return false;
    mark_submitted(point, best, job.id());
    return true;
  }

  const CampaignOptions& options_;
  std::filesystem::path dir_;
  const Study& study_;
  v1::CampaignRecord& record_;
  std::string tag_;
  std::map<std::string, Daemon> daemons_;
  std::map<std::string, Clock::time_point> away_;  // point -> when its daemon stopped answering
};

// --- the Slurm backend -----------------------------------------------------

// `command` with its arguments single-quoted for the shell; stdout into
// `out`. Returns the exit status (-1 if it could not start).
int capture(const std::vector<std::string>& command, std::string& out) {
  std::string line;
  for (const auto& word : command) {
    std::string quoted = "'";
    for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += quoted + "' ";
  }
  line += "2>&1";
  out.clear();
  FILE* pipe = popen(line.c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string last_line(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::string line, last;
  while (std::getline(file, line)) {
    // crater run's progress line redraws with \r: keep what follows the last one.
    const auto cut = line.rfind('\r');
    if (cut != std::string::npos) line = line.substr(cut + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

// Each point is an `sbatch` of `crater run` (DESIGN §6), followed with
// `squeue` and `scontrol show job` (accounting, and so sacct, is optional on
// a cluster; scontrol knows a finished job for MinJobAge).
class SlurmBackend {
 public:
  SlurmBackend(const CampaignOptions& options, const std::filesystem::path& dir, const Study& study,
               v1::CampaignRecord& record)
      : options_(options), dir_(std::filesystem::absolute(dir)), study_(study), record_(record),
        tag_(directory_tag(dir)), crater_(std::filesystem::read_symlink("/proc/self/exe")) {
    std::filesystem::create_directories(dir_ / "slurm");
    std::filesystem::create_directories(dir_ / "results");
  }

  bool step() {
    bool changed = false;
    for (auto& point : *record_.mutable_points())
      if (point.state() == v1::POINT_SUBMITTED) changed |= follow(point);
    for (auto& point : *record_.mutable_points()) {
      if (point.state() != v1::POINT_PENDING || in_flight() >= max_in_flight()) continue;
      changed |= adopt(point) || submit(point);
    }
    return changed;
  }

 private:
  std::string job_name(const std::string& point) const { return "crater-" + tag_ + "-" + point; }
  std::filesystem::path log_of(const std::string& point) const { return dir_ / "slurm" / (point + ".log"); }

  int max_in_flight() const { return options_.max_in_flight > 0 ? options_.max_in_flight : 64; }
  int in_flight() const { return count_in_flight(record_); }

  // "PENDING", "RUNNING", "COMPLETED", ... or empty when Slurm no longer knows the job.
  std::string job_state(const std::string& id, std::string& exit_code) {
    std::string out;
    if (capture({"scontrol", "show", "job", "-o", id}, out) != 0) return {};
    auto field = [&](const std::string& key) {
      const auto at = out.find(key + "=");
      if (at == std::string::npos) return std::string();
      const auto start = at + key.size() + 1;
      return out.substr(start, out.find_first_of(" \n", start) - start);
    };
    exit_code = field("ExitCode");
    return field("JobState");
  }

  bool follow(v1::CampaignPoint& point) {
    std::string exit_code;
    const std::string state = job_state(point.job_id(), exit_code);
    static const std::vector<std::string> running = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING",
                                                     "SUSPENDED", "REQUEUED", "RESIZING"};
    if (std::find(running.begin(), running.end(), state) != running.end()) return false;
    const bool result = std::filesystem::exists(result_path(dir_, point.name()));
    if ((state == "COMPLETED" || state.empty()) && result) {
      point.set_state(v1::POINT_SUCCEEDED);
      point.set_result("results/" + point.name() + ".h5");
      point.set_progress(1.0);
      try {
        const SummaryFigures figures = read_result_summary(result_path(dir_, point.name()).string());
        if (figures.numbers.count("max_penetration_depth")) point.set_depth(figures.numbers.at("max_penetration_depth"));
      } catch (const std::exception&) {
      }
      return true;
    }
    const std::string why = state.empty() ? "the Slurm job is gone and left no result"
                                          : "Slurm job " + state + " (exit " + exit_code + ")";
    record_failure(point, why + ": " + last_line(log_of(point.name())), options_.retries);
    return true;
  }

  // A job of this point still queued or running: a crash between sbatch and
  // saving the record left it unrecorded.
  bool adopt(v1::CampaignPoint& point) {
    std::string out;
    if (capture({"squeue", "-h", "-n", job_name(point.name()), "-o", "%i"}, out) != 0) return false;
    const std::string id = out.substr(0, out.find_first_of(" \n"));
    if (id.empty()) return false;
    point.set_server("slurm");
    point.set_job_id(id);
    point.set_state(v1::POINT_SUBMITTED);
    return true;
  }

  bool submit(v1::CampaignPoint& point) {
    const std::filesystem::path spec = dir_ / "slurm" / (point.name() + ".json");
    {
      std::ofstream file(spec, std::ios::trunc);
      file << spec_to_json(labelled_spec(study_, point, tag_));
      if (!file.flush()) throw std::runtime_error("cannot write " + spec.string());
    }
    std::vector<std::string> command = {"sbatch", "--parsable", "--job-name=" + job_name(point.name()),
                                        "--output=" + log_of(point.name()).string()};
    if (options_.threads > 0) command.push_back("--cpus-per-task=" + std::to_string(options_.threads));
    command.push_back("--wrap=exec '" + crater_.string() + "' run --spec '" + spec.string() + "' --out '" +
                      result_path(dir_, point.name()).string() + "'" +
                      (options_.threads > 0 ? " --threads " + std::to_string(options_.threads) : ""));
    std::string out;
    if (capture(command, out) != 0) {
      point.set_message("sbatch: " + one_line(out));
      return true;  // tried again next pass; the message tells the table why
    }
    mark_submitted(point, "slurm", out.substr(0, out.find_first_of(";\n")));
    return true;
  }

  const CampaignOptions& options_;
  std::filesystem::path dir_;
  const Study& study_;
  v1::CampaignRecord& record_;
  std::string tag_;
  std::filesystem::path crater_;
};

// --- the local backend -----------------------------------------------------

class ProgressObserver final : public RunObserver {
 public:
  ProgressObserver(v1::CampaignPoint& point, double end_time) : point_(point), end_time_(end_time) {}
  void on_sample(const HistoryRow& row) override {
    const double time = row[history_index("time")];
    progress_ = end_time_ > 0.0 ? std::min(1.0, time / end_time_) : 0.0;
    depth_ = row[history_index("penetration_depth")];
  }
  void publish() {
    point_.set_progress(progress_);
    point_.set_depth(depth_);
  }

 private:
  v1::CampaignPoint& point_;
  double end_time_;
  std::atomic<double> progress_{0.0}, depth_{0.0};
};

// Runs one point in this process; the table is redrawn while it runs.
void run_local_point(const CampaignOptions& options, const std::filesystem::path& dir, const Study& study,
                     v1::CampaignRecord& record, v1::CampaignPoint& point, Table& table) {
  const v1::JobSpec spec = labelled_spec(study, point, directory_tag(dir));
  point.set_server("local");
  point.set_attempts(point.attempts() + 1);
  point.set_state(v1::POINT_SUBMITTED);
  save_record(dir, record);
  std::filesystem::create_directories(dir / "results");
  Simulation simulation(spec, options.threads);
  ProgressObserver observer(point, resolve_spec(spec).numerics().end_time());
  RunResult result;
  std::atomic<bool> done{false};
  std::thread worker([&] {
    result = simulation.run(result_path(dir, point.name()), &observer);
    done = true;
  });
  bool cancelled = false;
  while (!done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    observer.publish();
    table.draw(record);
    if (g_interrupted && !cancelled) {
      simulation.cancel();
      cancelled = true;
    }
  }
  worker.join();
  observer.publish();
  if (result.status == RunStatus::completed) {
    point.set_state(v1::POINT_SUCCEEDED);
    point.set_result("results/" + point.name() + ".h5");
    point.set_progress(1.0);
  } else if (result.status == RunStatus::cancelled) {
    std::error_code ignored;
    std::filesystem::remove(result_path(dir, point.name()), ignored);  // partial: run again on resume
    point.set_state(v1::POINT_PENDING);
    point.set_attempts(point.attempts() - 1);
  } else {
    std::error_code ignored;
    std::filesystem::remove(result_path(dir, point.name()), ignored);
    record_failure(point, result.message, options.retries);
  }
}

// A job given up on while its daemon was away is cancelled when the daemon
// is seen again; one whose daemon has not come back by the end could still
// finish there a second time, so the user is told where it is.
void warn_of_abandoned_jobs(const v1::CampaignRecord& record) {
  for (const auto& point : record.points())
    for (const auto& job : point.abandoned())
      std::fprintf(stderr,
                   "crater: %s: job %s on %s was given up on while that daemon was away and is not cancelled yet; "
                   "run this command again once it is back (or cancel the job there)\n",
                   point.name().c_str(), job.job_id().c_str(), job.server().c_str());
}

bool all_done(const v1::CampaignRecord& record) {
  for (const auto& point : record.points())
    if (!point_done(point)) return false;
  return true;
}

int summary_exit(const v1::CampaignRecord& record, bool json) {
  int succeeded = 0, failed = 0, open = 0;
  for (const auto& point : record.points()) {
    succeeded += point.state() == v1::POINT_SUCCEEDED;
    failed += point.state() == v1::POINT_FAILED;
    open += !point_done(point);
  }
  if (json) {
    std::printf("{\"campaign\":%s,\"points\":%d,\"succeeded\":%d,\"failed\":%d,\"unfinished\":%d}\n",
                json_quote(record.name()).c_str(), record.points_size(), succeeded, failed, open);
  } else {
    std::printf("campaign %s: %d points, %d succeeded, %d failed, %d unfinished\n", record.name().c_str(),
                record.points_size(), succeeded, failed, open);
  }
  if (open > 0) return kJobCancelled;
  return failed > 0 ? kJobFailed : kOk;
}

// Passes over a backend until every point has ended or Ctrl-C; the record
// and the CSV are rewritten whenever a pass changed something.
template <class Backend>
void follow_until_done(Backend& backend, const std::filesystem::path& dir, v1::CampaignRecord& record,
                       Table& table, double poll_interval) {
  while (!g_interrupted) {
    if (backend.step()) {
      save_record(dir, record);
      write_results_csv(dir, record);
    }
    table.draw(record);
    if (all_done(record)) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_interval));
  }
}

}  // namespace

int campaign_run(const RemoteOptions& remote, const CampaignOptions& options) {
  const Study study = expand_study(read_spec_file(options.study_path));  // every point validated first
  if (options.dry_run) {
    for (const StudyPoint& point : study.points) {
      if (remote.json) {
        std::printf("{\"point\":%s,\"params\":%s}\n", json_quote(point.name).c_str(),
                    params_json(point.params).c_str());
      } else {
        std::printf("%-6s %s\n", point.name.c_str(), describe_params(point.params).c_str());
      }
    }
    if (!remote.json) std::printf("%zu points, every one valid\n", study.points.size());
    return kOk;
  }
  const std::filesystem::path dir(options.out_dir);
  std::filesystem::create_directories(dir);
  v1::CampaignRecord record = open_record(dir, study, options.backend);
  save_record(dir, record);
  g_interrupted = false;
  auto previous_int = std::signal(SIGINT, on_campaign_interrupt);
  auto previous_term = std::signal(SIGTERM, on_campaign_interrupt);
  Table table(remote.json);
  table.draw(record);
  if (options.backend == "local") {
    for (auto& point : *record.mutable_points()) {
      if (g_interrupted) break;
      // A point left SUBMITTED by a killed local run starts again.
      if (point.state() == v1::POINT_SUBMITTED) point.set_state(v1::POINT_PENDING);
      while (point.state() == v1::POINT_PENDING && !g_interrupted) {
        run_local_point(options, dir, study, record, point, table);
        save_record(dir, record);
        write_results_csv(dir, record);
      }
    }
  } else if (options.backend == "slurm") {
    SlurmBackend backend(options, dir, study, record);
    follow_until_done(backend, dir, record, table, options.poll_interval);
  } else {
    DaemonBackend backend(remote, options, dir, study, record);
    follow_until_done(backend, dir, record, table, options.poll_interval);
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  save_record(dir, record);
  write_results_csv(dir, record);
  table.draw(record);
  warn_of_abandoned_jobs(record);
  return summary_exit(record, remote.json);
}

int campaign_report(const std::string& dir) {
  (void)read_record(dir);  // a clear error here for a directory that holds no campaign
  // The tables and plots are drawn by the Python client from the directory
  // alone (one implementation): python3 -m crater campaign report DIR.
  const char* configured = std::getenv("CRATER_PYTHONPATH");
  std::string path = configured && *configured ? configured : CRATER_PYTHON_DIR;
  if (const char* existing = std::getenv("PYTHONPATH"); existing && *existing) path += std::string(":") + existing;
  setenv("PYTHONPATH", path.c_str(), 1);
  const char* python = "/usr/bin/python3";
  std::fflush(stdout);
  execl(python, python, "-m", "crater", "campaign", "report", dir.c_str(), static_cast<char*>(nullptr));
  std::fprintf(stderr, "crater: cannot start %s for the report: %s\n", python, std::strerror(errno));
  return kLocalError;
}

int campaign_status(const RemoteOptions& remote, const std::string& dir) {
  const v1::CampaignRecord record = read_record(dir);
  if (!remote.json) {
    std::printf("campaign %s (%s backend), %s\n", record.name().c_str(), record.backend().c_str(), dir.c_str());
    for (const auto& point : record.points()) std::printf("%s\n", Table::row(point).c_str());
  }
  return summary_exit(record, remote.json);
}

}  // namespace crater::cli
