#pragma once
// crater.v1.CraterService: translates RPCs into store, scheduler and core
// calls. It never touches solver internals (DESIGN §9): specs go through
// crater::resolve_spec, runs through the Scheduler.
#include <filesystem>
#include <mutex>
#include <string>

#include "crater/v1/service.grpc.pb.h"
#include "job_store.hpp"
#include "scheduler.hpp"

namespace craterd {

struct ServiceOptions {
  std::string token;              // empty: no authentication
  int threads_per_job = 1;        // > 0 replaces numerics.threads of every spec
  std::filesystem::path results_dir;
};

class CraterService final : public crater::v1::CraterService::Service {
 public:
  CraterService(JobStore& store, Scheduler& scheduler, ServiceOptions options);

  grpc::Status SubmitJob(grpc::ServerContext* context, const crater::v1::JobSpec* request,
                         crater::v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const crater::v1::GetJobRequest* request,
                      crater::v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const crater::v1::ListJobsRequest* request,
                        crater::v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const crater::v1::CancelJobRequest* request,
                         crater::v1::Job* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const crater::v1::WatchJobRequest* request,
                        grpc::ServerWriter<crater::v1::ProgressEvent>* writer) override;
  grpc::Status FetchResult(grpc::ServerContext* context,
                           const crater::v1::FetchResultRequest* request,
                           grpc::ServerWriter<crater::v1::ResultChunk>* writer) override;

 private:
  grpc::Status authorize(const grpc::ServerContext* context) const;
  // The stored record merged with what only the live log knows yet.
  void fill_job(const JobRecord& record, crater::v1::Job* job) const;
  bool load_job(const std::string& id, crater::v1::Job* job);
  // OK if the result file still has the SHA-256 recorded when it was written.
  grpc::Status check_result_digest(const JobRecord& record, const std::filesystem::path& path) const;

  JobStore& store_;
  Scheduler& scheduler_;
  ServiceOptions options_;
  std::mutex probe_mutex_;
};

}  // namespace craterd
