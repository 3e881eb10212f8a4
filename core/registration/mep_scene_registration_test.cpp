// Registration against the generated MEP ceiling (core/synth): its design's
// structure and MEP, its multi-station TLS scan with occlusion, noise,
// outliers and as-built deviations, in its own scanner frame.
#include <gtest/gtest.h>

#include <cmath>

#include "core/registration/registration_test_scene.h"
#include "core/registration/scan_registration.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::registration {
namespace {

TEST(MepSceneRegistrationTest, RecoversTheScannerFrameOfTheGeneratedCeiling) {
  synth::MepCeilingOptions scene_options;
  scene_options.target_points = 300000;
  auto scene = synth::BuildMepCeilingScene(scene_options, 2026);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  ASSERT_LE(scene->scan.size(), 330000u);
  auto report = RegisterScanToDesign(scene->scan, scene->design, RegistrationOptions{});
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  EXPECT_LE(testing::AngleErrorDeg(report->scan_to_design, scene->scan_to_design), 0.05);
  // Displacement over the scan's extent (bounds corners), rotation included.
  const double worst =
      testing::WorstDisplacement(report->scan_to_design, scene->scan_to_design, scene->scan.GlobalBounds());
  EXPECT_LE(worst, 0.005);
  EXPECT_LE(report->fine.rmse, 0.005);
  RecordProperty("coarse_rmse_mm", std::to_string(1000.0 * report->coarse.rmse));
  RecordProperty("icp_rmse_mm", std::to_string(1000.0 * report->fine.rmse));
  RecordProperty("worst_displacement_mm", std::to_string(1000.0 * worst));
}

}  // namespace
}  // namespace asbuilt::registration
