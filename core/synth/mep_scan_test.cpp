#include "core/synth/mep_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/synth/mep_design_layout.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

TEST(MepScan, StationsSpreadOverTheFloorClearOfColumnsCoreAndClutter) {
  const MepCeilingOptions o;
  const MepLayout layout = PlanMepLayout(o, 3);
  for (int n : {1, 4, 6, 13}) {
    Rng rng(9);
    const auto stations = MepStations(layout, n, rng);
    ASSERT_EQ(stations.size(), static_cast<size_t>(n));
    double closest = 1e9;
    for (size_t i = 0; i < stations.size(); ++i) {
      const Vector3d& s = stations[i];
      EXPECT_GT(s.x(), 0.5);
      EXPECT_LT(s.x(), layout.width - 0.5);
      EXPECT_GT(s.y(), 0.5);
      EXPECT_LT(s.y(), layout.depth - 0.5);
      EXPECT_NEAR(s.z(), 1.5, 0.051);
      for (const auto& b : layout.obstacles) {
        const bool inside = s.x() > b.min().x() - 0.5 && s.x() < b.max().x() + 0.5 && s.y() > b.min().y() - 0.5 &&
                            s.y() < b.max().y() + 0.5 && b.min().z() < s.z();
        EXPECT_FALSE(inside) << "station " << i << " of " << n;
      }
      for (size_t k = 0; k < i; ++k) closest = std::min(closest, (stations[k] - s).norm());
    }
    if (n > 1) {
      EXPECT_GT(closest, 2.0) << n;  // spread, not bunched
    }
  }
}

TEST(MepScan, DesignToScanIsAYawAboutTheOriginPlusTheOffset) {
  MepCeilingOptions o;
  o.scan_yaw_deg = 30.0;
  o.scan_offset = Vector3d(1.0, -2.0, 0.5);
  const Eigen::Isometry3d t = MepDesignToScan(o);
  EXPECT_LT((t * o.origin - (o.origin + o.scan_offset)).norm(), 1e-9);
  const Vector3d east = o.origin + Vector3d(10, 0, 0);
  const Vector3d seen = t * east - (o.origin + o.scan_offset);
  EXPECT_NEAR(std::atan2(seen.y(), seen.x()), 30.0 * std::numbers::pi / 180.0, 1e-9);  // 1e-10 m at 4e6 m
  EXPECT_NEAR(seen.norm(), 10.0, 1e-9);
  EXPECT_LT((t.inverse() * (t * east) - east).norm(), 1e-9);  // at x = 500000 in double
}

}  // namespace
}  // namespace asbuilt::synth
