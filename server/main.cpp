// craterd: the crater job daemon (DESIGN §6). Queues impact jobs, runs them
// on worker threads through the core's Simulation API, streams their
// histories to watchers and serves the HDF5 results.
#include <fcntl.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "crater_service.hpp"
#include "history_sample.hpp"
#include "job_store.hpp"
#include "scheduler.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string listen = "127.0.0.1:50051";
  fs::path data_dir = "./crater-data";
  int workers = 1;
  int threads_per_job = 1;
  std::size_t max_queue = 1000;
  fs::path auth_token_file;
  fs::path tls_cert;
  fs::path tls_key;
  fs::path ready_file;
  double grace_period = 0.0;
  double checkpoint_interval = 60.0;
  std::string log_level = "info";
};

class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string read_small_file(const fs::path& path, std::size_t limit) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw StartupError("cannot read " + path.string() + ": " + std::strerror(errno));
  std::string text(limit + 1, '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(file.gcount()));
  if (text.size() > limit) throw StartupError(path.string() + " is larger than expected");
  return text;
}

std::string read_token(const fs::path& path) {
  std::string token = read_small_file(path, 4096);
  const auto first = token.find_first_not_of(" \t\r\n");
  const auto last = token.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) throw StartupError("the token file " + path.string() + " is empty");
  token = token.substr(first, last - first + 1);
  if (token.find_first_of(" \t\r\n") != std::string::npos) {
    throw StartupError("the token file " + path.string() + " holds more than one word");
  }
  const auto permissions = fs::status(path).permissions();
  if ((permissions & (fs::perms::group_read | fs::perms::others_read)) != fs::perms::none) {
    spdlog::warn("the token file {} is readable by other users (chmod 600 it)", path.string());
  }
  return token;
}

bool is_loopback(const std::string& address) {
  return address.starts_with("127.") || address.starts_with("localhost:") ||
         address.starts_with("[::1]:") || address.starts_with("unix:");
}

// host:port with the port the server actually bound (for --listen host:0).
std::string bound_address(const std::string& listen, int port) {
  if (listen.starts_with("unix:")) return listen;
  const auto colon = listen.rfind(':');
  return listen.substr(0, colon) + ":" + std::to_string(port);
}

// One daemon per data directory: a second one would re-queue the first's
// running jobs. The lock goes with the process, even on SIGKILL.
int lock_data_dir(const fs::path& data_dir) {
  const auto path = data_dir / "craterd.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw StartupError("cannot open " + path.string() + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    throw StartupError("another craterd uses " + data_dir.string());
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::write(fd, pid.data(), pid.size());
  return fd;
}

