#include "crater_service.hpp"

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <thread>
#include <vector>

#include "api/simulation.hpp"
#include "file_digest.hpp"
#include "history_sample.hpp"

namespace craterd {

using crater::v1::JobState;
using google::protobuf::util::TimeUtil;
using grpc::Status;
using grpc::StatusCode;

namespace {

constexpr int kDefaultPageSize = 100;
constexpr int kMaxPageSize = 1000;
constexpr std::uint32_t kDefaultChunk = 1u << 20;
constexpr std::uint32_t kMaxChunk = 2u << 20;
constexpr auto kWatchPoll = std::chrono::milliseconds(250);
// After a batch a watcher lets rows gather this long before it reads again:
// one wake-up and one flush per batch instead of per sample, so that many
// watchers of a densely sampled run cost the machine little; a person
// watching sees no difference.
constexpr auto kWatchBatch = std::chrono::milliseconds(20);

// Compares without an early exit, so the time taken says nothing about how
// much of the token was right.
bool same_secret(std::string_view a, std::string_view b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    difference |= static_cast<unsigned char>(a[i] ^ b[i]);
  }
  return difference == 0;
}

void set_time(std::int64_t microseconds, google::protobuf::Timestamp* timestamp) {
  *timestamp = TimeUtil::MicrosecondsToTimestamp(microseconds);
}

Status not_found(const std::string& id) {
  return Status(StatusCode::NOT_FOUND, "no job with id '" + id + "'");
}

}  // namespace

CraterService::CraterService(JobStore& store, Scheduler& scheduler, ServiceOptions options)
    : store_(store), scheduler_(scheduler), options_(std::move(options)) {}

Status CraterService::authorize(const grpc::ServerContext* context) const {
  if (options_.token.empty()) return Status::OK;
  const auto& metadata = context->client_metadata();
  const auto header = metadata.find("authorization");
  if (header == metadata.end()) {
    spdlog::warn("unauthenticated call from {}: no authorization metadata", context->peer());
    return Status(StatusCode::UNAUTHENTICATED,
                  "this daemon requires the metadata 'authorization: Bearer <token>'");
  }
  const std::string_view presented(header->second.data(), header->second.size());
  if (!same_secret(presented, "Bearer " + options_.token)) {
    spdlog::warn("unauthenticated call from {}: wrong bearer token", context->peer());
    return Status(StatusCode::UNAUTHENTICATED, "wrong bearer token");
  }
  return Status::OK;
}

void CraterService::fill_job(const JobRecord& record, crater::v1::Job* job) const {
  job->set_id(record.id);
  job->set_name(record.name);
  job->mutable_labels()->insert(record.labels.begin(), record.labels.end());
  job->set_state(record.state);
  *job->mutable_spec() = record.spec;
  set_time(record.create_us, job->mutable_create_time());
  if (record.start_us) set_time(record.start_us, job->mutable_start_time());
  if (record.end_us) set_time(record.end_us, job->mutable_end_time());
  job->set_message(record.message);
  job->set_end_reason(record.end_reason);
  job->set_result_size(record.result_size);
  job->set_result_sha256(record.result_sha256);
  job->set_attempts(record.attempts);
  if (record.resumed_from) job->set_resumed_from(*record.resumed_from);

  auto last = record.last_sample;
  auto count = record.sample_count;
  if (record.state == crater::v1::RUNNING) {
    if (const auto log = scheduler_.live_log(record.id)) {
      last = log->last();
      count = log->size();
    }
  }
  if (record.state == crater::v1::QUEUED) {
    job->set_queue_position(scheduler_.queue_position(record.id));
  }
  job->set_sample_count(count);
  const double end_time = record.spec.numerics().end_time();
  job->set_simulated_end_time(end_time);
  if (last) {
    to_sample(*last, count - 1, job->mutable_last_sample());
    const double time = (*last)[crater::history_index("time")];
    job->set_simulated_time(time);
    if (end_time > 0) job->set_progress(std::clamp(time / end_time, 0.0, 1.0));
  }
  if (record.state == crater::v1::SUCCEEDED) job->set_progress(1.0);
}

bool CraterService::load_job(const std::string& id, crater::v1::Job* job) {
  const auto record = store_.get(id);
  if (!record) return false;
  fill_job(*record, job);
  return true;
}

