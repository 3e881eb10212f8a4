#include "core/registration/scan_registration.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "core/registration/registration_test_scene.h"

namespace asbuilt::registration {
namespace {

using testing::AngleErrorDeg;
using testing::DisplacementAt;
using testing::MakeScanScene;
using testing::ScanScene;
using testing::ScanSceneOptions;

Bounds3d FiniteBounds(const PointCloud& scan) {
  Bounds3d b;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (scan.positions()[i].allFinite()) b.Extend(scan.GlobalPosition(i));
  }
  return b;
}

Eigen::Vector3d ScanCentre(const PointCloud& scan) { return FiniteBounds(scan).center(); }

void ExpectPose(const RegistrationReport& report, const ScanScene& scene, double max_m, double max_deg) {
  const Eigen::Vector3d centre = ScanCentre(scene.scan);
  EXPECT_LE(AngleErrorDeg(report.scan_to_design, scene.scan_to_design), max_deg);
  EXPECT_LE(DisplacementAt(report.scan_to_design, scene.scan_to_design, centre), max_m);
  // Over the whole floor (corners of the scan's bounds), rotation error included.
  EXPECT_LE(testing::WorstDisplacement(report.scan_to_design, scene.scan_to_design, FiniteBounds(scene.scan)),
            2.0 * max_m);
}

TEST(ScanRegistrationTest, FgrIcpRecoversTheGeoreferencedPose) {
  const ScanScene scene = MakeScanScene();
  RegistrationOptions options;
  std::set<std::string> stages;
  const Progress recording(
      [&](std::string_view stage, double) {
        stages.insert(std::string(stage));
        return true;
      },
      std::chrono::milliseconds(0));
  auto report = RegisterScanToDesign(scene.scan, scene.design, options, recording);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  for (const char* stage : {"registration: features", "registration: matching", "registration: global",
                            "registration: icp"}) {
    EXPECT_TRUE(stages.count(stage)) << stage;
  }
  ExpectPose(*report, scene, 0.002, 0.02);
  EXPECT_LE(report->fine.rmse, 0.005);
  EXPECT_GT(report->fine.fitness, 0.5);
  EXPECT_GT(report->coarse.rmse, report->fine.rmse);
  EXPECT_EQ(report->method, "fgr+icp");
  EXPECT_EQ(report->coarse.method, "fgr (fpfh)");
  EXPECT_GT(report->feature_matches, 0u);
  EXPECT_GT(report->tuple_matches, 0u);
  EXPECT_GT(report->design_mep_points, 0u);
  EXPECT_GE(report->feature_voxel_size, 0.05);
  EXPECT_LE(report->scan_feature_points, options.max_feature_points);
  EXPECT_GT(report->fine.iterations, 0);
}

TEST(ScanRegistrationTest, RansacIcpRecoversAnotherPose) {
  ScanSceneOptions scene_options;
  scene_options.yaw_deg = -28.0;
  scene_options.offset = Eigen::Vector3d(-2.5, 4.1, -0.3);
  scene_options.seed = 11;
  const ScanScene scene = MakeScanScene(scene_options);
  RegistrationOptions options;
  options.mode = RegistrationMode::kRansacIcp;
  options.global_iterations = 30000;  // plenty on this floor; keeps the test short (default 100000)
  auto report = RegisterScanToDesign(scene.scan, scene.design, options);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  ExpectPose(*report, scene, 0.002, 0.02);
  EXPECT_LE(report->fine.rmse, 0.005);
  EXPECT_EQ(report->coarse.method, "ransac prerejective (fpfh)");
  EXPECT_GT(report->global_inliers, 0u);
}

TEST(ScanRegistrationTest, FgrIcpAtSmallYawWithNonFinitePointsSkipped) {
  ScanSceneOptions scene_options;
  scene_options.yaw_deg = 5.0;
  scene_options.offset = Eigen::Vector3d(1.1, 0.6, 0.05);
  scene_options.noise = 0.003;
  scene_options.seed = 3;
  ScanScene scene = MakeScanScene(scene_options);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scene.scan.positions()[10] = Eigen::Vector3f(nan, 0.0f, 0.0f);
  scene.scan.positions()[20] = Eigen::Vector3f(0.0f, std::numeric_limits<float>::infinity(), 0.0f);
  auto report = RegisterScanToDesign(scene.scan, scene.design, RegistrationOptions{});
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  ExpectPose(*report, scene, 0.002, 0.02);
  EXPECT_EQ(report->skipped_non_finite, 2u);
  EXPECT_EQ(report->scan_points, scene.scan.size() - 2);
}

TEST(ScanRegistrationTest, IcpOnlyConvergesFromTenCentimetresAndOneDegree) {
  const ScanScene scene = MakeScanScene();
  const Eigen::Vector3d centre = ScanCentre(scene.scan);
  RegistrationOptions options;
  options.mode = RegistrationMode::kIcpOnly;
  // Truth, then 1 deg about a tilted axis through the scan's centre and 10 cm off.
  options.initial_scan_to_design =
      Eigen::Translation3d(Eigen::Vector3d(0.06, -0.08, 0.0)) * scene.scan_to_design * Eigen::Translation3d(centre) *
      Eigen::AngleAxisd(1.0 * M_PI / 180.0, Eigen::Vector3d(0.2, 0.1, 1.0).normalized()) *
      Eigen::Translation3d(-centre);
  ASSERT_NEAR(DisplacementAt(options.initial_scan_to_design, scene.scan_to_design, centre), 0.1, 1e-9);
  auto report = RegisterScanToDesign(scene.scan, scene.design, options);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  ExpectPose(*report, scene, 0.002, 0.02);
  EXPECT_LE(report->fine.rmse, 0.005);
  EXPECT_EQ(report->coarse.method, "initial pose");
}

TEST(ScanRegistrationTest, NoneKeepsIdentityAndEvaluatesIt) {
  ScanSceneOptions scene_options;
  scene_options.yaw_deg = 0.0;
  scene_options.offset = Eigen::Vector3d::Zero();
  const ScanScene scene = MakeScanScene(scene_options);
  RegistrationOptions options;
  options.mode = RegistrationMode::kNone;
  auto report = RegisterScanToDesign(scene.scan, scene.design, options);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  EXPECT_TRUE(report->scan_to_design.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_LE(report->fine.rmse, 0.005);
  EXPECT_GT(report->fine.fitness, 0.5);
  EXPECT_EQ(report->fine.iterations, 0);
}

TEST(ScanRegistrationTest, ScanThatDoesNotOverlapTheDesignIsRefused) {
  const ScanScene scene = MakeScanScene();
  // NONE: the scan stays where it is, 4 m and 17 deg off.
  RegistrationOptions none;
  none.mode = RegistrationMode::kNone;
  auto off = RegisterScanToDesign(scene.scan, scene.design, none);
  ASSERT_FALSE(off.ok());
  EXPECT_EQ(off.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(off.error().message.find("scan does not overlap the design"), std::string::npos) << off.error().message;
  EXPECT_NE(off.error().message.find("% of points within"), std::string::npos);

  // FGR: a sphere of 3 m radius in the room has no walls, columns or slabs to fit.
  testing::SceneRng rng(5);
  PointCloud blob(testing::kGeoOrigin);
  for (int i = 0; i < 40000; ++i) {
    const double z = rng.Uniform(-1.0, 1.0);
    const double phi = rng.Uniform(0.0, 2.0 * M_PI);
    const double r = std::sqrt(1.0 - z * z);
    blob.AddGlobal(testing::kGeoOrigin + Eigen::Vector3d(7.0, 4.5, 1.75) +
                   3.0 * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
  }
  auto random = RegisterScanToDesign(blob, scene.design, RegistrationOptions{});
  ASSERT_FALSE(random.ok());
  EXPECT_EQ(random.error().code, ErrorCode::kFailedPrecondition) << random.error().ToString();
  EXPECT_NE(random.error().message.find("scan does not overlap the design"), std::string::npos);
}

TEST(ScanRegistrationTest, EmptyOrNonFiniteScanAndDesignWithoutStructureAreRefused) {
  const ScanScene scene = MakeScanScene();
  auto empty = RegisterScanToDesign(PointCloud{}, scene.design, RegistrationOptions{});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(empty.error().message.find("scan is empty"), std::string::npos);

  PointCloud nan_scan;
  nan_scan.positions().assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  auto all_nan = RegisterScanToDesign(nan_scan, scene.design, RegistrationOptions{});
  ASSERT_FALSE(all_nan.ok());
  EXPECT_EQ(all_nan.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(all_nan.error().message.find("finite"), std::string::npos);

  bim::DesignModel no_structure = scene.design;
  no_structure.structure.clear();
  for (const RegistrationMode mode :
       {RegistrationMode::kFgrIcp, RegistrationMode::kRansacIcp, RegistrationMode::kIcpOnly}) {
    RegistrationOptions options;
    options.mode = mode;
    auto refused = RegisterScanToDesign(scene.scan, no_structure, options);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().code, ErrorCode::kFailedPrecondition);
    EXPECT_NE(refused.error().message.find("no structural elements"), std::string::npos);
  }
  RegistrationOptions none;
  none.mode = RegistrationMode::kNone;
  auto identity = RegisterScanToDesign(scene.scan, no_structure, none);
  ASSERT_TRUE(identity.ok());
  EXPECT_TRUE(identity->scan_to_design.isApprox(Eigen::Isometry3d::Identity()));
  ASSERT_FALSE(identity->notes.empty());

  bim::DesignModel broken = scene.design;
  broken.structure[3].half_extents.y() = -1.0;
  broken.structure[3].step_id = 4242;
  auto bad_element = RegisterScanToDesign(scene.scan, broken, RegistrationOptions{});
  ASSERT_FALSE(bad_element.ok());
  EXPECT_EQ(bad_element.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(bad_element.error().message.find("#4242"), std::string::npos);
}

TEST(ScanRegistrationTest, AbsurdOptionsAreNamed) {
  const ScanScene scene = MakeScanScene();
  struct Case {
    std::string name;
    void (*apply)(RegistrationOptions&);
  };
  const Case cases[] = {
      {"feature_voxel_size", [](RegistrationOptions& o) { o.feature_voxel_size = -0.05; }},
      {"normal_radius", [](RegistrationOptions& o) { o.normal_radius = std::nan(""); }},
      {"feature_radius", [](RegistrationOptions& o) { o.feature_radius = 1e6; }},
      {"max_correspondence_distance", [](RegistrationOptions& o) { o.max_correspondence_distance = -1.0; }},
      {"global_iterations", [](RegistrationOptions& o) { o.global_iterations = 20'000'000; }},
      {"icp_max_correspondence_distance", [](RegistrationOptions& o) { o.icp_max_correspondence_distance = 500.0; }},
      {"icp_max_correspondence_distance", [](RegistrationOptions& o) { o.icp_max_correspondence_distance = 0.01; }},
      {"icp_max_iterations", [](RegistrationOptions& o) { o.icp_max_iterations = 20000; }},
      {"icp_relative_rmse", [](RegistrationOptions& o) { o.icp_relative_rmse = 1.0; }},
      {"icp_voxel_size", [](RegistrationOptions& o) { o.icp_voxel_size = 0.0; }},
      {"design_spacing", [](RegistrationOptions& o) { o.design_spacing = 5.0; }},
      {"min_overlap_fraction", [](RegistrationOptions& o) { o.min_overlap_fraction = 1.5; }},
      {"fgr_tuple_scale", [](RegistrationOptions& o) { o.fgr_tuple_scale = 1.0; }},
      {"initial_scan_to_design", [](RegistrationOptions& o) { o.initial_scan_to_design.linear() *= 2.0; }},
      {"mode", [](RegistrationOptions& o) { o.mode = static_cast<RegistrationMode>(9); }},
  };
  for (const Case& c : cases) {
    RegistrationOptions options;
    c.apply(options);
    auto result = RegisterScanToDesign(scene.scan, scene.design, options);
    ASSERT_FALSE(result.ok()) << c.name;
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument) << c.name;
    EXPECT_NE(result.error().message.find(c.name), std::string::npos) << result.error().message;
  }
}

TEST(ScanRegistrationTest, CancelsInEachStage) {
  const ScanScene scene = MakeScanScene();
  const struct {
    const char* stage;
    RegistrationMode mode;
  } cases[] = {{"registration: features", RegistrationMode::kFgrIcp},
               {"registration: icp", RegistrationMode::kIcpOnly}};
  for (const auto& c : cases) {
    const std::string target = c.stage;
    const Progress cancelling([&](std::string_view stage, double) { return stage != target; },
                              std::chrono::milliseconds(0));
    RegistrationOptions options;
    options.mode = c.mode;
    options.initial_scan_to_design = scene.scan_to_design;
    auto cancelled = RegisterScanToDesign(scene.scan, scene.design, options, cancelling);
    ASSERT_FALSE(cancelled.ok()) << c.stage;
    EXPECT_EQ(cancelled.error().code, ErrorCode::kCancelled) << c.stage;
  }
}

}  // namespace
}  // namespace asbuilt::registration
