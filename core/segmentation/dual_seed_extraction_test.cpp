#include "core/segmentation/dual_seed_extraction.h"

#include <gtest/gtest.h>

#include <set>

#include "core/synth/precast_yard_scene.h"
#include "core/synth/uav_sampler.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;

struct Yard {
  synth::Scene scene;
  PointCloud cloud;
  int32_t cap = -1;                 // the inverted-T bent cap
  std::set<int32_t> cap_and_rebar;  // the cap's points and its rebar stubs: one density-connected body
};

// A UAV cloud of a georeferenced yard (2 girders, 2 bent caps), 5 mm noise.
const Yard& ScannedYard() {
  static const Yard yard = [] {
    synth::PrecastYardOptions options;
    options.origin = Vector3d(500000.0, 4000000.0, 30.0);
    auto scene = synth::BuildPrecastYard(options, 11);
    EXPECT_TRUE(scene.ok());
    synth::UavOptions uav;
    uav.density_per_m2 = 600.0;
    uav.noise_sigma_m = 0.005;
    uav.colors = false;
    auto scan = synth::SampleUav(*scene, uav, 5);
    EXPECT_TRUE(scan.ok());
    Yard y{std::move(*scene), std::move(scan->cloud), -1, {}};
    for (const auto& o : y.scene.objects()) {
      if (o.truth.type == synth::ObjectType::kBentCap && y.cap < 0) y.cap = o.truth.id;
    }
    y.cap_and_rebar.insert(y.cap);
    for (int32_t id : y.scene.object(y.cap).truth.connected_to) y.cap_and_rebar.insert(id);
    return y;
  }();
  return yard;
}

const synth::ObjectTruth& CapTruth(const Yard& y) {
  static const synth::SceneTruth truth = y.scene.Truth();
  return *truth.Object(y.cap);
}

Vector3d GroundSeedBeside(const synth::ObjectTruth& cap, const synth::Scene& scene) {
  // 1.5 m before the cap's start along x, on the ground.
  return Vector3d(cap.bounds.min.x() - 1.5, cap.bounds.center().y(), scene.origin().z() + scene.ground_z());
}

TEST(DualSeedExtraction, ExtractsTheClickedCapWithItsRebarAndNothingElse) {
  const Yard& y = ScannedYard();
  const auto& cap = CapTruth(y);
  const Vector3d top_centre(cap.bounds.center().x(), cap.bounds.center().y(), cap.bounds.max.z());
  auto result = ExtractComponent(y.cloud, GroundSeedBeside(cap, y.scene), top_centre, {});
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_NEAR(result->ground.normal.z(), 1.0, 1e-3);
  EXPECT_NEAR(result->ground.Distance(GroundSeedBeside(cap, y.scene) + Vector3d(3, 2, 0) - y.cloud.origin()), 0.0, 0.005);
  // Ground spacing at 600 points/m^2 is 4.1 cm: eps rises to 3 spacings.
  EXPECT_NEAR(result->spacing, 0.041, 0.006);
  EXPECT_NEAR(result->dbscan.eps, 3.0 * result->spacing, 1e-12);
  size_t truth_above_band = 0, hit = 0;
  for (size_t i = 0; i < y.cloud.size(); ++i) {
    const bool truth = y.cap_and_rebar.count(y.cloud.object_ids()[i]) > 0;
    if (truth && y.cloud.positions()[i].z() + y.cloud.origin().z() - y.scene.origin().z() > 0.05 + 0.02) {
      ++truth_above_band;
    }
  }
  for (uint32_t i : result->component) hit += y.cap_and_rebar.count(y.cloud.object_ids()[i]) > 0;
  // Precision: every extracted point is the cap or its rebar.
  EXPECT_GE(static_cast<double>(hit), 0.999 * static_cast<double>(result->component.size()));
  // Recall: the cap's points clear of the band (2 cm beyond it for the noise) are all there.
  EXPECT_GE(static_cast<double>(hit), 0.999 * static_cast<double>(truth_above_band));
}

