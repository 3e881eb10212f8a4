// The segment job: DBSCAN clusters and region-growing planes with their
// statistics, with and without the dual seeds, and its clear errors.
#include "server/handlers/segment_handler.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/measurement/measurement_test_scenes.h"
#include "server/handlers/handler_test_fixture.h"

namespace asbuilt::handlers {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

const Vector3d kOrigin(500000.0, 4000000.0, 20.0);

// Two 1 x 1 x 0.5 m boxes 2 m apart, 2 cm spacing, 2 mm noise.
PointCloud TwoBoxes(size_t* first_box_points) {
  PointCloud a = measurement_testing::SampleBox({1.0, 1.0, 0.5}, {true, true, true, true, true, true}, 0.02, 0.002, 1, kOrigin);
  const PointCloud b = measurement_testing::SampleBox({1.0, 1.0, 0.5}, {true, true, true, true, true, true}, 0.02, 0.002, 2, kOrigin);
  *first_box_points = a.size();
  for (const auto& p : b.positions()) a.positions().push_back(p + Eigen::Vector3f(3.0f, 0.0f, 0.0f));
  return a;
}

class SegmentHandlerTest : public testing::HandlerTest {
 protected:
  json RunToReport(const v1::SubmitJobRequest& request, std::string* job) {
    *job = QueueJob(request, "", "segment");
    SegmentHandler handler;
    const Status st = RunJob(handler, *job);
    EXPECT_TRUE(st.ok()) << st.error().ToString();
    auto artifact = Artifact(*job, "segments.json");
    EXPECT_TRUE(artifact.has_value());
    EXPECT_TRUE(Artifact(*job, "labelled.ply").has_value());
    return artifact ? json::parse(BlobBytes(artifact->sha256)) : json();
  }
  v1::SubmitJobRequest Request(const std::string& dataset, v1::SegmentMethod method) {
    v1::SubmitJobRequest request;
    request.set_type(v1::JOB_TYPE_SEGMENT);
    request.add_inputs()->set_dataset_id(dataset);
    request.mutable_params()->mutable_segment()->set_method(method);
    return request;
  }
};

TEST_F(SegmentHandlerTest, DbscanFindsTheTwoBoxesWithTheirSizesAndBounds) {
  size_t first = 0;
  const std::string dataset = AddCloudDataset(TwoBoxes(&first), "boxes", "boxes.ply");
  std::string job;
  const json report = RunToReport(Request(dataset, v1::SEGMENT_METHOD_DBSCAN), &job);
  EXPECT_EQ(report.at("method"), "dbscan");
  ASSERT_EQ(report.at("segments").size(), 2u);
  EXPECT_EQ(report.at("segments")[0].at("points").get<size_t>() + report.at("segments")[1].at("points").get<size_t>(),
            report.at("points").get<size_t>());
  EXPECT_EQ(report.at("unlabelled_points"), 0);
  EXPECT_EQ(report.at("parameters").at("eps"), 0.1);
  for (const json& s : report.at("segments")) {
    const double min_x = s.at("bounds").at("min")[0], max_x = s.at("bounds").at("max")[0];
    EXPECT_NEAR(max_x - min_x, 1.0, 0.02);
    EXPECT_TRUE(std::abs(min_x - kOrigin.x()) < 0.02 || std::abs(min_x - kOrigin.x() - 3.0) < 0.02) << min_x;
    EXPECT_FALSE(s.contains("plane"));
  }
}

TEST_F(SegmentHandlerTest, RegionGrowingGivesTheSixFacesWithTheirPlanes) {
  size_t first = 0;
  PointCloud boxes = TwoBoxes(&first);
  boxes.positions().resize(first);  // one box
  const std::string dataset = AddCloudDataset(boxes, "box", "box.ply");
  v1::SubmitJobRequest request = Request(dataset, v1::SEGMENT_METHOD_REGION_GROWING);
  request.mutable_params()->mutable_segment()->mutable_region_growing()->set_min_region_size(500);
  std::string job;
  const json report = RunToReport(request, &job);
  EXPECT_EQ(report.at("method"), "region_growing");
  EXPECT_EQ(report.at("parameters").at("k"), 50);
  ASSERT_EQ(report.at("segments").size(), 6u);
  for (const json& s : report.at("segments")) {
    const json& eq = s.at("plane").at("equation");
    const Vector3d n(eq[0], eq[1], eq[2]);
    EXPECT_GT(n.cwiseAbs().maxCoeff(), std::cos(1.0 * M_PI / 180.0)) << eq.dump();
    EXPECT_LT(s.at("plane").at("rms").get<double>(), 0.003);
  }
}

TEST_F(SegmentHandlerTest, DualSeedsSegmentOnlyTheComponent) {
  synth::BentCapSceneOptions options;
  options.origin = kOrigin;
  options.length_m = 6.0;
  const auto cap = measurement_testing::SampleBentCap(options, 1200.0, 4);
  const std::string dataset = AddCloudDataset(cap.cloud, "cap", "cap.ply");
  v1::SubmitJobRequest request = Request(dataset, v1::SEGMENT_METHOD_REGION_GROWING);
  const auto& b = cap.cap->bounds;
  for (const auto& [role, p] : {std::pair{v1::SEED_ROLE_GROUND, Vector3d(b.min.x() - 1.5, b.min.y() + 1.0, kOrigin.z())},
                                std::pair{v1::SEED_ROLE_COMPONENT, Vector3d(b.center().x(), b.center().y(), b.max.z())}}) {
    v1::SeedGroup* g = request.add_seeds();
    g->set_role(role);
    auto* point = g->add_points();
    point->set_x(p.x());
    point->set_y(p.y());
    point->set_z(p.z());
  }
  std::string job;
  const json report = RunToReport(request, &job);
  EXPECT_GT(report.at("ground_points_removed").get<size_t>(), 100000u);
  // Only the cap (and its rebar): far fewer points than the site, every segment inside its bounds.
  EXPECT_LT(report.at("points").get<size_t>(), cap.cloud.size() / 2);
  EXPECT_GE(report.at("segments").size(), 9u);
  for (const json& s : report.at("segments")) {
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_GE(s.at("bounds").at("min")[axis].get<double>(), b.min[axis] - 0.05);
      EXPECT_LE(s.at("bounds").at("max")[axis].get<double>(), b.max[axis] + 0.05);
    }
  }
}

TEST_F(SegmentHandlerTest, AGroundSeedAloneIsAClearError) {
  size_t first = 0;
  const std::string dataset = AddCloudDataset(TwoBoxes(&first), "boxes", "boxes.ply");
  v1::SubmitJobRequest request = Request(dataset, v1::SEGMENT_METHOD_DBSCAN);
  v1::SeedGroup* g = request.add_seeds();
  g->set_role(v1::SEED_ROLE_GROUND);
  g->add_points()->set_x(kOrigin.x());
  const std::string job = QueueJob(request, "", "segment");
  SegmentHandler handler;
  const Status st = RunJob(handler, job);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(st.error().message.find("GROUND seed without a COMPONENT seed"), std::string::npos) << st.error().message;
}

}  // namespace
}  // namespace asbuilt::handlers