void write_ready_file(const fs::path& path, const std::string& address) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary);
    file << address << "\n";
    if (!file) throw StartupError("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

std::shared_ptr<grpc::ServerCredentials> server_credentials(const Options& options) {
  if (options.tls_cert.empty() && options.tls_key.empty()) return grpc::InsecureServerCredentials();
  if (options.tls_cert.empty() || options.tls_key.empty()) {
    throw StartupError("--tls-cert and --tls-key go together");
  }
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back(
      {read_small_file(options.tls_key, 1 << 20), read_small_file(options.tls_cert, 1 << 20)});
  return grpc::SslServerCredentials(ssl);
}

// Half-written results of runs the daemon died in; those jobs run again.
void remove_stale_temporaries(const fs::path& results) {
  for (const auto& entry : fs::directory_iterator(results)) {
    if (entry.is_regular_file() && entry.path().extension() == ".tmp") {
      spdlog::info("removing the half-written {}", entry.path().string());
      std::error_code ignored;
      fs::remove(entry.path(), ignored);
    }
  }
}

int serve(const Options& options) {
  craterd::check_history_fields();
  fs::create_directories(options.data_dir / "results");
  const int lock_fd = lock_data_dir(options.data_dir);
  remove_stale_temporaries(options.data_dir / "results");
  const std::string token =
      options.auth_token_file.empty() ? std::string() : read_token(options.auth_token_file);
  if (token.empty() && !is_loopback(options.listen)) {
    spdlog::warn("listening on {} without --auth-token-file: anyone who can reach it may submit",
                 options.listen);
  }

  // Signals are taken by sigwait below; block them before any thread starts
  // so that every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  craterd::JobStore store(options.data_dir / "jobs.db");
  craterd::SchedulerOptions scheduler_options;
  scheduler_options.workers = options.workers;
  scheduler_options.threads_per_job = options.threads_per_job;
  scheduler_options.max_queue = options.max_queue;
  scheduler_options.results_dir = options.data_dir / "results";
  scheduler_options.checkpoint_interval = options.checkpoint_interval;
  scheduler_options.checkpoints_dir = options.data_dir / "checkpoints";
  craterd::Scheduler scheduler(store, scheduler_options);
  craterd::CraterService service(
      store, scheduler, {token, options.threads_per_job, scheduler_options.results_dir});

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(options.listen, server_credentials(options), &port);
  builder.RegisterService(&service);
  auto server = builder.BuildAndStart();
  if (!server || (port == 0 && !options.listen.starts_with("unix:"))) {
    throw StartupError("cannot listen on " + options.listen);
  }
  const std::string address = bound_address(options.listen, port);
  auto* health = server->GetHealthCheckService();
  health->SetServingStatus("crater.v1.CraterService", true);

  scheduler.start();
  spdlog::info("craterd listening on {} (data {}, {} workers x {} threads, queue {}, auth {}, tls {})",
               address, fs::absolute(options.data_dir).string(), options.workers,
               options.threads_per_job, options.max_queue, token.empty() ? "off" : "token",
               options.tls_cert.empty() ? "off" : "on");
  if (!options.ready_file.empty()) write_ready_file(options.ready_file, address);

  int received = 0;
  sigwait(&signals, &received);
  spdlog::info("{} received: shutting down", received == SIGTERM ? "SIGTERM" : "SIGINT");
  health->SetServingStatus(false);
  scheduler.stop_accepting();
  if (options.grace_period > 0) {
    spdlog::info("waiting up to {} s for running jobs", options.grace_period);
    scheduler.wait_for_running(
        std::chrono::milliseconds(static_cast<long>(options.grace_period * 1000)));
  }
  scheduler.shutdown();
  // Watch streams end by themselves once the scheduler stops (UNAVAILABLE,
  // within one poll); the deadline only bounds the wait for idle client
  // connections to go away.
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
  server->Wait();
  ::close(lock_fd);
  spdlog::info("craterd stopped");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"craterd: the crater job daemon (gRPC service crater.v1.CraterService)"};
  Options options;
  app.add_option("--listen", options.listen, "address to listen on (host:port, port 0 = any free)")
      ->capture_default_str();
  app.add_option("--data-dir", options.data_dir, "job database and results")->capture_default_str();
  app.add_option("--workers", options.workers, "jobs run at once")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--threads-per-job", options.threads_per_job,
                 "OpenMP threads of each job (0 = the spec's numerics.threads)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--max-queue", options.max_queue,
                 "queued jobs accepted at once; more get RESOURCE_EXHAUSTED")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  app.add_option("--auth-token-file", options.auth_token_file,
                 "require 'authorization: Bearer <token>' with the token in this file")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-cert", options.tls_cert, "PEM certificate chain (TLS on)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", options.tls_key, "PEM private key")->check(CLI::ExistingFile);
  app.add_option("--ready-file", options.ready_file,
                 "write the bound host:port here once serving");
  app.add_option("--grace-period", options.grace_period,
                 "on SIGTERM, seconds running jobs may take to finish before they are "
                 "interrupted and queued again")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--checkpoint-interval", options.checkpoint_interval,
                 "seconds of wall time between a running job's checkpoints (DESIGN §6); an interrupted "
                 "job goes on from its last one; 0 = none (it runs again from the start)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto logger = spdlog::stderr_logger_mt("craterd");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  spdlog::flush_on(spdlog::level::info);

  try {
    return serve(options);
  } catch (const std::exception& error) {
    spdlog::error("craterd: {}", error.what());
    return 1;
  }
}
