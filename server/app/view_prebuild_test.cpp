// The server prepares the viewer's view of a point cloud when the dataset
// is registered (StackOptions::prepare_views, as asbuiltd runs): after an
// upload through the API, and for a job's output cloud, the view is in the
// derived-data cache before any view request, and the first request reads it.
#include <gtest/gtest.h>

#include "asbuilt/v1/views.grpc.pb.h"
#include "server/app/stack_test_fixture.h"
#include "server/storage/blob_store.h"

namespace asbuilt::app {
namespace {

class ViewPrebuildTest : public testing::StackTest {
 protected:
  StackOptions Options() override {
    StackOptions options = StackTest::Options();
    options.prepare_views = true;
    return options;
  }

  // Polls the derived-data cache (never the view service) for the view of
  // the dataset's file, up to 60 s.
  bool WaitForCachedView(const std::string& dataset_id) {
    auto dataset = stack_->store().GetDataset(dataset_id);
    EXPECT_TRUE(dataset.ok());
    if (!dataset.ok()) return false;
    const std::string key = "view:v2:" + dataset->files.front().sha256;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until) {
      auto entry = stack_->store().GetDerivedBlob(key);
      if (entry.ok() && entry->has_value() && stack_->blobs().Exists((*entry)->sha256)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  v1::ViewIndex Index(const std::string& dataset_id) {
    auto stub = v1::ViewService::NewStub(server_.channel);
    auto context = Context();
    v1::GetViewIndexRequest request;
    request.set_dataset_id(dataset_id);
    v1::ViewIndex index;
    const grpc::Status st = stub->GetViewIndex(context.get(), request, &index);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return index;
  }
};

TEST_F(ViewPrebuildTest, AnUploadedCloudHasItsViewCachedBeforeAnyViewRequest) {
  const std::string id = UploadCloud("floor.ply", 120);
  ASSERT_FALSE(id.empty());
  ASSERT_TRUE(WaitForCachedView(id));
  const v1::ViewIndex index = Index(id);
  EXPECT_FALSE(index.built_now());  // read from the cache: the first open is warm
  EXPECT_EQ(index.point_count(), 14400u);
  EXPECT_NEAR(index.origin().x(), 500000.0, 30.0);
}

TEST_F(ViewPrebuildTest, AJobsOutputCloudHasItsViewCachedToo) {
  const std::string input = UploadCloud("floor.ply", 80);
  ASSERT_TRUE(WaitForCachedView(input));
  const v1::Job job = WaitFinal(Submit(Preprocess(input)).id());
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.error().reason();
  storage::DatasetFilter filter;
  filter.source_job_id = job.id();
  auto outputs = stack_->store().ListDatasets(filter, {});
  ASSERT_TRUE(outputs.ok());
  ASSERT_EQ(outputs->items.size(), 1u);
  const std::string output = outputs->items.front().id;
  ASSERT_TRUE(WaitForCachedView(output));
  EXPECT_FALSE(Index(output).built_now());
}

}  // namespace
}  // namespace asbuilt::app
