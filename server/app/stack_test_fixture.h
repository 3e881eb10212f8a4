// Test fixture: a real ServiceStack on a temporary data directory behind an
// in-process gRPC server, with stubs and helpers to upload and wait.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "asbuilt/v1/artifacts.grpc.pb.h"
#include "asbuilt/v1/datasets.grpc.pb.h"
#include "asbuilt/v1/health.grpc.pb.h"
#include "asbuilt/v1/jobs.grpc.pb.h"
#include "core/cloud/point_cloud.h"
#include "core/io/cloud_io.h"
#include "server/app/service_stack.h"
#include "server/storage/metadata_store.h"
#include "server/storage/sha256.h"
#include "tests/support/test_support.h"

namespace asbuilt::app::testing {

// A noisy 20 m x 10 m floor at a georeferenced position, n x n points.
inline std::string WriteFloorPly(const std::filesystem::path& path, int n = 60, double x0 = 500000.0,
                                 double y0 = 4000000.0, double z0 = 100.2) {
  PointCloud cloud;
  cloud.SetOrigin(Eigen::Vector3d(x0, y0, z0));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double noise = 0.001 * std::sin(i * 12.9898 + j * 78.233);
      cloud.AddGlobal(Eigen::Vector3d(x0 + 20.0 * i / n, y0 + 10.0 * j / n, z0 + noise));
    }
  }
  EXPECT_TRUE(io::WritePointCloud(path.string(), cloud).ok());
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class StackTest : public ::testing::Test {
 protected:
  void SetUp() override { StartStack(); }
  void TearDown() override { StopStack(); }

  virtual StackOptions Options() {
    StackOptions options;
    options.poll_interval = std::chrono::milliseconds(50);
    return options;
  }

  void StartStack() {
    auto stack = ServiceStack::Open(tmp_.path() / "data", Options());
    ASSERT_TRUE(stack.ok()) << stack.error().ToString();
    stack_ = std::move(*stack);
    ASSERT_TRUE(stack_->Start().ok());
    auto server = StartInProcessServer(*stack_);
    ASSERT_TRUE(server.ok()) << server.error().ToString();
    server_ = std::move(*server);
    datasets_ = v1::DatasetService::NewStub(server_.channel);
    jobs_ = v1::JobService::NewStub(server_.channel);
    artifacts_ = v1::ArtifactService::NewStub(server_.channel);
    health_ = v1::HealthService::NewStub(server_.channel);
  }

  void StopStack() {
    if (server_.server) {
      stack_->SetServing(false);
      server_.server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(5));
      server_.server->Wait();
    }
    server_ = {};
    if (stack_) stack_->Stop();
    stack_.reset();
  }

  void Restart() {
    StopStack();
    StartStack();
  }

  std::unique_ptr<grpc::ClientContext> Context(const std::string& token = "") {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
    return context;
  }

  // Uploads `bytes` over the client stream in `chunk` pieces.
  grpc::Status Upload(const std::string& bytes, v1::DatasetKind kind, v1::UploadStatus* status,
                      const std::string& name = "scan.ply", const std::string& token = "", size_t chunk = 64 << 10,
                      bool declare_sha = true) {
    auto context = Context(token);
    auto writer = datasets_->UploadDataset(context.get(), status);
    v1::UploadDatasetRequest header;
    header.mutable_header()->set_name(name);
    header.mutable_header()->set_kind(kind);
    header.mutable_header()->set_total_size(bytes.size());
    if (declare_sha) header.mutable_header()->set_sha256(storage::Sha256Hex(bytes));
    if (writer->Write(header)) {
      for (size_t at = 0; at < bytes.size(); at += chunk) {
        v1::UploadDatasetRequest piece;
        piece.mutable_chunk()->set_offset(at);
        piece.mutable_chunk()->set_data(bytes.substr(at, chunk));
        if (!writer->Write(piece)) break;
      }
    }
    writer->WritesDone();
    return writer->Finish();
  }

  std::string UploadCloud(const std::string& name = "floor.ply", int n = 60) {
    const std::string bytes = WriteFloorPly(tmp_.path() / name, n);
    v1::UploadStatus status;
    const grpc::Status st = Upload(bytes, v1::DATASET_KIND_POINT_CLOUD, &status, name);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_TRUE(status.complete());
    return status.dataset().id();
  }

  v1::Job Submit(const v1::SubmitJobRequest& request, grpc::Status* status = nullptr) {
    v1::Job job;
    auto context = Context();
    const grpc::Status st = jobs_->SubmitJob(context.get(), request, &job);
    if (status != nullptr) *status = st;
    else EXPECT_TRUE(st.ok()) << st.error_message();
    return job;
  }

  static v1::SubmitJobRequest Preprocess(const std::string& dataset_id) {
    v1::SubmitJobRequest request;
    request.set_type(v1::JOB_TYPE_PREPROCESS);
    request.add_inputs()->set_dataset_id(dataset_id);
    request.mutable_params()->mutable_preprocess()->set_remove_duplicates(true);  // a job needs one step
    return request;
  }

  // Polls GetJob until the job is final (or 60 s pass).
  v1::Job WaitFinal(const std::string& job_id) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    v1::Job job;
    while (std::chrono::steady_clock::now() < until) {
      auto context = Context();
      v1::GetJobRequest request;
      request.set_id(job_id);
      EXPECT_TRUE(jobs_->GetJob(context.get(), request, &job).ok());
      if (job.state() >= v1::JOB_STATE_SUCCEEDED) return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "job " << job_id << " did not finish";
    return job;
  }

  std::string Download(const std::string& job_id, const std::string& name, uint64_t offset = 0) {
    auto context = Context();
    v1::DownloadArtifactRequest request;
    request.set_job_id(job_id);
    request.set_name(name);
    request.set_offset(offset);
    auto reader = artifacts_->DownloadArtifact(context.get(), request);
    std::string out;
    v1::DataChunk chunk;
    while (reader->Read(&chunk)) out += chunk.data();
    EXPECT_TRUE(reader->Finish().ok());
    return out;
  }

  ::asbuilt::testing::TempDir tmp_;
  std::unique_ptr<ServiceStack> stack_;
  InProcessServer server_;
  std::unique_ptr<v1::DatasetService::Stub> datasets_;
  std::unique_ptr<v1::JobService::Stub> jobs_;
  std::unique_ptr<v1::ArtifactService::Stub> artifacts_;
  std::unique_ptr<v1::HealthService::Stub> health_;
};

}  // namespace asbuilt::app::testing
