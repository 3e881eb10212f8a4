#include "core/synth/exif_block_writer.h"

#include <exiv2/exiv2.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "core/image/exif_reader.h"
#include "core/synth/jpeg_exif_writer.h"

namespace asbuilt::synth {
namespace {

ExifTags Tags(double lat, double lon, double alt) {
  ExifTags t;
  t.make = "AsBuilt";
  t.model = "SynthCam UAV";
  t.date_time = "2026:12:12 10:00:03";
  t.focal_length_mm = 8.8;
  t.focal_length_35mm = 23;
  t.focal_plane_px_per_cm = 1600 / 1.32;
  t.width = 64;
  t.height = 48;
  t.gps = ExifGps{lat, lon, alt};
  return t;
}

// A small JPEG carrying the tags (and DJI XMP), as the photo sets write them.
std::vector<uint8_t> Jpeg(const ExifTags& tags, const DjiXmp* xmp = nullptr) {
  std::vector<uint8_t> rgb(64 * 48 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7);
  auto exif = BuildExifApp1(tags);
  EXPECT_TRUE(exif.ok()) << exif.error().ToString();
  JpegImage image{64, 48, rgb, 90, {*exif}};
  if (xmp != nullptr) image.app1_segments.push_back(BuildDjiXmpApp1(*xmp));
  auto bytes = EncodeJpeg(image);
  EXPECT_TRUE(bytes.ok());
  return *bytes;
}

// Degrees from exiv2's three rationals and the reference letter.
double Exiv2Angle(const Exiv2::ExifData& exif, const char* key, const char* ref_key) {
  const Exiv2::Exifdatum& d = *exif.findKey(Exiv2::ExifKey(key));
  double degrees = 0.0, unit = 1.0;
  for (long i = 0; i < 3; ++i, unit /= 60.0) {
    const Exiv2::Rational r = d.toRational(i);
    degrees += static_cast<double>(r.first) / r.second * unit;
  }
  const std::string ref = exif.findKey(Exiv2::ExifKey(ref_key))->toString();
  return (ref == "S" || ref == "W") ? -degrees : degrees;
}

struct Position {
  double lat, lon, alt;
};
// Both hemispheres, below the ellipsoid, and the seconds rounding up to a
// whole minute and a whole degree (10 deg 59' 59.99999999").
const Position kPositions[] = {
    {31.2304123456789, 121.4737987654321, 45.1234},
    {-33.8567844, -70.6482111, -12.3456},
    {10.0 + 59.0 / 60.0 + 59.99999999 / 3600.0, 179.99999999999, 0.0},
    {0.0, 0.0, 8848.8765},
    {89.9, -179.9, 1.0005},
};

TEST(ExifBlockWriter, GpsRoundTripsThroughTheProjectsExifReader) {
  for (const Position& p : kPositions) {
    auto info = image::ReadExifBytes(Jpeg(Tags(p.lat, p.lon, p.alt)), "mem.jpg");
    ASSERT_TRUE(info.ok()) << info.error().ToString();
    ASSERT_TRUE(info->gps.has_value());
    EXPECT_NEAR(info->gps->latitude_deg, p.lat, 1e-9);
    EXPECT_NEAR(info->gps->longitude_deg, p.lon, 1e-9);
    ASSERT_TRUE(info->gps->altitude_m.has_value());
    EXPECT_NEAR(*info->gps->altitude_m, p.alt, 1e-3);
    EXPECT_EQ(info->make, "AsBuilt");
    EXPECT_EQ(info->model, "SynthCam UAV");
    EXPECT_NEAR(*info->focal_length_mm, 8.8, 1e-9);
    EXPECT_NEAR(*info->focal_length_35mm_mm, 23.0, 1e-9);
    EXPECT_EQ(info->width, 64u);
    EXPECT_EQ(info->height, 48u);
    EXPECT_EQ(info->capture_time, "2026-12-12T10:00:03");
  }
}

TEST(ExifBlockWriter, GpsAndCameraTagsRoundTripThroughExiv2) {
  Exiv2::XmpParser::initialize();
  DjiXmp xmp;
  xmp.relative_altitude_m = 25.5;
  xmp.gimbal_pitch_deg = -45.25;
  xmp.gimbal_yaw_deg = 123.5;
  for (const Position& p : kPositions) {
    const std::vector<uint8_t> bytes = Jpeg(Tags(p.lat, p.lon, p.alt), &xmp);
    auto image = Exiv2::ImageFactory::open(bytes.data(), static_cast<long>(bytes.size()));
    ASSERT_TRUE(image.get() != nullptr);
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    EXPECT_NEAR(Exiv2Angle(exif, "Exif.GPSInfo.GPSLatitude", "Exif.GPSInfo.GPSLatitudeRef"), p.lat, 1e-9);
    EXPECT_NEAR(Exiv2Angle(exif, "Exif.GPSInfo.GPSLongitude", "Exif.GPSInfo.GPSLongitudeRef"), p.lon, 1e-9);
    const Exiv2::Rational alt = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitude"))->toRational(0);
    const long ref = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitudeRef"))->toLong(0);
    EXPECT_NEAR((ref == 1 ? -1.0 : 1.0) * alt.first / alt.second, p.alt, 1e-3);
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSVersionID"))->toString(), "2 3 0 0");
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Photo.PixelXDimension"))->toLong(0), 64);
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Photo.FocalPlaneResolutionUnit"))->toLong(0), 3);
    EXPECT_NEAR(exif.findKey(Exiv2::ExifKey("Exif.Photo.FocalPlaneXResolution"))->toFloat(0), 1600 / 1.32, 1e-3);
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Image.DateTime"))->toString(), "2026:12:12 10:00:03");
    const Exiv2::XmpData& x = image->xmpData();
    const auto relative = x.findKey(Exiv2::XmpKey("Xmp.drone-dji.RelativeAltitude"));
    ASSERT_NE(relative, x.end());
    EXPECT_NEAR(std::stod(relative->toString()), 25.5, 1e-9);
    EXPECT_NEAR(std::stod(x.findKey(Exiv2::XmpKey("Xmp.drone-dji.GimbalPitchDegree"))->toString()), -45.25, 1e-9);
  }
}

TEST(ExifBlockWriter, SecondsCarryIntoMinutesAndDegrees) {
  const auto dms = DegreesToDmsRationals(10.0 + 59.0 / 60.0 + 59.999999999 / 3600.0);
  EXPECT_EQ(dms[0][0], 11u);
  EXPECT_EQ(dms[1][0], 0u);
  EXPECT_EQ(dms[2][0], 0u);
  const auto plain = DegreesToDmsRationals(-(31.0 + 13.0 / 60.0 + 49.44 / 3600.0));
  EXPECT_EQ(plain[0][0], 31u);
  EXPECT_EQ(plain[1][0], 13u);
  EXPECT_EQ(plain[2][0], 494400000u);
  EXPECT_EQ(plain[2][1], 10000000u);
}

TEST(ExifBlockWriter, WithoutGpsThereIsNoGpsIfd) {
  ExifTags t = Tags(0, 0, 0);
  t.gps.reset();
  auto info = image::ReadExifBytes(Jpeg(t), "mem.jpg");
  ASSERT_TRUE(info.ok());
  EXPECT_TRUE(info->has_exif);
  EXPECT_FALSE(info->gps.has_value());
  EXPECT_NEAR(*info->focal_length_mm, 8.8, 1e-9);
}

TEST(ExifBlockWriter, ValuesTheTagsCannotHoldAreRefused) {
  ExifTags t = Tags(91.0, 0, 0);
  EXPECT_NE(BuildExifApp1(t).error().message.find("latitude"), std::string::npos);
  t = Tags(0, std::nan(""), 0);
  EXPECT_NE(BuildExifApp1(t).error().message.find("longitude"), std::string::npos);
  t = Tags(0, 0, 5e5);
  EXPECT_NE(BuildExifApp1(t).error().message.find("altitude"), std::string::npos);
  t = Tags(0, 0, 0);
  t.date_time = "2026-12-12T10:00:00";
  EXPECT_NE(BuildExifApp1(t).error().message.find("date_time"), std::string::npos);
  t = Tags(0, 0, 0);
  t.model = "caf\xc3\xa9";
  EXPECT_NE(BuildExifApp1(t).error().message.find("ASCII"), std::string::npos);
  t = Tags(0, 0, 0);
  t.focal_length_mm = 0.0;
  EXPECT_EQ(BuildExifApp1(t).error().code, ErrorCode::kInvalidArgument);
  t = Tags(0, 0, 0);
  t.make = std::string(70000, 'a');
  EXPECT_NE(BuildExifApp1(t).error().message.find("APP1"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::synth
