// The verbs that talk to craterd: submit, watch, status, list, cancel, fetch.
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>
#include <grpcpp/grpcpp.h>
#include <openssl/evp.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "connection.hpp"
#include "json_text.hpp"
#include "crater/v1/service.grpc.pb.h"
#include "progress_line.hpp"

namespace crater::cli {

namespace {

using v1::JobState;

const char* code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "ERROR";
  }
}

int rpc_error(const Connection& connection, const grpc::Status& status) {
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) {
    std::fprintf(stderr, "crater: cannot reach craterd at %s: %s\n", connection.server().c_str(),
                 status.error_message().c_str());
  } else if (status.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
    std::fprintf(stderr, "crater: spec refused: %s\n", one_line(status.error_message()).c_str());
    return kSpecRefused;
  } else {
    std::fprintf(stderr, "crater: %s: %s\n", code_name(status.error_code()),
                 status.error_message().c_str());
  }
  return kRpcError;
}

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string text;
  (void)google::protobuf::util::MessageToJsonString(message, &text, options);
  return text;
}

std::string state_name(JobState state) { return v1::JobState_Name(state); }

bool is_terminal(JobState state) {
  return state == v1::SUCCEEDED || state == v1::FAILED || state == v1::CANCELLED;
}

int exit_for(JobState state) {
  switch (state) {
    case v1::SUCCEEDED: return kOk;
    case v1::CANCELLED: return kJobCancelled;
    default: return kJobFailed;
  }
}

std::string local_time(const google::protobuf::Timestamp& timestamp) {
  if (timestamp.seconds() == 0 && timestamp.nanos() == 0) return "-";
  const std::time_t seconds = timestamp.seconds();
  std::tm tm{};
  localtime_r(&seconds, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &tm);
  return text;
}

std::string labels_text(const v1::Job& job) {
  std::string text;
  for (const auto& [key, value] : job.labels()) {
    if (!text.empty()) text += ',';
    text += key + "=" + value;
  }
  return text.empty() ? "-" : text;
}

ProgressValues progress_values(const v1::HistorySample& sample) {
  ProgressValues values;
  values.time = sample.time();
  values.velocity = sample.projectile_velocity();
  values.depth = sample.penetration_depth();
  values.active_particles = sample.active_particles();
  values.mass = sample.target_mass() + sample.sph_mass();
  values.lost_mass = sample.lost_mass();
  values.wall_time = sample.wall_time();
  return values;
}

// How long a watch keeps asking a daemon that went away (a restart): the
// job's samples are all kept, so it goes on where it stopped.
constexpr auto kReconnectWindow = std::chrono::seconds(60);
constexpr auto kReconnectPause = std::chrono::milliseconds(250);

