#pragma once
// The verbs of `crater`. Each returns the process exit code:
//   0 success (for watch/submit --watch/cancel --wait: the job SUCCEEDED,
//     or for cancel: was cancelled), 1 usage or local I/O error,
//   2 spec refused, 3 run/job FAILED, 4 run/job CANCELLED,
//   5 the daemon refused the call or could not be reached.
#include <map>
#include <string>
#include <vector>

#include "spec_input.hpp"

namespace crater::cli {

enum ExitCode : int {
  kOk = 0,
  kLocalError = 1,
  kSpecRefused = 2,
  kJobFailed = 3,
  kJobCancelled = 4,
  kRpcError = 5,
};

struct RunOptions {
  std::string spec_path;
  std::string out;
  int threads = 0;  // 0 = the spec's numerics.threads
  bool json = false;
};
int run_in_process(const RunOptions& options);

struct RemoteOptions {
  std::string server = "127.0.0.1:50051";
  std::string token_file;
  std::string tls_ca;
  bool json = false;
};

struct SubmitOptions {
  std::string spec_path;  // empty: the flags alone (on the scene defaults)
  SpecOverrides overrides;
  bool watch = false;
};
int submit_command(const RemoteOptions& remote, const SubmitOptions& options);
int watch_command(const RemoteOptions& remote, const std::string& id);
int status_command(const RemoteOptions& remote, const std::string& id);
struct ListOptions {
  std::string state;  // empty = all
  std::map<std::string, std::string> labels;
  int limit = 0;      // 0 = all
};
int list_command(const RemoteOptions& remote, const ListOptions& options);
int cancel_command(const RemoteOptions& remote, const std::string& id, bool wait);
int fetch_command(const RemoteOptions& remote, const std::string& id, const std::string& out);

// `crater campaign` (DESIGN §6, Campaigns).
struct CampaignOptions {
  std::string study_path;
  std::string out_dir;
  std::vector<std::string> servers;  // daemon backend; empty = --server
  std::string backend = "daemon";    // daemon | slurm | local
  int max_in_flight = 0;             // points submitted at once; 0 = 2 per daemon
  int retries = 1;                   // a failed point runs again this many times
  double reattach_timeout = 300.0;   // s a daemon may be away before its points move
  double poll_interval = 0.5;        // s between passes over the daemons
  int threads = 0;                   // local backend: OpenMP threads (0 = the spec's)
  bool dry_run = false;              // expand and validate, print the points, run nothing
};
int campaign_run(const RemoteOptions& remote, const CampaignOptions& options);
int campaign_status(const RemoteOptions& remote, const std::string& dir);
// DIR/report.md and the plots, drawn by `python3 -m crater campaign report`.
int campaign_report(const std::string& dir);

}  // namespace crater::cli
