#include "server/handlers/job_inputs.h"

#include <gtest/gtest.h>

#include "server/handlers/handler_test_fixture.h"

namespace asbuilt::handlers {
namespace {

using testing::HandlerTest;

class JobInputsTest : public HandlerTest {
 protected:
  // A finished job with one artifact.
  std::string JobWithArtifact(const std::string& name, const std::string& media_type, const std::string& bytes) {
    const std::string id = QueueJob(v1::SubmitJobRequest{}, "", "other");
    auto claimed = store_->ClaimNextJob("w");
    EXPECT_TRUE(claimed.ok() && claimed->has_value());
    jobs::JobContext context(*store_, *blobs_, **claimed, 1, std::chrono::milliseconds(0), {});
    EXPECT_TRUE(context.WriteArtifact(name, media_type, bytes).ok());
    EXPECT_TRUE(store_->TransitionJob(id, storage::JobState::kSucceeded).ok());
    return id;
  }
  static v1::JobInput DatasetInput(const std::string& id) {
    v1::JobInput input;
    input.set_dataset_id(id);
    return input;
  }
  static v1::JobInput ArtifactInput(const std::string& job, const std::string& name) {
    v1::JobInput input;
    input.mutable_artifact()->set_job_id(job);
    input.mutable_artifact()->set_artifact_name(name);
    return input;
  }
};

TEST_F(JobInputsTest, ParsesTheRequestTheJobWasSubmittedWith) {
  v1::SubmitJobRequest request;
  request.set_type(v1::JOB_TYPE_PREPROCESS);
  request.mutable_params()->mutable_preprocess()->set_voxel_size(0.25);
  request.add_inputs()->set_dataset_id("ds_0");
  storage::JobRecord job;
  job.params = request.SerializeAsString();
  auto parsed = ParseJobRequest(job);
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(parsed->params().preprocess().voxel_size(), 0.25);
  EXPECT_EQ(parsed->inputs(0).dataset_id(), "ds_0");

  job.id = "job_1";
  job.params = std::string("\x0a\xff\xff\xff\x0f", 5);  // a length beyond the bytes
  auto broken = ParseJobRequest(job);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(broken.error().message.find("job_1"), std::string::npos);
}

TEST_F(JobInputsTest, ADatasetResolvesToItsBlobWithNameKindAndFormat) {
  const std::string id = AddCloudDataset(testing::RackUpload(), "rack", "rack.ply");
  auto input = ResolveJobInput(*store_, *blobs_, DatasetInput(id), "inputs[0]");
  ASSERT_TRUE(input.ok()) << input.error().ToString();
  EXPECT_EQ(input->source, ResolvedInput::Source::kDataset);
  EXPECT_EQ(input->kind, storage::DatasetKind::kPointCloud);
  EXPECT_EQ(input->display_name, "rack");
  EXPECT_EQ(input->file_name, "rack.ply");
  EXPECT_EQ(input->format, "ply");
  EXPECT_EQ(input->media_type, "application/x-ply");
  EXPECT_EQ(input->dataset_id, id);
  EXPECT_EQ(asbuilt::testing::ReadFile(input->path.string()), asbuilt::testing::ReadFile(tmp_.File("rack.ply")));
  EXPECT_EQ(input->size, std::filesystem::file_size(input->path));
  EXPECT_EQ(DescribeInput(*input), "dataset " + id + " (rack)");
}

TEST_F(JobInputsTest, AnArtifactResolvesWithItsKindFromTheMediaTypeOrTheDatasetMadeFromIt) {
  const std::string job = JobWithArtifact("dense.ply", "application/x-ply", "ply\n...");
  auto input = ResolveJobInput(*store_, *blobs_, ArtifactInput(job, "dense.ply"), "inputs[0]");
  ASSERT_TRUE(input.ok()) << input.error().ToString();
  EXPECT_EQ(input->source, ResolvedInput::Source::kArtifact);
  EXPECT_EQ(input->kind, storage::DatasetKind::kPointCloud);
  EXPECT_EQ(asbuilt::testing::ReadFile(input->path.string()), "ply\n...");
  EXPECT_EQ(input->job_id, job);
  EXPECT_EQ(input->artifact_name, "dense.ply");
  EXPECT_EQ(DescribeInput(*input), "artifact dense.ply of job " + job);

  const std::string json_job = JobWithArtifact("report.json", "application/json", "{}");
  auto report = ResolveJobInput(*store_, *blobs_, ArtifactInput(json_job, "report.json"), "inputs[0]");
  ASSERT_TRUE(report.ok());
  EXPECT_FALSE(report->kind.has_value());

  // A text cloud has a generic media type; the dataset its job registered says what it is.
  const std::string xyz_job = JobWithArtifact("cloud.xyz", "text/plain", "0 0 0\n");
  auto artifact = store_->ListArtifacts(xyz_job).value().at(0);
  storage::DatasetRecord registered;
  registered.id = storage::NewId(storage::IdKind::kDataset);
  registered.name = "registered";
  registered.kind = storage::DatasetKind::kPointCloud;
  registered.files.push_back({"cloud.xyz", artifact.sha256, artifact.size, artifact.media_type});
  registered.metadata = [] {
    v1::DatasetMetadata m;
    m.set_format("xyz");
    return m.SerializeAsString();
  }();
  registered.source_job_id = xyz_job;
  registered.source_artifact = "cloud.xyz";
  ASSERT_TRUE(store_->InsertDataset(registered).ok());
  auto text = ResolveJobInput(*store_, *blobs_, ArtifactInput(xyz_job, "cloud.xyz"), "inputs[0]");
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text->kind, storage::DatasetKind::kPointCloud);
  EXPECT_EQ(text->format, "xyz");
  EXPECT_EQ(text->dataset_id, registered.id);
}

TEST_F(JobInputsTest, MissingThingsAreNamed) {
  const std::string ds = storage::NewId(storage::IdKind::kDataset);
  auto no_dataset = ResolveJobInput(*store_, *blobs_, DatasetInput(ds), "inputs[0]");
  ASSERT_FALSE(no_dataset.ok());
  EXPECT_EQ(no_dataset.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(no_dataset.error().message.rfind("inputs[0].dataset_id: ", 0), 0u) << no_dataset.error().message;
  EXPECT_NE(no_dataset.error().message.find(ds), std::string::npos);

  const std::string job = JobWithArtifact("cloud.ply", "application/x-ply", "ply\n");
  auto no_artifact = ResolveJobInput(*store_, *blobs_, ArtifactInput(job, "dense.ply"), "inputs[0]");
  ASSERT_FALSE(no_artifact.ok());
  EXPECT_EQ(no_artifact.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(no_artifact.error().message, "inputs[0]: job " + job + " (succeeded) has no artifact dense.ply");

  auto no_job = ResolveJobInput(*store_, *blobs_, ArtifactInput(storage::NewId(storage::IdKind::kJob), "x.ply"),
                                "inputs[1]");
  ASSERT_FALSE(no_job.ok());
  EXPECT_EQ(no_job.error().code, ErrorCode::kNotFound);

  auto neither = ResolveJobInput(*store_, *blobs_, v1::JobInput{}, "inputs[2]");
  ASSERT_FALSE(neither.ok());
  EXPECT_EQ(neither.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(neither.error().message.find("inputs[2]"), std::string::npos);
}

TEST_F(JobInputsTest, ABlobLostFromTheStoreIsAFailedPrecondition) {
  const std::string id = AddDataset(storage::DatasetKind::kPointCloud, "0 0 0\n", "lost", "lost.xyz", "text/plain");
  const std::string sha = store_->GetDataset(id)->files[0].sha256;
  ASSERT_TRUE(blobs_->Remove(sha).ok());
  auto input = ResolveJobInput(*store_, *blobs_, DatasetInput(id), "inputs[0]");
  ASSERT_FALSE(input.ok());
  EXPECT_EQ(input.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(input.error().message.find("not in the blob store"), std::string::npos) << input.error().message;
}

TEST_F(JobInputsTest, ResolvesEveryInputInOrderAndStopsAtTheFirstBadOne) {
  const std::string a = AddDataset(storage::DatasetKind::kPointCloud, "1 2 3\n", "a", "a.xyz", "text/plain");
  const std::string b = AddDataset(storage::DatasetKind::kPipeCatalog, "standard,nps,od\n", "b", "b.csv", "text/csv");
  v1::SubmitJobRequest request;
  request.add_inputs()->set_dataset_id(a);
  request.add_inputs()->set_dataset_id(b);
  auto both = ResolveJobInputs(*store_, *blobs_, request);
  ASSERT_TRUE(both.ok());
  ASSERT_EQ(both->size(), 2u);
  EXPECT_EQ((*both)[0].dataset_id, a);
  EXPECT_EQ((*both)[1].kind, storage::DatasetKind::kPipeCatalog);
  request.add_inputs()->set_dataset_id(storage::NewId(storage::IdKind::kDataset));
  auto bad = ResolveJobInputs(*store_, *blobs_, request);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("inputs[2]", 0), 0u);
}

}  // namespace
}  // namespace asbuilt::handlers
