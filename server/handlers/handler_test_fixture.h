// What the handler tests share: a real data directory, blob store and SQLite
// metadata store in a TempDir, datasets made from clouds, jobs queued and
// claimed as the scheduler does, and a synthetic pipe-rack scan.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "core/cloud/point_cloud.h"
#include "core/io/cloud_io.h"
#include "core/synth/object_type.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/tls_scanner.h"
#include "server/inspect/dataset_inspector.h"
#include "server/jobs/job_handler.h"
#include "server/storage/data_directory.h"
#include "server/storage/safe_names.h"
#include "server/storage/sqlite_metadata_store.h"
#include "tests/support/test_support.h"

namespace asbuilt::handlers::testing {

using asbuilt::testing::TempDir;

inline const Eigen::Vector3d kGeoOrigin(500000.0, 4000000.0, 100.0);
inline constexpr int32_t kInjectedOutlierLabel = 99;
inline constexpr size_t kInjectedOutliers = 300;

// A 4 m pipe rack at a georeferenced origin scanned from its two default
// stations (labels, object ids and true normals set), plus 300 points
// scattered 15-40 m away (label 99): far outliers. Built once.
inline const PointCloud& RackScan() {
  static const PointCloud scan = [] {
    synth::PipeRackOptions rack;
    rack.origin = kGeoOrigin;
    rack.length_m = 4.0;
    rack.bay_m = 2.0;
    rack.pipes = 2;
    rack.clutter = 0;
    auto scene = synth::BuildPipeRack(rack, 17);
    EXPECT_TRUE(scene.ok()) << scene.error().ToString();
    synth::TlsOptions tls;
    tls.stations = scene->default_stations();
    tls.horizontal_step_deg = tls.vertical_step_deg = 0.8;
    tls.normals = true;
    tls.threads = 2;
    auto result = synth::ScanTls(*scene, tls, 5);
    EXPECT_TRUE(result.ok()) << result.error().ToString();
    PointCloud cloud = std::move(result->cloud);
    const size_t n = cloud.size();
    cloud.Resize(n + kInjectedOutliers);
    uint64_t state = 12345;
    auto uniform = [&state] {  // a fixed LCG: portable and enough for scatter
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    for (size_t i = n; i < cloud.size(); ++i) {
      const double r = 15.0 + 25.0 * uniform(), a = 6.283185307179586 * uniform();
      const Eigen::Vector3d global = kGeoOrigin + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 20.0 * uniform());
      cloud.positions()[i] = cloud.LocalFromGlobal(global);
      cloud.normals()[i] = Eigen::Vector3f::UnitZ();
      cloud.labels()[i] = kInjectedOutlierLabel;
      cloud.object_ids()[i] = -1;
    }
    return cloud;
  }();
  return scan;
}

// The scan as uploaded: without its true normals.
inline PointCloud RackUpload() {
  PointCloud cloud = RackScan();
  cloud.normals().clear();
  return cloud;
}

class HandlerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto dir = storage::DataDirectory::Open(tmp_.path() / "data", {.min_free_bytes = 0});
    ASSERT_TRUE(dir.ok()) << dir.error().ToString();
    dir_ = std::move(dir.value());
    blobs_ = std::make_unique<storage::BlobStore>(*dir_);
    storage::SqliteMetadataStoreOptions options;
    options.blob_exists = [this](std::string_view sha) { return blobs_->Exists(sha); };
    auto store = storage::SqliteMetadataStore::Open(dir_->database_path(), options);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    store_ = std::move(store.value());
  }

  // A dataset holding `bytes` as its one file, with the given metadata.
  std::string AddDataset(storage::DatasetKind kind, const std::string& bytes, const std::string& name,
                         const std::string& file_name, const std::string& media_type,
                         const std::string& metadata = "", const std::string& owner = "") {
    auto blob = blobs_->PutBytes(bytes);
    EXPECT_TRUE(blob.ok()) << blob.error().ToString();
    storage::DatasetRecord record;
    record.id = storage::NewId(storage::IdKind::kDataset);
    record.name = name;
    record.kind = kind;
    record.owner = owner;
    record.files.push_back({file_name, blob->sha256, blob->size, media_type});
    record.metadata = metadata;
    auto inserted = store_->InsertDataset(record);
    EXPECT_TRUE(inserted.ok()) << inserted.error().ToString();
    return record.id;
  }

  // A point-cloud dataset as an upload makes it: the file's bytes and the
  // inspector's metadata.
  std::string AddCloudDataset(const PointCloud& cloud, const std::string& name, const std::string& file_name,
                              const std::string& owner = "") {
    const std::string path = tmp_.File(file_name);
    const Status written = io::WritePointCloud(path, cloud);
    EXPECT_TRUE(written.ok()) << written.error().ToString();
    auto metadata = inspect::InspectDataset(storage::DatasetKind::kPointCloud, path);
    EXPECT_TRUE(metadata.ok()) << metadata.error().ToString();
    return AddDataset(storage::DatasetKind::kPointCloud, asbuilt::testing::ReadFile(path), name, file_name,
                      inspect::MediaTypeForFormat(metadata->format()), metadata->SerializeAsString(), owner);
  }

  static v1::SubmitJobRequest PreprocessRequest(const std::string& dataset_id, const v1::PreprocessParams& params) {
    v1::SubmitJobRequest request;
    request.set_type(v1::JOB_TYPE_PREPROCESS);
    *request.mutable_params()->mutable_preprocess() = params;
    request.add_inputs()->set_dataset_id(dataset_id);
    return request;
  }

  // Inserts the job as the JobService would (dataset inputs and artifact
  // dependencies recorded beside the serialized request).
  std::string QueueJob(const v1::SubmitJobRequest& request, const std::string& owner = "",
                       const std::string& type = "preprocess") {
    storage::JobRecord job;
    job.id = storage::NewId(storage::IdKind::kJob);
    job.type = type;
    job.params = request.SerializeAsString();
    job.owner = owner;
    for (const auto& input : request.inputs()) {
      if (input.has_artifact()) job.depends_on.push_back(input.artifact().job_id());
    }
    auto inserted = store_->InsertJob(job);
    EXPECT_TRUE(inserted.ok()) << inserted.error().ToString();
    return job.id;
  }

  // Claims the (only) queued job, runs `handler` on it through a real
  // JobContext and records the outcome as the scheduler would.
  Status RunJob(jobs::JobHandler& handler, const std::string& id, std::function<bool()> stopping = {},
                bool* cancel_seen = nullptr) {
    auto claimed = store_->ClaimNextJob("test-worker");
    EXPECT_TRUE(claimed.ok() && claimed->has_value());
    if (!claimed.ok() || !claimed->has_value()) return MakeError(ErrorCode::kInternal, "no job claimed");
    EXPECT_EQ((*claimed)->id, id);
    jobs::JobContext context(*store_, *blobs_, **claimed, 2, std::chrono::milliseconds(0), std::move(stopping));
    const Status outcome = handler.Run(context);
    if (cancel_seen) *cancel_seen = context.cancel_requested();
    if (outcome.ok()) {
      EXPECT_TRUE(store_->TransitionJob(id, storage::JobState::kSucceeded).ok());
    } else if (outcome.error().code == ErrorCode::kCancelled) {
      EXPECT_TRUE(store_->TransitionJob(id, storage::JobState::kCancelled).ok());
    } else {
      EXPECT_TRUE(store_->TransitionJob(id, storage::JobState::kFailed, outcome.error()).ok());
    }
    return outcome;
  }

  std::string BlobBytes(const std::string& sha256) {
    auto path = blobs_->Path(sha256);
    EXPECT_TRUE(path.ok());
    return path.ok() ? asbuilt::testing::ReadFile(path->string()) : "";
  }

  std::optional<storage::ArtifactRecord> Artifact(const std::string& job_id, const std::string& name) {
    auto artifacts = store_->ListArtifacts(job_id);
    EXPECT_TRUE(artifacts.ok());
    for (const auto& a : *artifacts) {
      if (a.name == name) return a;
    }
    return std::nullopt;
  }

  std::vector<storage::DatasetRecord> DatasetsFrom(const std::string& job_id) {
    storage::DatasetFilter filter;
    filter.source_job_id = job_id;
    auto listed = store_->ListDatasets(filter, {});
    EXPECT_TRUE(listed.ok());
    return listed.ok() ? listed->items : std::vector<storage::DatasetRecord>{};
  }

  bool HasMessage(const std::string& id, const std::string& part) {
    auto messages = store_->ListJobMessages(id, 0, 1000);
    EXPECT_TRUE(messages.ok());
    for (const auto& m : *messages) {
      if (m.text.find(part) != std::string::npos) return true;
    }
    return false;
  }

  TempDir tmp_;
  std::unique_ptr<storage::DataDirectory> dir_;
  std::unique_ptr<storage::BlobStore> blobs_;
  std::unique_ptr<storage::SqliteMetadataStore> store_;
};

}  // namespace asbuilt::handlers::testing
