#include "core/synth/uav_image_set.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/exif_reader.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/truth_json.h"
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

std::string Bytes(const std::filesystem::path& file) { return testing::ReadFile(file.string()); }

TEST(UavImageSet, SameSeedSameBytesAndCamerasJsonReadsBack) {
  const Scene scene = OneCapScene();
  testing::TempDir a, b;
  UavImageSetOptions o = SmallSet();
  o.camera.k1 = -0.05;
  auto first = RenderUavImageSet(scene, Orbit(scene, 3), o, a.path().string(), 21);
  auto second = RenderUavImageSet(scene, Orbit(scene, 3), o, b.path().string(), 21);
  ASSERT_TRUE(first.ok() && second.ok());
  for (const char* f : {"images/IMG_0001.jpg", "images/IMG_0003.jpg", "cameras.json", "truth.json"}) {
    EXPECT_EQ(Bytes(a.path() / f), Bytes(b.path() / f)) << f;
  }
  auto back = ReadUavCamerasJson((a.path() / "cameras.json").string());
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->out_dir, a.path().string());
  ASSERT_EQ(back->images.size(), 3u);
  EXPECT_EQ(back->camera.width_px, 160);
  EXPECT_DOUBLE_EQ(back->camera.k1, -0.05);
  EXPECT_DOUBLE_EQ(back->site_origin.latitude_deg, o.site_origin.latitude_deg);
  for (size_t i = 0; i < 3; ++i) {
    const UavImageRecord &x = first->images[i], &y = back->images[i];
    EXPECT_EQ(x.file, y.file);
    EXPECT_EQ(x.camera.pose.R, y.camera.pose.R);  // round-trip precision: exactly equal
    EXPECT_EQ(x.camera.pose.t, y.camera.pose.t);
    EXPECT_EQ(x.camera.intrinsics.fx, y.camera.intrinsics.fx);
    EXPECT_EQ(x.gps_local, y.gps_local);
    EXPECT_EQ(x.gps_position.latitude_deg, y.gps_position.latitude_deg);
    EXPECT_EQ(x.date_time, y.date_time);
  }
  EXPECT_EQ(first->images[2].date_time, "2026:12:12 10:00:06");
  // The truth file is the scene's, with the cameras as its acquisition.
  auto truth = ReadTruthJson((a.path() / "truth.json").string());
  ASSERT_TRUE(truth.ok());
  ASSERT_TRUE(truth->acquisition.has_value());
  EXPECT_EQ(truth->acquisition->kind, "uav_images");
  EXPECT_LT((truth->acquisition->positions[1] - first->images[1].camera.pose.Centre()).norm(), 1e-12);
}

TEST(UavImageSet, PlainGpsIsNoisierAndNoGpsWritesNone) {
  const Scene scene = OneCapScene();
  testing::TempDir plain_dir, none_dir;
  UavImageSetOptions o = SmallSet();
  o.gps = GpsNoiseOptions::Plain();
  const FlightPlan plan = Orbit(scene, 12);
  auto plain = RenderUavImageSet(scene, plan, o, plain_dir.path().string(), 2);
  ASSERT_TRUE(plain.ok());
  double squared = 0.0;
  for (const UavImageRecord& r : plain->images) {
    squared += (r.gps_local - r.camera.pose.Centre()).head<2>().squaredNorm();
  }
  // E[dx^2 + dy^2] = 2 sigma^2 = 8 m^2; 24 samples: a wide band.
  const double rms = std::sqrt(squared / (2.0 * plain->images.size()));
  EXPECT_GT(rms, 1.0);
  EXPECT_LT(rms, 3.5);
  o.write_gps = false;
  auto none = RenderUavImageSet(scene, Orbit(scene, 2), o, none_dir.path().string(), 2);
  ASSERT_TRUE(none.ok());
  auto exif = image::ReadExifFile(none_dir.path() / none->images[0].file);
  ASSERT_TRUE(exif.ok());
  EXPECT_TRUE(exif->has_exif);
  EXPECT_FALSE(exif->gps.has_value());
  EXPECT_TRUE(exif->focal_length_mm.has_value());
}