Status CraterService::SubmitJob(grpc::ServerContext* context, const crater::v1::JobSpec* request,
                                crater::v1::Job* response) {
  if (auto status = authorize(context); !status.ok()) return status;
  crater::v1::JobSpec spec = *request;
  if (options_.threads_per_job > 0) spec.mutable_numerics()->set_threads(options_.threads_per_job);
  std::unique_ptr<crater::Simulation> probe;
  try {
    // The one validation path, the same as `crater run`: building the
    // Simulation resolves the spec and refuses what the solver cannot build
    // (resolve_spec alone does not know which scenes this core supports).
    // One probe at a time bounds the memory a burst of submissions can take;
    // the scheduler keeps the probe for the run when a worker is idle.
    std::lock_guard lock(probe_mutex_);
    probe = std::make_unique<crater::Simulation>(spec, options_.threads_per_job);
  } catch (const crater::SpecError& error) {
    spdlog::info("submission refused from {}: {}", context->peer(), error.what());
    context->AddTrailingMetadata("crater-field", error.field());
    return Status(StatusCode::INVALID_ARGUMENT, error.what());
  } catch (const std::exception& error) {
    spdlog::error("submission from {}: the model could not be built: {}", context->peer(),
                  error.what());
    return Status(StatusCode::INTERNAL, std::string("the model could not be built: ") + error.what());
  }
  try {
    const auto record = scheduler_.submit(std::move(probe));
    spdlog::info("job {} submitted: name '{}', {} labels, queue position {}", record.id,
                 record.name, record.labels.size(), scheduler_.queue_position(record.id));
    fill_job(record, response);
    return Status::OK;
  } catch (const QueueFull& error) {
    spdlog::warn("submission refused from {}: {}", context->peer(), error.what());
    return Status(StatusCode::RESOURCE_EXHAUSTED, error.what());
  } catch (const NotAccepting& error) {
    return Status(StatusCode::UNAVAILABLE, error.what());
  } catch (const std::exception& error) {
    spdlog::error("submission failed: {}", error.what());
    return Status(StatusCode::INTERNAL, error.what());
  }
}

Status CraterService::GetJob(grpc::ServerContext* context, const crater::v1::GetJobRequest* request,
                             crater::v1::Job* response) {
  if (auto status = authorize(context); !status.ok()) return status;
  if (!load_job(request->id(), response)) return not_found(request->id());
  return Status::OK;
}

Status CraterService::ListJobs(grpc::ServerContext* context,
                               const crater::v1::ListJobsRequest* request,
                               crater::v1::ListJobsResponse* response) {
  if (auto status = authorize(context); !status.ok()) return status;
  JobFilter filter;
  filter.state = request->state();
  filter.labels.insert(request->labels().begin(), request->labels().end());
  if (request->page_size() < 0) {
    return Status(StatusCode::INVALID_ARGUMENT, "page_size: must be >= 0");
  }
  const int page_size =
      request->page_size() == 0 ? kDefaultPageSize : std::min(request->page_size(), kMaxPageSize);
  if (!request->page_token().empty()) {
    const auto& token = request->page_token();
    const auto parsed = std::from_chars(token.data(), token.data() + token.size(), filter.after_seq);
    if (parsed.ec != std::errc() || parsed.ptr != token.data() + token.size()) {
      return Status(StatusCode::INVALID_ARGUMENT,
                    "page_token: not a token returned by ListJobs");
    }
  }
  filter.limit = page_size + 1;  // one more says whether there is a next page
  auto records = store_.list(filter);
  const bool more = records.size() > static_cast<std::size_t>(page_size);
  if (more) records.resize(static_cast<std::size_t>(page_size));
  for (const auto& record : records) fill_job(record, response->add_jobs());
  if (more) response->set_next_page_token(std::to_string(records.back().seq));
  return Status::OK;
}

Status CraterService::CancelJob(grpc::ServerContext* context,
                                const crater::v1::CancelJobRequest* request,
                                crater::v1::Job* response) {
  if (auto status = authorize(context); !status.ok()) return status;
  if (scheduler_.cancel(request->id()) == CancelOutcome::not_found) {
    return not_found(request->id());
  }
  if (!load_job(request->id(), response)) return not_found(request->id());
  return Status::OK;
}

