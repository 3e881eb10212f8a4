// The job API through a real in-process gRPC server: submit with validation
// and input checks, watch to the end, artifacts, dependencies on another
// job's artifact, cancellation, and a job type without a handler.
#include <gtest/gtest.h>

#include "server/app/stack_test_fixture.h"

namespace asbuilt::app {
namespace {

using testing::StackTest;

std::vector<v1::JobEvent> WatchAll(v1::JobService::Stub& stub, const std::string& id, grpc::Status* status) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::WatchJobRequest request;
  request.set_id(id);
  auto reader = stub.WatchJob(&context, request);
  std::vector<v1::JobEvent> events;
  v1::JobEvent event;
  while (reader->Read(&event)) events.push_back(event);
  *status = reader->Finish();
  return events;
}

TEST_F(StackTest, PreprocessJobRunsToSuccessWithArtifactsAndAnOutputDataset) {
  const std::string dataset = UploadCloud("floor.ply", 60);
  v1::SubmitJobRequest request = Preprocess(dataset);
  request.mutable_params()->mutable_preprocess()->set_voxel_size(0.5);
  request.set_name("thin the floor");
  const v1::Job submitted = Submit(request);
  EXPECT_EQ(submitted.id().rfind("job_", 0), 0u);
  EXPECT_EQ(submitted.type(), v1::JOB_TYPE_PREPROCESS);
  EXPECT_EQ(submitted.spec().name(), "thin the floor");

  grpc::Status watch_status;
  const auto events = WatchAll(*jobs_, submitted.id(), &watch_status);
  ASSERT_TRUE(watch_status.ok()) << watch_status.error_message();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_GT(events.back().artifacts_size(), 0);
  for (size_t i = 1; i < events.size(); ++i) {
    EXPECT_GE(events[i].fraction() + 1e-9, events[i - 1].fraction()) << "fraction went back at event " << i;
  }

  const v1::Job done = WaitFinal(submitted.id());
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().reason();
  EXPECT_EQ(done.attempts(), 1u);
  EXPECT_DOUBLE_EQ(done.fraction(), 1.0);
  ASSERT_EQ(done.output_dataset_ids_size(), 1);
  const v1::Artifact* cloud = nullptr;
  for (const auto& a : done.artifacts()) {
    if (a.name() == "cloud.ply") cloud = &a;
    const std::string bytes = Download(done.id(), a.name());
    EXPECT_EQ(bytes.size(), a.size_bytes()) << a.name();
    EXPECT_EQ(storage::Sha256Hex(bytes), a.sha256()) << a.name();
  }
  ASSERT_NE(cloud, nullptr);
  EXPECT_EQ(cloud->media_type(), "application/x-ply");
  // Resumed artifact download.
  EXPECT_EQ(Download(done.id(), "cloud.ply", 100), Download(done.id(), "cloud.ply").substr(100));

  // The cleaned cloud is a dataset with provenance: a 20 x 10 m floor on a
  // 0.5 m grid keeps about 40 x 20 points.
  v1::GetDatasetRequest get;
  get.set_id(done.output_dataset_ids(0));
  v1::Dataset output;
  auto context = Context();
  ASSERT_TRUE(datasets_->GetDataset(context.get(), get, &output).ok());
  EXPECT_EQ(output.provenance().job_id(), done.id());
  EXPECT_EQ(output.provenance().artifact_name(), "cloud.ply");
  EXPECT_NEAR(static_cast<double>(output.metadata().point_cloud().point_count()), 800.0, 80.0);
  EXPECT_NEAR(output.metadata().point_cloud().bounds().min().x(), 500000.0, 0.5);

  v1::ListArtifactsRequest list;
  list.set_job_id(done.id());
  v1::ListArtifactsResponse listed;
  auto list_context = Context();
  ASSERT_TRUE(artifacts_->ListArtifacts(list_context.get(), list, &listed).ok());
  EXPECT_EQ(listed.artifacts_size(), done.artifacts_size());
}

TEST_F(StackTest, SubmitRefusesBadRequestsWithTheRightCode) {
  const std::string cloud = UploadCloud("floor.ply", 10);
  grpc::Status st;
  Submit(Preprocess("ds_00000000000000000000000000000000"), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message();
  EXPECT_EQ(st.error_message().rfind("inputs[0].dataset_id", 0), 0u) << st.error_message();

  v1::SubmitJobRequest absurd = Preprocess(cloud);
  absurd.mutable_params()->mutable_preprocess()->set_voxel_size(-1.0);
  Submit(absurd, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("params.preprocess.voxel_size", 0), 0u) << st.error_message();

  v1::SubmitJobRequest reconstruct;
  reconstruct.set_type(v1::JOB_TYPE_RECONSTRUCT);
  reconstruct.add_inputs()->set_dataset_id(cloud);
  Submit(reconstruct, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("IMAGE_SET"), std::string::npos) << st.error_message();

  v1::SubmitJobRequest no_type;
  no_type.add_inputs()->set_dataset_id(cloud);
  Submit(no_type, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::SubmitJobRequest unknown_job_input = Preprocess(cloud);
  unknown_job_input.clear_inputs();
  auto* ref = unknown_job_input.add_inputs()->mutable_artifact();
  ref->set_job_id("job_00000000000000000000000000000000");
  ref->set_artifact_name("cloud.ply");
  Submit(unknown_job_input, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message();

  v1::GetJobRequest get;
  get.set_id("job_00000000000000000000000000000000");
  v1::Job job;
  auto context = Context();
  EXPECT_EQ(jobs_->GetJob(context.get(), get, &job).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(StackTest, AJobOnAnotherJobsArtifactWaitsForItThenRuns) {
  const std::string cloud = UploadCloud("floor.ply", 40);
  const v1::Job first = Submit(Preprocess(cloud));
  v1::SubmitJobRequest second = Preprocess(cloud);
  second.clear_inputs();
  auto* ref = second.add_inputs()->mutable_artifact();
  ref->set_job_id(first.id());
  ref->set_artifact_name("cloud.ply");
  second.mutable_params()->mutable_preprocess()->set_voxel_size(1.0);
  const v1::Job chained = Submit(second);
  EXPECT_TRUE(chained.state() == v1::JOB_STATE_QUEUED || chained.state() == v1::JOB_STATE_RUNNING);
  const v1::Job done = WaitFinal(chained.id());
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().reason();
  EXPECT_EQ(WaitFinal(first.id()).state(), v1::JOB_STATE_SUCCEEDED);
  // Its artifact is named as the job's input's kind demands.
  v1::SubmitJobRequest wrong = second;
  wrong.mutable_inputs(0)->mutable_artifact()->set_artifact_name("report.json");
  grpc::Status st;
  Submit(wrong, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << st.error_message();
  wrong.mutable_inputs(0)->mutable_artifact()->set_artifact_name("absent.ply");
  Submit(wrong, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << st.error_message();
  EXPECT_NE(st.error_message().find("cloud.ply"), std::string::npos) << st.error_message();
}

TEST_F(StackTest, AJobThatFailsGivesItsReasonAndItsDependantsFailToo) {
  const std::string cloud = UploadCloud("floor.ply", 10);
  // A minimal IFC4 file as the design: no project, no pipes.
  const std::string ifc =
      "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('d.ifc','',(''),(''),'','','');\n"
      "FILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n";
  v1::UploadStatus design;
  ASSERT_TRUE(Upload(ifc, v1::DATASET_KIND_DESIGN_MODEL, &design, "design.ifc").ok());
  v1::SubmitJobRequest bim;
  bim.set_type(v1::JOB_TYPE_BIM_UPDATE);
  bim.add_inputs()->set_dataset_id(cloud);
  bim.mutable_params()->mutable_bim_update()->mutable_design()->set_dataset_id(design.dataset().id());
  const v1::Job job = Submit(bim);
  v1::SubmitJobRequest after = Preprocess(cloud);
  after.clear_inputs();
  auto* ref = after.add_inputs()->mutable_artifact();
  ref->set_job_id(job.id());
  ref->set_artifact_name("updated.ifc");
  grpc::Status st;
  const v1::Job dependant = Submit(after, &st);
  const v1::Job failed = WaitFinal(job.id());
  ASSERT_EQ(failed.state(), v1::JOB_STATE_FAILED);
  // The reason names the design file and what is wrong with it.
  EXPECT_NE(failed.error().reason().find("design.ifc"), std::string::npos) << failed.error().reason();
  EXPECT_EQ(failed.error().reason().find("no handler"), std::string::npos) << failed.error().reason();
  if (st.ok()) {  // submitted before the first one failed: it fails with the reason
    const v1::Job chained = WaitFinal(dependant.id());
    EXPECT_EQ(chained.state(), v1::JOB_STATE_FAILED);
    EXPECT_NE(chained.error().reason().find(job.id()), std::string::npos) << chained.error().reason();
  } else {
    EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  }
}

TEST_F(StackTest, CancelAQueuedJobAndRefuseToCancelAFinishedOne) {
  const std::string cloud = UploadCloud("floor.ply", 10);
  // A job waiting on another job's artifact stays queued until it is cancelled.
  const v1::Job first = Submit(Preprocess(cloud));
  WaitFinal(first.id());
  v1::CancelJobRequest cancel;
  cancel.set_id(first.id());
  v1::Job job;
  {
    auto context = Context();
    EXPECT_EQ(jobs_->CancelJob(context.get(), cancel, &job).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  }
  stack_->Stop();  // no workers: the next job stays queued
  const v1::Job queued = Submit(Preprocess(cloud));
  cancel.set_id(queued.id());
  {
    auto context = Context();
    ASSERT_TRUE(jobs_->CancelJob(context.get(), cancel, &job).ok());
  }
  EXPECT_EQ(job.state(), v1::JOB_STATE_CANCELLED);
  grpc::Status watch_status;
  const auto events = WatchAll(*jobs_, queued.id(), &watch_status);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].state(), v1::JOB_STATE_CANCELLED);

  v1::ListJobsRequest list;
  list.set_state(v1::JOB_STATE_CANCELLED);
  v1::ListJobsResponse listed;
  auto context = Context();
  ASSERT_TRUE(jobs_->ListJobs(context.get(), list, &listed).ok());
  ASSERT_EQ(listed.jobs_size(), 1);
  EXPECT_EQ(listed.jobs(0).id(), queued.id());
}

TEST_F(StackTest, MetricsCountJobsAndCalls) {
  const std::string cloud = UploadCloud("floor.ply", 10);
  WaitFinal(Submit(Preprocess(cloud)).id());
  const std::string text = stack_->MetricsText();
  EXPECT_NE(text.find("asbuilt_jobs{type=\"preprocess\",state=\"succeeded\"} 1"), std::string::npos) << text;
  EXPECT_NE(text.find("asbuilt_rpc_requests_total{method=\"/asbuilt.v1.JobService/SubmitJob\",code=\"OK\"} 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("asbuilt_upload_bytes_received_total"), std::string::npos);
  EXPECT_NE(text.find("asbuilt_queue_jobs{state=\"queued\"} 0"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::app