TEST(UavImageSet, DegenerateInputGivesClearErrors) {
  const Scene scene = OneCapScene();
  testing::TempDir dir;
  const UavImageSetOptions o = SmallSet();
  auto empty = RenderUavImageSet(scene, FlightPlan{}, o, dir.path().string(), 1);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(empty.error().message.find("no photos"), std::string::npos);

  // A photo taken from inside the bent cap.
  FlightPlan inside = Orbit(scene, 2);
  const Vector3d centre = SubjectBounds(scene).center();
  inside.poses[1].centre = Vector3d(centre.x(), centre.y(), 0.3);
  auto in_object = RenderUavImageSet(scene, inside, o, dir.path().string(), 1);
  ASSERT_FALSE(in_object.ok());
  EXPECT_NE(in_object.error().message.find("photo 2"), std::string::npos) << in_object.error().message;
  EXPECT_NE(in_object.error().message.find("inside object"), std::string::npos) << in_object.error().message;

  FlightPlan under = Orbit(scene, 1);
  under.poses[0].centre.z() = -2.0;
  EXPECT_NE(RenderUavImageSet(scene, under, o, dir.path().string(), 1).error().message.find("above the ground"),
            std::string::npos);

  UavImageSetOptions absurd = o;
  absurd.camera.focal_length_mm = 1e-5;
  EXPECT_NE(RenderUavImageSet(scene, Orbit(scene, 1), absurd, dir.path().string(), 1).error().message.find(
                "field of view"),
            std::string::npos);

  UavImageSetOptions bad_site = o;
  bad_site.site_origin.latitude_deg = 95.0;
  EXPECT_NE(RenderUavImageSet(scene, Orbit(scene, 1), bad_site, dir.path().string(), 1).error().message.find(
                "latitude"),
            std::string::npos);

  // The output folder cannot be made: a file is in its way.
  testing::WriteFile(dir.File("occupied"), "x");
  auto blocked = RenderUavImageSet(scene, Orbit(scene, 1), o, dir.File("occupied"), 1);
  ASSERT_FALSE(blocked.ok());
  EXPECT_EQ(blocked.error().code, ErrorCode::kIoError);
  EXPECT_NE(blocked.error().message.find("occupied"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "images"));  // nothing half-written before the checks
}

TEST(UavImageSet, CamerasJsonErrorsNameTheMember) {
  auto syntax = ParseUavCamerasJson("{\"schema\": ", "cams.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_EQ(syntax.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(syntax.error().message.find("cams.json: byte"), std::string::npos);
  const std::string text = UavCamerasToJson(UavImageSet{});
  auto wrong = ParseUavCamerasJson(R"({"schema": "asbuilt.synth.truth", "version": 1})", "cams.json");
  EXPECT_NE(wrong.error().message.find("schema"), std::string::npos);
  std::string broken = text;
  broken.replace(broken.find("\"site_origin\""), 13, "\"site_origim\"");
  EXPECT_NE(ParseUavCamerasJson(broken, "cams.json").error().message.find("site_origin: missing"), std::string::npos);
  EXPECT_EQ(ReadUavCamerasJson("/nonexistent/cameras.json").error().code, ErrorCode::kNotFound);
  // A number beyond double's range is a typed error, not an uncaught
  // exception (found by fuzz_uav_cameras_json; truth.json shares the reader).
  auto overflow = ParseUavCamerasJson(R"({"schema": 1.3e62406})", "cams.json");
  ASSERT_FALSE(overflow.ok());
  EXPECT_EQ(overflow.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(overflow.error().message.find("overflow"), std::string::npos) << overflow.error().message;
  EXPECT_EQ(ParseTruthJson("[1e99999]", "truth.json").error().code, ErrorCode::kInvalidData);
}

}  // namespace
}  // namespace asbuilt::synth
