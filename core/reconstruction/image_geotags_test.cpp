#include "core/reconstruction/image_geotags.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/image/image_test_files.h"
#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

using image::testing::ExifSpec;
using image::testing::MakeJpeg;

std::filesystem::path WriteJpeg(const asbuilt::testing::TempDir& dir, const std::string& name,
                                const std::optional<ExifSpec>& exif) {
  const auto bytes = MakeJpeg(64, 48, exif);
  const std::filesystem::path path = dir.File(name);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return path;
}

ExifSpec At(double lat, double lon, std::optional<double> alt) {
  ExifSpec spec;
  spec.make = "DJI";
  spec.model = "FC6310";
  spec.focal_length_mm = 8.8;
  spec.latitude_deg = lat;
  spec.longitude_deg = lon;
  spec.altitude_m = alt;
  return spec;
}

TEST(ImageGeotagsTest, PositionsGoToEnuAroundTheirCentroid) {
  asbuilt::testing::TempDir dir;
  ExifSpec rtk = At(52.5001, 13.4, 40.0);
  rtk.horizontal_error_m = 0.02;
  const std::vector<std::filesystem::path> files = {WriteJpeg(dir, "a.jpg", At(52.5, 13.4, 40.0)),
                                                    WriteJpeg(dir, "b.jpg", rtk),
                                                    WriteJpeg(dir, "c.jpg", At(52.5, 13.4001, 40.0)),
                                                    WriteJpeg(dir, "d.jpg", At(52.5, 13.4, std::nullopt)),
                                                    WriteJpeg(dir, "e.jpg", std::nullopt)};
  auto set = ReadGeotags(files, {});
  ASSERT_TRUE(set.ok()) << set.error().ToString();
  ASSERT_EQ(set->images.size(), 5u);
  EXPECT_EQ(set->with_gps(), 3u);
  EXPECT_EQ(set->without_gps, (std::vector<std::string>{"d.jpg", "e.jpg"}));
  ASSERT_TRUE(set->frame.has_value());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& tag : set->images) {
    if (tag.has_position()) sum += tag.enu;
  }
  EXPECT_LT(sum.norm(), 1e-3);  // the origin is the centroid
  // b is 0.0001 deg (~11.1 m) north of a, c ~6.8 m east of a (cos 52.5 deg).
  EXPECT_NEAR(set->images[1].enu.y() - set->images[0].enu.y(), 11.13, 0.02);
  EXPECT_NEAR(set->images[2].enu.x() - set->images[0].enu.x(), 6.78, 0.02);
  EXPECT_EQ(set->images[1].horizontal_sigma_m, 0.02);  // from GPSHPositioningError
  EXPECT_EQ(set->images[0].horizontal_sigma_m, 2.0);   // the default
  EXPECT_TRUE(std::isnan(set->images[4].enu.x()));
  EXPECT_EQ(set->images[0].exif.model, "FC6310");

  GeotagOptions fixed;
  fixed.sigma_from_exif = false;
  fixed.default_horizontal_sigma_m = 0.5;
  auto overridden = ReadGeotags(files, fixed);
  ASSERT_TRUE(overridden.ok());
  EXPECT_EQ(overridden->images[1].horizontal_sigma_m, 0.5);  // the EXIF's 2 cm is not used
}

TEST(ImageGeotagsTest, IgnoringGpsLeavesNoFrame) {
  asbuilt::testing::TempDir dir;
  GeotagOptions options;
  options.ignore_gps = true;
  auto set = ReadGeotags({WriteJpeg(dir, "a.jpg", At(52.5, 13.4, 40.0))}, options);
  ASSERT_TRUE(set.ok());
  EXPECT_EQ(set->with_gps(), 0u);
  EXPECT_FALSE(set->frame.has_value());
}

TEST(ImageGeotagsTest, BadSetsAreSpecificErrors) {
  asbuilt::testing::TempDir dir;
  EXPECT_EQ(ReadGeotags({}, {}).error().code, ErrorCode::kInvalidArgument);
  const auto a = WriteJpeg(dir, "a.jpg", At(52.5, 13.4, 40.0));
  std::filesystem::create_directories(dir.path() / "sub");
  const auto twin = dir.path() / "sub" / "a.jpg";
  std::filesystem::copy_file(a, twin);
  auto twice = ReadGeotags({a, twin}, {});
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(twice.error().message.find("two images named a.jpg"), std::string::npos);

  auto bytes = MakeJpeg(64, 48, At(52.5, 13.4, 40.0));
  bytes.resize(bytes.size() - 10);  // cut off in transfer
  const auto cut = dir.File("cut.jpg");
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  auto corrupt = ReadGeotags({a, cut}, {});
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(corrupt.error().message.find("cut.jpg"), std::string::npos) << corrupt.error().message;

  GeotagOptions bad;
  bad.default_horizontal_sigma_m = 0.0;
  EXPECT_EQ(ReadGeotags({a}, bad).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::reconstruction