// Follows a job to its end: a progress line on stderr, or (--json) every
// event as one JSON line on stdout. Returns the exit code of the end state.
// A daemon that goes away mid-way is asked again from the next sample (no
// gap, no duplicate); each new stream begins with its job event.
int follow(Connection& connection, const std::string& id, bool json) {
  ProgressLine line(stderr, 0.0, id + " ");
  JobState end = v1::JOB_STATE_UNSPECIFIED;
  std::string message;
  std::string end_reason;
  std::optional<ProgressValues> last;
  std::uint64_t next_index = 0;
  bool unavailable = false;
  auto unavailable_since = std::chrono::steady_clock::now();
  for (;;) {
    grpc::ClientContext context;
    connection.prepare(context, false);
    v1::WatchJobRequest request;
    request.set_id(id);
    request.set_start_index(next_index);
    auto reader = connection.stub().WatchJob(&context, request);
    v1::ProgressEvent event;
    while (reader->Read(&event)) {
      unavailable = false;
      if (json) {
        std::printf("%s\n", to_json(event).c_str());
        std::fflush(stdout);
      }
      switch (event.event_case()) {
        case v1::ProgressEvent::kJob:
          line.set_end_time(event.job().simulated_end_time());
          if (!json && event.job().state() == v1::QUEUED) {
            std::fprintf(stderr, "%s QUEUED (position %llu)\n", id.c_str(),
                         static_cast<unsigned long long>(event.job().queue_position()));
          }
          break;
        case v1::ProgressEvent::kSample:
          next_index = event.sample().index() + 1;
          last = progress_values(event.sample());
          if (!json) line.update(*last);
          break;
        case v1::ProgressEvent::kState:
          if (is_terminal(event.state().state())) {
            end = event.state().state();
            message = event.state().message();
            end_reason = event.state().end_reason();
          } else if (!json) {
            line.finish();
            std::fprintf(stderr, "%s %s%s%s\n", id.c_str(), state_name(event.state().state()).c_str(),
                         event.state().message().empty() ? "" : ": ", event.state().message().c_str());
          }
          break;
        case v1::ProgressEvent::EVENT_NOT_SET: break;
      }
    }
    const grpc::Status status = reader->Finish();
    const auto now = std::chrono::steady_clock::now();
    // A daemon going down ends the stream UNAVAILABLE, or CANCELLED for a
    // call that reaches it while it shuts down (this client never cancels).
    const bool daemon_gone = status.error_code() == grpc::StatusCode::UNAVAILABLE ||
                             status.error_code() == grpc::StatusCode::CANCELLED;
    if (daemon_gone && end == v1::JOB_STATE_UNSPECIFIED &&
        (!unavailable || now - unavailable_since < kReconnectWindow)) {
      if (!unavailable) {
        unavailable = true;
        unavailable_since = now;
        if (!json) {
          line.finish();
          std::fprintf(stderr, "%s: craterd unavailable; reconnecting at sample %llu\n", id.c_str(),
                       static_cast<unsigned long long>(next_index));
        }
      }
      std::this_thread::sleep_for(kReconnectPause);
      continue;
    }
    if (!json && last) line.update(*last, true);
    line.finish();
    if (!status.ok()) return rpc_error(connection, status);
    break;
  }
  if (!json) {
    std::printf("%s %s (%s)%s%s\n", id.c_str(), state_name(end).c_str(),
                end_reason.empty() ? "-" : end_reason.c_str(), message.empty() ? "" : ": ",
                message.c_str());
  }
  return exit_for(end);
}

}  // namespace

int submit_command(const RemoteOptions& remote, const SubmitOptions& options) {
  v1::JobSpec spec;
  try {
    if (!options.spec_path.empty()) spec = parse_spec_json(read_spec_file(options.spec_path));
    apply_overrides(options.overrides, spec);
  } catch (const SpecError& error) {
    std::fprintf(stderr, "crater: spec refused: %s\n", one_line(error.what()).c_str());
    return kSpecRefused;
  }
  Connection connection(remote);
  grpc::ClientContext context;
  connection.prepare(context);
  v1::Job job;
  const grpc::Status status = connection.stub().SubmitJob(&context, spec, &job);
  if (!status.ok()) return rpc_error(connection, status);
  // --json --watch: the event lines alone (the first one is the job).
  if (remote.json && !options.watch) {
    std::printf("%s\n", to_json(job).c_str());
  } else if (!remote.json) {
    std::printf("%s\n", job.id().c_str());
  }
  std::fflush(stdout);
  return options.watch ? follow(connection, job.id(), remote.json) : kOk;
}

int watch_command(const RemoteOptions& remote, const std::string& id) {
  Connection connection(remote);
  return follow(connection, id, remote.json);
}

int status_command(const RemoteOptions& remote, const std::string& id) {
  Connection connection(remote);
  grpc::ClientContext context;
  connection.prepare(context);
  v1::GetJobRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = connection.stub().GetJob(&context, request, &job);
  if (!status.ok()) return rpc_error(connection, status);
  if (remote.json) {
    std::printf("%s\n", to_json(job).c_str());
    return kOk;
  }
  std::printf("id          %s\n", job.id().c_str());
  std::printf("name        %s\n", job.name().empty() ? "-" : job.name().c_str());
  std::printf("labels      %s\n", labels_text(job).c_str());
  std::printf("state       %s", state_name(job.state()).c_str());
  if (job.state() == v1::QUEUED) {
    std::printf(" (position %llu)", static_cast<unsigned long long>(job.queue_position()));
  }
  std::printf("\n");
  if (!job.message().empty()) std::printf("message     %s\n", job.message().c_str());
  if (!job.end_reason().empty()) std::printf("end reason  %s\n", job.end_reason().c_str());
  std::printf("progress    %.1f%% (t %.3f of %.3f us, %llu samples)\n", 100.0 * job.progress(),
              job.simulated_time() * 1e6, job.simulated_end_time() * 1e6,
              static_cast<unsigned long long>(job.sample_count()));
  if (job.has_last_sample()) {
    std::printf("last        %s\n", ProgressLine::format(progress_values(job.last_sample()),
                                                       job.simulated_end_time()).c_str());
  }
  std::printf("created     %s\n", local_time(job.create_time()).c_str());
  std::printf("started     %s (attempt %u", local_time(job.start_time()).c_str(), job.attempts());
  if (job.has_resumed_from()) std::printf(", resumed from its checkpoint at t %.3f us", job.resumed_from() * 1e6);
  std::printf(")\n");
  std::printf("ended       %s\n", local_time(job.end_time()).c_str());
  if (job.result_size() > 0) {
    std::printf("result      %llu bytes, sha256 %s\n",
                static_cast<unsigned long long>(job.result_size()), job.result_sha256().c_str());
  }
  return kOk;
}

