// A real asbuiltd child process on ephemeral loopback ports (gRPC and HTTP)
// with stubs to it, for end-to-end tests: started, killed with SIGKILL or
// stopped with SIGTERM, and started again on the same data directory.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "asbuilt/v1/artifacts.grpc.pb.h"
#include "asbuilt/v1/datasets.grpc.pb.h"
#include "asbuilt/v1/health.grpc.pb.h"
#include "asbuilt/v1/jobs.grpc.pb.h"
#include "server/storage/sha256.h"
#include "tests/server/daemon_process.h"
#include "tests/server/room_cloud.h"

namespace asbuilt::testing {

inline constexpr auto kServerStartTimeout = std::chrono::seconds(30);

class RunningServer {
 public:
  RunningServer(std::string data_dir, std::string log_path, std::vector<std::string> extra_args = {})
      : data_dir_(std::move(data_dir)), log_path_(std::move(log_path)), extra_args_(std::move(extra_args)) {}
  ~RunningServer() { Kill(); }

  // Starts (or restarts) the server; false with a test failure if it does not come up.
  bool Start() {
    std::vector<std::string> args = {"--listen", listen_host_ + ":0", "--http-listen", "127.0.0.1:0", "--data-dir",
                                     data_dir_, "--log-level", "debug"};
    args.insert(args.end(), extra_args_.begin(), extra_args_.end());
    process_ = std::make_unique<DaemonProcess>(ASBUILTD_PATH, args, log_path_ + "." + std::to_string(starts_++));
    if (!process_->started()) {
      ADD_FAILURE() << process_->start_error();
      return false;
    }
    grpc_port_ = ReadPort(R"(listening on \S+:(\d+))");
    http_port_ = ReadPort(R"(http listening on 127\.0\.0\.1:(\d+))");
    if (grpc_port_ == 0 || http_port_ == 0) return false;
    grpc::ChannelArguments args_for_channel;
    args_for_channel.SetMaxReceiveMessageSize(8 << 20);
    channel_ = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(grpc_port_),
                                         credentials_ ? credentials_ : grpc::InsecureChannelCredentials(),
                                         args_for_channel);
    datasets = v1::DatasetService::NewStub(channel_);
    jobs = v1::JobService::NewStub(channel_);
    artifacts = v1::ArtifactService::NewStub(channel_);
    health = v1::HealthService::NewStub(channel_);
    return true;
  }

  // SIGKILL: no clean-up of any kind, as a crash or the OOM killer.
  void Kill() {
    if (!process_) return;
    process_->Signal(SIGKILL);
    process_->Wait(std::chrono::seconds(30));
    process_.reset();
  }

  // SIGTERM; the exit code.
  std::optional<int> Stop() {
    if (!process_) return std::nullopt;
    process_->Signal(SIGTERM);
    auto code = process_->Wait(std::chrono::seconds(60));
    process_.reset();
    return code;
  }

  // Before Start(): the gRPC address's host ("0.0.0.0" = beyond loopback) and
  // the credentials the stubs use (TLS).
  void set_listen_host(std::string host) { listen_host_ = std::move(host); }
  void set_credentials(std::shared_ptr<grpc::ChannelCredentials> credentials) { credentials_ = std::move(credentials); }

  std::string Stderr() const { return process_ ? process_->Stderr() : ""; }
  int pid() const { return process_ ? static_cast<int>(process_->pid()) : -1; }
  int grpc_port() const { return grpc_port_; }
  int http_port() const { return http_port_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  std::unique_ptr<v1::DatasetService::Stub> datasets;
  std::unique_ptr<v1::JobService::Stub> jobs;
  std::unique_ptr<v1::ArtifactService::Stub> artifacts;
  std::unique_ptr<v1::HealthService::Stub> health;

 private:
  int ReadPort(const char* pattern) {
    const std::optional<std::string> line = process_->ReadLine(kServerStartTimeout);
    std::smatch match;
    const std::string text = line.value_or("");
    if (!std::regex_match(text, match, std::regex(pattern))) {
      ADD_FAILURE() << "expected '" << pattern << "', got '" << text << "'; stderr:\n" << process_->Stderr();
      return 0;
    }
    return std::stoi(match[1].str());
  }

  std::string data_dir_;
  std::string log_path_;
  std::vector<std::string> extra_args_;
  int starts_ = 0;
  std::string listen_host_ = "127.0.0.1";
  std::shared_ptr<grpc::ChannelCredentials> credentials_;
  std::unique_ptr<DaemonProcess> process_;
  int grpc_port_ = 0;
  int http_port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
};

inline std::unique_ptr<grpc::ClientContext> CallContext(std::chrono::seconds deadline = std::chrono::seconds(60)) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + deadline);
  return context;
}

