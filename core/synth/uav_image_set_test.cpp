#include "core/synth/uav_image_set.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/exif_reader.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/uav_cameras_json.h"
#include "tests/support/test_support.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

Scene OneCapScene() {
  PrecastYardOptions o;
  o.beams = 0;
  o.bent_caps = 1;
  auto scene = BuildPrecastYard(o, 3);
  EXPECT_TRUE(scene.ok());
  return std::move(scene).value();
}

UavImageSetOptions SmallSet() {
  UavImageSetOptions o;
  o.camera.width_px = 160;
  o.camera.height_px = 120;
  o.render.samples_per_pixel = 1;
  return o;
}

FlightPlan Orbit(const Scene& scene, int count) {
  OrbitOptions orbit;
  orbit.target = SubjectBounds(scene).center();
  orbit.count = count;
  auto plan = OrbitPlan(orbit);
  EXPECT_TRUE(plan.ok());
  return std::move(plan).value();
}

TEST(UavImageSet, WritesJpegsWhoseExifGpsIsTheTrueCentreWithinTheNoise) {
  const Scene scene = OneCapScene();
  testing::TempDir dir;
  const UavImageSetOptions o = SmallSet();
  auto set = RenderUavImageSet(scene, Orbit(scene, 4), o, dir.path().string(), 11);
  ASSERT_TRUE(set.ok()) << set.error().ToString();
  ASSERT_EQ(set->images.size(), 4u);
  for (const UavImageRecord& r : set->images) {
    auto exif = image::ReadExifFile(dir.path() / r.file);
    ASSERT_TRUE(exif.ok()) << exif.error().ToString();
    EXPECT_EQ(exif->width, 160u);
    ASSERT_TRUE(exif->gps.has_value());
    ASSERT_TRUE(exif->gps->altitude_m.has_value());
    const GeodeticPosition read{exif->gps->latitude_deg, exif->gps->longitude_deg, *exif->gps->altitude_m};
    const Vector3d local = GeodeticToLocal(o.site_origin, read);
    // What was written is the noisy position, to 1 mm; the truth is within 5 sigma of it.
    EXPECT_LT((local - r.gps_local).norm(), 1e-3);
    const Vector3d error = local - r.camera.pose.Centre();
    EXPECT_LT(error.head<2>().norm(), 5 * 0.02 * std::sqrt(2.0));
    EXPECT_LT(std::abs(error.z()), 5 * 0.03);
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "cameras.json"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "truth.json"));
}

}  // namespace
}  // namespace asbuilt::synth