Status CraterService::WatchJob(grpc::ServerContext* context,
                               const crater::v1::WatchJobRequest* request,
                               grpc::ServerWriter<crater::v1::ProgressEvent>* writer) {
  if (auto status = authorize(context); !status.ok()) return status;
  const auto log = scheduler_.open_log(request->id());
  crater::v1::ProgressEvent event;
  if (!log || !load_job(request->id(), event.mutable_job())) return not_found(request->id());
  JobState shown = event.job().state();
  if (!writer->Write(event)) return Status(StatusCode::CANCELLED, "the watcher went away");

  std::uint64_t next = request->start_index();
  std::uint64_t seen_version = std::numeric_limits<std::uint64_t>::max();
  for (;;) {
    if (context->IsCancelled()) return Status(StatusCode::CANCELLED, "the watcher went away");
    const auto snapshot = log->read(next, seen_version, kWatchPoll);
    seen_version = snapshot.version;
    const bool terminal = is_terminal(snapshot.state);
    if (!terminal && snapshot.state != shown) {
      event.Clear();
      event.mutable_state()->set_state(snapshot.state);
      event.mutable_state()->set_message(snapshot.message);
      if (!writer->Write(event)) return Status(StatusCode::CANCELLED, "the watcher went away");
      shown = snapshot.state;
    }
    for (std::size_t i = 0; i < snapshot.rows.size(); ++i) {
      event.Clear();
      to_sample(snapshot.rows[i], next, event.mutable_sample());
      grpc::WriteOptions options;
      if (i + 1 < snapshot.rows.size()) options.set_buffer_hint();  // flush with the last
      if (!writer->Write(event, options)) {
        return Status(StatusCode::CANCELLED, "the watcher went away");
      }
      ++next;
    }
    if (terminal) {
      event.Clear();
      auto* state = event.mutable_state();
      state->set_state(snapshot.state);
      state->set_message(snapshot.message);
      state->set_end_reason(snapshot.end_reason);
      writer->Write(event);
      return Status::OK;
    }
    if (scheduler_.stopping()) {
      return Status(StatusCode::UNAVAILABLE,
                    "craterd is shutting down; watch again (start_index " + std::to_string(next) +
                        ") when it is back");
    }
    if (!snapshot.rows.empty()) std::this_thread::sleep_for(kWatchBatch);
  }
}

Status CraterService::check_result_digest(const JobRecord& record, const std::filesystem::path& path) const {
  std::string digest;
  try {
    digest = sha256_file(path);
  } catch (const std::exception& error) {
    spdlog::error("job {} result unreadable: {}", record.id, error.what());
    return Status(StatusCode::DATA_LOSS, "the result file of job " + record.id + " cannot be read");
  }
  if (digest == record.result_sha256) return Status::OK;
  spdlog::error("job {} result corrupt: SHA-256 {} on disk, {} recorded when it was written", record.id, digest,
                record.result_sha256);
  return Status(StatusCode::DATA_LOSS, "the result file of job " + record.id +
                                           " is corrupt: its SHA-256 no longer matches the one recorded when it "
                                           "was written (" + record.result_sha256 + ")");
}

Status CraterService::FetchResult(grpc::ServerContext* context,
                                  const crater::v1::FetchResultRequest* request,
                                  grpc::ServerWriter<crater::v1::ResultChunk>* writer) {
  if (auto status = authorize(context); !status.ok()) return status;
  const auto record = store_.get(request->id());
  if (!record) return not_found(request->id());
  if (!is_terminal(record->state)) {
    return Status(StatusCode::FAILED_PRECONDITION,
                  "job " + record->id + " is " + crater::v1::JobState_Name(record->state) +
                      "; its result can be fetched once it has ended");
  }
  if (record->result_size == 0) {
    return Status(StatusCode::FAILED_PRECONDITION,
                  "job " + record->id + " has no result: it ended " +
                      crater::v1::JobState_Name(record->state) + " before writing one");
  }
  const auto path = options_.results_dir / (record->id + ".h5");
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    spdlog::error("job {} result missing: {}", record->id, path.string());
    return Status(StatusCode::DATA_LOSS, "the result file of job " + record->id + " is missing");
  }
  // A file changed on disk since it was written is reported, never served:
  // the digest recorded at write time is checked before the first byte goes.
  if (const auto status = check_result_digest(*record, path); !status.ok()) return status;
  const std::uint32_t chunk =
      request->chunk_size() == 0 ? kDefaultChunk : std::min(request->chunk_size(), kMaxChunk);
  std::vector<char> buffer(chunk);
  crater::v1::ResultChunk message;
  std::uint64_t offset = 0;
  while (offset < record->result_size) {
    if (context->IsCancelled()) return Status(StatusCode::CANCELLED, "the client went away");
    file.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto count = static_cast<std::size_t>(file.gcount());
    if (count == 0) break;
    message.set_offset(offset);
    message.set_data(buffer.data(), count);
    message.set_total_size(record->result_size);
    message.set_sha256(record->result_sha256);
    if (!writer->Write(message)) return Status(StatusCode::CANCELLED, "the client went away");
    offset += count;
  }
  if (offset != record->result_size || file.peek() != std::char_traits<char>::eof()) {
    spdlog::error("job {} result changed size on disk", record->id);
    return Status(StatusCode::DATA_LOSS, "the result file of job " + record->id +
                                             " does not have its recorded size");
  }
  spdlog::info("job {} result fetched by {} ({} bytes)", record->id, context->peer(), offset);
  return Status::OK;
}

}  // namespace craterd
