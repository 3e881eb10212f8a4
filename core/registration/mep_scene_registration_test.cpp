// Registration against the generated MEP ceiling (core/synth): its design's
// structure and MEP, its multi-station TLS scan with occlusion, noise,
// outliers and as-built deviations, in its own scanner frame.
#include <gtest/gtest.h>

#include <cmath>

#include "core/registration/scan_registration.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::registration {
namespace {

double AngleErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180.0 / M_PI;
}

TEST(MepSceneRegistrationTest, RecoversTheScannerFrameOfTheGeneratedCeiling) {
  synth::MepCeilingOptions scene_options;
  scene_options.target_points = 300000;
  auto scene = synth::BuildMepCeilingScene(scene_options, 2026);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  ASSERT_LE(scene->scan.size(), 330000u);
  auto report = RegisterScanToDesign(scene->scan, scene->design, RegistrationOptions{});
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  EXPECT_LE(AngleErrorDeg(report->scan_to_design, scene->scan_to_design), 0.05);
  // Displacement over the scan's extent (bounds corners), rotation included.
  const Bounds3d b = scene->scan.GlobalBounds();
  double worst = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? b.max.x() : b.min.x(), (corner & 2) ? b.max.y() : b.min.y(),
                            (corner & 4) ? b.max.z() : b.min.z());
    worst = std::max(worst, (report->scan_to_design * p - scene->scan_to_design * p).norm());
  }
  EXPECT_LE(worst, 0.005);
  EXPECT_LE(report->fine.rmse, 0.005);
  RecordProperty("coarse_rmse_mm", std::to_string(1000.0 * report->coarse.rmse));
  RecordProperty("icp_rmse_mm", std::to_string(1000.0 * report->fine.rmse));
  RecordProperty("worst_displacement_mm", std::to_string(1000.0 * worst));
}

}  // namespace
}  // namespace asbuilt::registration
