// One channel to the server with the stubs of every service, and the
// per-call settings every request needs (the bearer token, a deadline).
// Over a network address (asbuiltd) or an in-process channel (asbuilt run):
// the commands above it cannot tell the difference.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "asbuilt/v1/artifacts.grpc.pb.h"
#include "asbuilt/v1/datasets.grpc.pb.h"
#include "asbuilt/v1/health.grpc.pb.h"
#include "asbuilt/v1/jobs.grpc.pb.h"

namespace asbuilt::cli {

struct GlobalOptions;

class ClientConnection {
 public:
  // `label` names the server in messages and resume records.
  ClientConnection(std::shared_ptr<grpc::Channel> channel, std::string label, std::string token,
                   std::chrono::milliseconds unary_timeout);

  // A channel to --server (TLS with --tls/--ca-cert). INVALID_ARGUMENT for
  // an empty address, NOT_FOUND for a missing CA file.
  static grpc::Status Open(const GlobalOptions& options, std::unique_ptr<ClientConnection>* connection);

  // Token and deadline for a unary call.
  void PrepareUnary(grpc::ClientContext* context) const;
  // Token only: streams (uploads, downloads, watches) may run for hours.
  void PrepareStream(grpc::ClientContext* context) const;

  v1::DatasetService::Stub& datasets() { return *datasets_; }
  v1::JobService::Stub& jobs() { return *jobs_; }
  v1::ArtifactService::Stub& artifacts() { return *artifacts_; }
  v1::HealthService::Stub& health() { return *health_; }
  const std::string& label() const { return label_; }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::string label_;
  std::string token_;
  std::chrono::milliseconds unary_timeout_;
  std::unique_ptr<v1::DatasetService::Stub> datasets_;
  std::unique_ptr<v1::JobService::Stub> jobs_;
  std::unique_ptr<v1::ArtifactService::Stub> artifacts_;
  std::unique_ptr<v1::HealthService::Stub> health_;
};

// Channel arguments of every client channel: messages up to 16 MiB (a 4 MiB
// chunk plus framing fits; gRPC's default of 4 MiB would not).
grpc::ChannelArguments ClientChannelArguments();

}  // namespace asbuilt::cli