TEST(DualSeedExtraction, AnyClickOnTheComponentGivesTheSamePoints) {
  const Yard& y = ScannedYard();
  const auto& cap = CapTruth(y);
  const Vector3d ground = GroundSeedBeside(cap, y.scene);
  std::vector<uint32_t> first;
  int clicks = 0;
  // Clicks on cap points spread over the whole cloud order (sides, top, caps, rebar).
  for (size_t i = 0; i < y.cloud.size() && clicks < 6; i += 997) {
    if (y.cap_and_rebar.count(y.cloud.object_ids()[i]) == 0) continue;
    const Vector3d click = y.cloud.GlobalPosition(i);
    if (click.z() - y.scene.origin().z() < 0.2) continue;
    auto result = ExtractComponent(y.cloud, ground, click, {});
    ASSERT_TRUE(result.ok()) << result.error().ToString();
    if (first.empty()) first = result->component;
    EXPECT_EQ(result->component, first) << "click " << clicks;
    ++clicks;
  }
  EXPECT_EQ(clicks, 6);
}

TEST(DualSeedExtraction, AGroundSeedOnTheComponentIsAClearError) {
  const Yard& y = ScannedYard();
  const auto& cap = CapTruth(y);
  const Vector3d top(cap.bounds.center().x(), cap.bounds.center().y(), cap.bounds.max.z());
  const Vector3d side_click(cap.bounds.center().x(), cap.bounds.center().y(), cap.bounds.max.z() - 0.3);
  auto result = ExtractComponent(y.cloud, top, side_click, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("ground seed"), std::string::npos) << result.error().message;
  EXPECT_NE(result.error().message.find("not on the ground"), std::string::npos) << result.error().message;
}

TEST(DualSeedExtraction, AComponentSeedOnTheGroundIsAClearError) {
  const Yard& y = ScannedYard();
  const auto& cap = CapTruth(y);
  const Vector3d ground = GroundSeedBeside(cap, y.scene);
  auto result = ExtractComponent(y.cloud, ground, ground + Vector3d(-0.8, 0.5, 0.0), {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("component seed"), std::string::npos);
  EXPECT_NE(result.error().message.find("on the ground"), std::string::npos) << result.error().message;
}

TEST(DualSeedExtraction, SeedsAwayFromThePointsAndBadOptionsAreClearErrors) {
  const Yard& y = ScannedYard();
  const auto& cap = CapTruth(y);
  const Vector3d ground = GroundSeedBeside(cap, y.scene);
  // A ground seed in the air, 50 m above everything: no points around it.
  auto air = ExtractComponent(y.cloud, ground + Vector3d(0, 0, 50), cap.bounds.center(), {});
  ASSERT_FALSE(air.ok());
  EXPECT_EQ(air.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(air.error().message.find("only 0 points"), std::string::npos) << air.error().message;
  // A component seed 5 m above the cap: nothing to click.
  auto sky = ExtractComponent(y.cloud, ground, cap.bounds.center() + Vector3d(0, 0, 5), {});
  ASSERT_FALSE(sky.ok());
  EXPECT_NE(sky.error().message.find("no point above the ground"), std::string::npos) << sky.error().message;
  DualSeedOptions bad;
  bad.ground.band = -1.0;
  EXPECT_EQ(ExtractComponent(y.cloud, ground, cap.bounds.center(), bad).error().code, ErrorCode::kInvalidArgument);
  bad = {};
  bad.component.eps = 1000.0;
  EXPECT_EQ(ExtractComponent(y.cloud, ground, cap.bounds.center(), bad).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ExtractComponent(y.cloud, Vector3d::Constant(NAN), cap.bounds.center(), {}).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(ExtractComponent(PointCloud(), ground, cap.bounds.center(), {}).error().code, ErrorCode::kInvalidData);
}

}  // namespace
}  // namespace asbuilt