int list_command(const RemoteOptions& remote, const ListOptions& options) {
  Connection connection(remote);
  v1::ListJobsRequest request;
  if (!options.state.empty()) {
    JobState state;
    if (!v1::JobState_Parse(options.state, &state) || state == v1::JOB_STATE_UNSPECIFIED) {
      std::fprintf(stderr, "crater: unknown state '%s' (QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED)\n",
                   options.state.c_str());
      return kLocalError;
    }
    request.set_state(state);
  }
  request.mutable_labels()->insert(options.labels.begin(), options.labels.end());
  request.set_page_size(options.limit > 0 ? std::min(options.limit, 1000) : 1000);
  v1::ListJobsResponse all;
  for (;;) {
    grpc::ClientContext context;
    connection.prepare(context);
    v1::ListJobsResponse page;
    const grpc::Status status = connection.stub().ListJobs(&context, request, &page);
    if (!status.ok()) return rpc_error(connection, status);
    for (auto& job : *page.mutable_jobs()) {
      if (options.limit > 0 && all.jobs_size() >= options.limit) break;
      *all.add_jobs() = std::move(job);
    }
    if (page.next_page_token().empty() || (options.limit > 0 && all.jobs_size() >= options.limit)) break;
    request.set_page_token(page.next_page_token());
  }
  if (remote.json) {
    std::printf("%s\n", to_json(all).c_str());
    return kOk;
  }
  std::printf("%-12s  %-9s  %6s  %-19s  %-20s  %s\n", "ID", "STATE", "PROG", "CREATED", "NAME", "LABELS");
  for (const auto& job : all.jobs()) {
    std::printf("%-12s  %-9s  %5.1f%%  %-19s  %-20s  %s\n", job.id().c_str(),
                state_name(job.state()).c_str(), 100.0 * job.progress(),
                local_time(job.create_time()).c_str(), job.name().empty() ? "-" : job.name().c_str(),
                labels_text(job).c_str());
  }
  return kOk;
}

int cancel_command(const RemoteOptions& remote, const std::string& id, bool wait) {
  Connection connection(remote);
  grpc::ClientContext context;
  connection.prepare(context);
  v1::CancelJobRequest request;
  request.set_id(id);
  v1::Job job;
  const grpc::Status status = connection.stub().CancelJob(&context, request, &job);
  if (!status.ok()) return rpc_error(connection, status);
  if (!wait || is_terminal(job.state())) {
    if (remote.json) {
      std::printf("%s\n", to_json(job).c_str());
    } else {
      std::printf("%s %s%s\n", id.c_str(), state_name(job.state()).c_str(),
                  job.state() == v1::RUNNING ? " (stops at its next history sample)" : "");
    }
    return kOk;
  }
  const int code = follow(connection, id, false);
  return code == kJobCancelled || code == kOk ? kOk : code;
}

int fetch_command(const RemoteOptions& remote, const std::string& id, const std::string& out) {
  Connection connection(remote);
  const FetchOutcome outcome = fetch_to_file(connection, id, out);
  if (!outcome.status.ok()) return rpc_error(connection, outcome.status);
  if (!outcome.damage.empty()) {
    std::fprintf(stderr, "crater: %s\n", outcome.damage.c_str());
    return kRpcError;
  }
  if (remote.json) {
    std::printf("{\"id\":%s,\"path\":%s,\"size\":%llu,\"sha256\":\"%s\"}\n", json_quote(id).c_str(),
                json_quote(out).c_str(), static_cast<unsigned long long>(outcome.bytes), outcome.sha256.c_str());
  } else {
    std::printf("%s: %llu bytes, sha256 %s\n", out.c_str(), static_cast<unsigned long long>(outcome.bytes),
                outcome.sha256.c_str());
  }
  return kOk;
}

}  // namespace crater::cli
