#pragma once
// A channel to craterd with the caller's token and TLS settings, and the
// checked download of a result: what the remote verbs and campaigns share.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "crater/v1/service.grpc.pb.h"

namespace crater::cli {

std::string read_small_file(const std::string& path);
std::string trim(const std::string& text);

// A channel to the daemon plus the per-call metadata.
class Connection {
 public:
  explicit Connection(const RemoteOptions& options) : server_(options.server) {
    if (!options.token_file.empty()) {
      const std::string token = trim(read_small_file(options.token_file));
      if (token.empty()) throw std::runtime_error("the token file " + options.token_file + " is empty");
      authorization_ = "Bearer " + token;
    }
    std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
    if (!options.tls_ca.empty()) {
      grpc::SslCredentialsOptions ssl;
      ssl.pem_root_certs = read_small_file(options.tls_ca);
      credentials = grpc::SslCredentials(ssl);
    }
    // gRPC's default reconnect backoff grows to two minutes: a daemon back
    // from a restart would go unseen that long, and the job it re-queued
    // (one a campaign gave up on and moved) would run to the end before the
    // campaign could cancel it. A client that polls every half second can
    // afford a connect attempt per second.
    grpc::ChannelArguments arguments;
    arguments.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 250);
    arguments.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
    stub_ = v1::CraterService::NewStub(grpc::CreateCustomChannel(options.server, credentials, arguments));
  }
  v1::CraterService::Stub& stub() { return *stub_; }
  // A context with the token and, for unary calls, a deadline.
  void prepare(grpc::ClientContext& context, bool unary = true) const {
    if (!authorization_.empty()) context.AddMetadata("authorization", authorization_);
    if (unary) context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  }
  const std::string& server() const { return server_; }

 private:
  std::string server_;
  std::string authorization_;
  std::unique_ptr<v1::CraterService::Stub> stub_;
};

// FetchResult into `out`, through out.part and a rename: the file appears
// only complete, its SHA-256 and size checked against the daemon's.
struct FetchOutcome {
  grpc::Status status;     // the RPC's; ok when the stream ended normally
  std::string damage;      // set when the bytes received do not check out
  std::uint64_t bytes = 0;
  std::string sha256;
  bool ok() const { return status.ok() && damage.empty(); }
};
FetchOutcome fetch_to_file(Connection& connection, const std::string& id, const std::filesystem::path& out);

}  // namespace crater::cli
