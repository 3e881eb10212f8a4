#include "core/reconstruction/enu_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace asbuilt::reconstruction {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = 6378137.0;             // WGS 84 semi-major axis
constexpr double kE2 = 6.69437999014e-3;     // first eccentricity squared

TEST(EnuFrameTest, SmallOffsetsAtTheEquatorMatchTheEllipsoidRadii) {
  auto frame = EnuFrame::At({0.0, 0.0, 0.0});
  ASSERT_TRUE(frame.ok());
  // 0.001 deg of longitude at the equator: the arc a * dlon (chord and arc
  // differ by 2e-11 m here); 0.001 deg of latitude: the meridian radius
  // a (1 - e^2) times dlat.
  const double dlon = 1e-3 * kPi / 180.0;
  const Eigen::Vector3d east = frame->Forward({0.0, 1e-3, 0.0});
  EXPECT_NEAR(east.x(), kA * std::sin(dlon), 1e-6);
  EXPECT_NEAR(east.y(), 0.0, 1e-9);
  EXPECT_NEAR(east.z(), -kA * (1.0 - std::cos(dlon)), 1e-6);  // the ellipsoid falls away below the tangent plane
  const Eigen::Vector3d north = frame->Forward({1e-3, 0.0, 0.0});
  EXPECT_NEAR(north.y(), kA * (1.0 - kE2) * dlon, 1e-3);
  EXPECT_NEAR(north.x(), 0.0, 1e-9);
}

TEST(EnuFrameTest, UpIsTheEllipsoidNormal) {
  auto frame = EnuFrame::At({52.5, 13.4, 35.0});
  ASSERT_TRUE(frame.ok());
  const Eigen::Vector3d up = frame->Forward({52.5, 13.4, 45.0});
  EXPECT_NEAR(up.x(), 0.0, 1e-9);
  EXPECT_NEAR(up.y(), 0.0, 1e-9);
  EXPECT_NEAR(up.z(), 10.0, 1e-9);
}

TEST(EnuFrameTest, ForwardAndReverseRoundTripToASubMillimetre) {
  auto frame = EnuFrame::At({52.51, 13.37, 40.0});
  ASSERT_TRUE(frame.ok());
  for (const Eigen::Vector3d& enu : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(123.456, -78.9, 12.3),
                                    Eigen::Vector3d(-2000.0, 1500.0, -30.0)}) {
    const Eigen::Vector3d back = frame->Forward(frame->Reverse(enu));
    EXPECT_LT((back - enu).norm(), 1e-6) << enu.transpose();
  }
}

TEST(EnuFrameTest, CentroidOfSymmetricPositionsIsTheirCentre) {
  auto centre = EnuFrame::At({48.1, 11.5, 520.0});
  ASSERT_TRUE(centre.ok());
  std::vector<GeodeticPoint> ring;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * kPi * i / 8.0;
    ring.push_back(centre->Reverse(Eigen::Vector3d(30.0 * std::cos(a), 30.0 * std::sin(a), 0.0)));
  }
  auto frame = EnuFrame::AroundCentroid(ring);
  ASSERT_TRUE(frame.ok());
  // The ECEF mean of a ring on the tangent plane lies on it, 0 m up: only
  // the ellipsoid's fall-away (30^2 / 2R ~ 0.07 mm) separates them.
  const Eigen::Vector3d origin_in_centre = centre->Forward(frame->origin());
  EXPECT_LT(origin_in_centre.head<2>().norm(), 1e-6);
  EXPECT_NEAR(origin_in_centre.z(), 0.0, 1e-3);
  for (const GeodeticPoint& p : ring) EXPECT_NEAR(frame->Forward(p).head<2>().norm(), 30.0, 1e-3);
}

TEST(EnuFrameTest, CrsTextNamesTheOrigin) {
  auto frame = EnuFrame::At({52.5, -13.25, 35.5});
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(frame->CrsText(), "ENU:52.5000000000,-13.2500000000,35.5000");
}

TEST(EnuFrameTest, BadPositionsAreInvalidArguments) {
  EXPECT_EQ(EnuFrame::At({91.0, 0.0, 0.0}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(EnuFrame::At({0.0, 181.0, 0.0}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(EnuFrame::At({std::nan(""), 0.0, 0.0}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(EnuFrame::At({0.0, 0.0, 1e7}).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(EnuFrame::AroundCentroid({}).error().code, ErrorCode::kInvalidArgument);
  const std::vector<GeodeticPoint> one_bad = {{52.0, 13.0, 0.0}, {52.0, INFINITY, 0.0}};
  auto bad = EnuFrame::AroundCentroid(one_bad);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("GPS position 1"), std::string::npos) << bad.error().message;
}

TEST(EnuFrameTest, ExifWithoutAltitudeIsNoPosition) {
  image::GpsPosition gps{52.0, 13.0, std::nullopt};
  EXPECT_FALSE(GeodeticFromExif(gps).has_value());
  gps.altitude_m = -3.5;
  ASSERT_TRUE(GeodeticFromExif(gps).has_value());
  EXPECT_EQ(GeodeticFromExif(gps)->height_m, -3.5);
}

}  // namespace
}  // namespace asbuilt::reconstruction