// Uploads a dataset (a point cloud unless `kind` says) over the client stream in 1 MiB chunks with its
// SHA-256 declared; the status (with the dataset when complete) in `status`,
// the upload id the server sent first in `upload_id` when given.
inline grpc::Status StreamUpload(v1::DatasetService::Stub& datasets, const std::string& bytes, const std::string& name,
                                 v1::UploadStatus* status, std::string* upload_id = nullptr,
                                 v1::DatasetKind kind = v1::DATASET_KIND_POINT_CLOUD) {
  auto context = CallContext();
  auto writer = datasets.UploadDataset(context.get(), status);
  v1::UploadDatasetRequest header;
  header.mutable_header()->set_name(name);
  header.mutable_header()->set_kind(kind);
  header.mutable_header()->set_total_size(bytes.size());
  header.mutable_header()->set_sha256(storage::Sha256Hex(bytes));
  if (writer->Write(header)) {
    for (size_t at = 0; at < bytes.size(); at += 1 << 20) {
      v1::UploadDatasetRequest chunk;
      chunk.mutable_chunk()->set_offset(at);
      chunk.mutable_chunk()->set_data(bytes.substr(at, 1 << 20));
      if (!writer->Write(chunk)) break;
    }
  }
  writer->WritesDone();
  grpc::Status st = writer->Finish();
  if (upload_id != nullptr) {
    const auto& initial = context->GetServerInitialMetadata();
    const auto it = initial.find("asbuilt-upload-id");
    if (it != initial.end()) upload_id->assign(it->second.data(), it->second.size());
  }
  return st;
}

// Polls GetJob until the job is final (or about a minute passes).
inline v1::Job WaitFinal(v1::JobService::Stub& jobs, const std::string& id) {
  v1::Job job;
  for (int i = 0; i < 3000; ++i) {
    v1::GetJobRequest request;
    request.set_id(id);
    auto context = CallContext();
    EXPECT_TRUE(jobs.GetJob(context.get(), request, &job).ok());
    if (job.state() >= v1::JOB_STATE_SUCCEEDED) return job;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "job " << id << " did not finish";
  return job;
}

// Submits a job over gRPC and waits for it; the final job (a failed
// submission or a job that did not succeed is a test failure).
inline v1::Job SubmitAndWait(v1::JobService::Stub& jobs, const v1::SubmitJobRequest& submit) {
  v1::Job job;
  auto context = CallContext();
  const grpc::Status st = jobs.SubmitJob(context.get(), submit, &job);
  EXPECT_TRUE(st.ok()) << st.error_message();
  if (!st.ok()) return job;
  const v1::Job done = WaitFinal(jobs, job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().reason();
  return done;
}

// A job's artifact over the download stream ("" when it fails: a test failure).
inline std::string DownloadArtifactBytes(v1::ArtifactService::Stub& artifacts, const std::string& job,
                                         const std::string& name) {
  auto context = CallContext();
  v1::DownloadArtifactRequest request;
  request.set_job_id(job);
  request.set_name(name);
  auto reader = artifacts.DownloadArtifact(context.get(), request);
  std::string bytes;
  v1::DataChunk chunk;
  while (reader->Read(&chunk)) bytes += chunk.data();
  const grpc::Status st = reader->Finish();
  EXPECT_TRUE(st.ok()) << name << ": " << st.error_message();
  return st.ok() ? bytes : std::string();
}

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A georeferenced box room (see room_cloud.h) of about n points as binary PLY; its bytes.
inline std::string WriteRoomPly(const std::string& path, size_t n) {
  EXPECT_TRUE(WriteRoomCloud(path, n)) << path;
  return ReadWholeFile(path);
}

}  // namespace asbuilt::testing
