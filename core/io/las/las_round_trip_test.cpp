// LAS -> cloud -> LAS round trips for every point format and version.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/io/base/file_reader.h"
#include "core/io/las/las_fields.h"
#include "core/io/las/las_format.h"
#include "core/io/las/las_header.h"
#include "core/io/las/las_point_decoder.h"
#include "core/io/las/las_point_layout.h"
#include "core/io/las/las_writer.h"
#include "tests/support/test_support.h"

namespace asbuilt::io::las {
namespace {

using asbuilt::testing::TempDir;
using ::testing::HasSubstr;

const Eigen::Vector3d kUtmOrigin(500000.0, 4000000.0, 100.0);

bool FormatHolds(int format, std::string_view field) {
  const LasPointLayout l = MakePointLayout(format);
  if (field == kGpsTime.name) return l.gps_offset >= 0;
  if (field == kNir.name) return l.nir_offset >= 0;
  if (field == kScannerChannel.name) return l.extended;
  for (const auto& w : kWaveFields) {
    if (field == w.name) return l.wave_offset >= 0;
  }
  return true;
}

// A cloud with every attribute format `format` holds, random within the
// field's range, around kUtmOrigin.
PointCloud MakeCloud(int format, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const bool extended = IsExtendedFormat(format);
  PointCloud cloud(kUtmOrigin);
  for (size_t i = 0; i < n; ++i) {
    cloud.AddGlobal(kUtmOrigin + Eigen::Vector3d(uniform(-60, 60), uniform(-60, 60), uniform(-5, 30)));
  }
  cloud.intensity().resize(n);
  cloud.labels().resize(n);
  for (size_t i = 0; i < n; ++i) {
    cloud.intensity()[i] = static_cast<float>(integer(0, 65535));
    cloud.labels()[i] = integer(0, extended ? 255 : 31);
  }
  const LasPointLayout layout = MakePointLayout(format);
  if (layout.rgb_offset >= 0) {
    cloud.colors().resize(n);
    for (auto& c : cloud.colors()) {
      c = {static_cast<uint16_t>(integer(0, 65535)), static_cast<uint16_t>(integer(0, 65535)),
           static_cast<uint16_t>(integer(0, 65535))};
    }
  }
  for (const auto& spec : kAllRecordFields) {
    if (!FormatHolds(format, spec.name)) continue;
    ScalarField& f = cloud.AddField(std::string(spec.name), spec.type);
    for (size_t i = 0; i < n; ++i) {
      double v = 0;
      if (spec.name == kGpsTime.name) v = uniform(0, 6e5);
      else if (spec.name == kReturnNumber.name || spec.name == kNumberOfReturns.name) v = integer(0, extended ? 15 : 7);
      else if (spec.name == kScanDirectionFlag.name || spec.name == kEdgeOfFlightLine.name) v = integer(0, 1);
      else if (spec.name == kClassificationFlags.name) v = integer(0, extended ? 15 : 7);
      else if (spec.name == kScannerChannel.name) v = integer(0, 3);
      else if (spec.name == kScanAngle.name) v = extended ? static_cast<float>(integer(-30000, 30000) * 0.006) : integer(-90, 90);
      else if (spec.name == kUserData.name || spec.name == kWavePacketIndex.name) v = integer(0, 255);
      else if (spec.name == kPointSourceId.name || spec.name == kNir.name) v = integer(0, 65535);
      else if (spec.name == kWavePacketOffset.name) v = static_cast<double>(integer(0, 1 << 30)) * 1024;
      else if (spec.name == kWavePacketSize.name) v = integer(0, 1 << 30);
      else v = static_cast<float>(uniform(-1000, 1000));
      f.Set(i, v);
    }
  }
  return cloud;
}

void ExpectSameAttributes(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.intensity(), b.intensity());
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.colors(), b.colors());
  for (const auto& f : a.extra_fields()) {
    const ScalarField* g = b.FindField(f.name());
    ASSERT_NE(g, nullptr) << f.name();
    EXPECT_EQ(g->type(), f.type()) << f.name();
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(g->Get(i), f.Get(i)) << f.name() << " point " << i;
    }
  }
}

// |read - written| <= scale/2 from quantization, plus the float rounding of
// the cloud's local offsets (half an ulp of |offset| <= 64 m: 3.8e-6 m).
void ExpectPositionsWithin(const PointCloud& written, const PointCloud& read, double scale) {
  ASSERT_EQ(written.size(), read.size());
  const double bound = scale / 2 + 3.9e-6 + 1e-9;
  for (size_t i = 0; i < written.size(); ++i) {
    const Eigen::Vector3d d = read.GlobalPosition(i) - written.GlobalPosition(i);
    ASSERT_LE(d.cwiseAbs().maxCoeff(), bound) << "point " << i;
  }
}

struct FormatVersion {
  int format;
  int minor;
};

class LasRoundTrip : public ::testing::TestWithParam<FormatVersion> {};

TEST_P(LasRoundTrip, KeepsPositionsToTheScaleAndEveryAttribute) {
  const auto [format, minor] = GetParam();
  TempDir dir;
  const std::string path = dir.File("f.las");
  const PointCloud cloud = MakeCloud(format, 500, 17 + format);
  LasWritePlan plan;
  plan.point_format = format;
  plan.minor_version = minor;
  plan.scale = {0.001, 0.001, 0.001};
  plan.offset = {kUtmOrigin.x(), kUtmOrigin.y(), kUtmOrigin.z()};
  ASSERT_TRUE(WriteLasWithPlan(path, cloud, plan).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->report.format,
            "las 1." + std::to_string(minor) + " point format " + std::to_string(format));
  EXPECT_EQ(read->report.points_read, 500u);
  EXPECT_TRUE(read->report.warnings.empty()) << read->report.warnings.front();
  EXPECT_TRUE(read->cloud.Validate().ok());
  ExpectPositionsWithin(cloud, read->cloud, 0.001);
  ExpectSameAttributes(cloud, read->cloud);
  // Nothing appears that the format does not hold.
  EXPECT_EQ(read->cloud.extra_fields().size(), cloud.extra_fields().size());

  // A second round trip through the automatic plan is bit-identical.
  const std::string again = dir.File("g.las");
  WriteOptions options;
  options.las_scale = 0.001;
  options.las_minor_version = IsExtendedFormat(format) ? 4 : 0;
  ASSERT_TRUE(WriteLas(again, read->cloud, options).ok());
  auto reread = ReadLas(again);
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  EXPECT_EQ(reread->report.format.substr(reread->report.format.size() - 1),
            std::to_string(format % 10));
  ExpectSameAttributes(read->cloud, reread->cloud);
  for (size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(reread->cloud.GlobalPosition(i), read->cloud.GlobalPosition(i)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryFormatAndVersion, LasRoundTrip,
    ::testing::Values(FormatVersion{0, 2}, FormatVersion{1, 2}, FormatVersion{2, 2},
                      FormatVersion{3, 2}, FormatVersion{0, 3}, FormatVersion{1, 3},
                      FormatVersion{2, 3}, FormatVersion{3, 3}, FormatVersion{4, 3},
                      FormatVersion{5, 3}, FormatVersion{0, 4}, FormatVersion{1, 4},
                      FormatVersion{2, 4}, FormatVersion{3, 4}, FormatVersion{4, 4},
                      FormatVersion{5, 4}, FormatVersion{6, 4}, FormatVersion{7, 4},
                      FormatVersion{8, 4}, FormatVersion{9, 4}, FormatVersion{10, 4},
                      FormatVersion{0, 0}, FormatVersion{1, 1}),
    [](const auto& info) {
      return "Format" + std::to_string(info.param.format) + "Las1" + std::to_string(info.param.minor);
    });

// The brief's bound, at the file level: each stored coordinate decodes to
// within scale/2 of the written global double, at x = 500000, y = 4000000.
TEST(LasRoundTripPrecision, StoredCoordinatesAreWithinHalfAScaleStep) {
  TempDir dir;
  const std::string path = dir.File("p.las");
  for (double scale : {0.0001, 0.001, 0.01}) {
    const PointCloud cloud = MakeCloud(1, 300, 5);
    WriteOptions options;
    options.las_scale = scale;
    ASSERT_TRUE(WriteLas(path, cloud, options).ok());
    auto reader = FileReader::Open(path);
    ASSERT_TRUE(reader.ok());
    std::vector<uint8_t> bytes((*reader)->size());
    ASSERT_TRUE((*reader)->Read(bytes.data(), bytes.size()));
    std::vector<std::string> warnings;
    auto h = ParseLasHeader(bytes, bytes.size(), path, warnings);
    ASSERT_TRUE(h.ok());
    EXPECT_EQ(h->scale[0], scale);
    PointCloud sink;
    std::vector<std::string> kept;
    const LasPointLayout layout = MakePointLayout(h->point_format(), h->record_length);
    LasPointDecoder decoder(layout, {}, h->scale, h->offset, sink, cloud.size(), kept, warnings);
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p =
          decoder.Position(bytes.data() + h->offset_to_point_data + i * h->record_length);
      ASSERT_LE((p - cloud.GlobalPosition(i)).cwiseAbs().maxCoeff(), scale / 2 + 1e-9) << i;
    }
  }
}

TEST(LasRoundTripPrecision, AutomaticScaleIsTheFinestThatFits) {
  TempDir dir;
  const std::string path = dir.File("auto.las");
  const PointCloud cloud = MakeCloud(0, 50, 9);
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->report.format, "las 1.2 point format 0");
  ExpectPositionsWithin(cloud, read->cloud, 0.0001);
  // The origin stays near the data: global coordinates keep sub-mm.
  EXPECT_LT((read->cloud.origin() - kUtmOrigin).norm(), 200.0);
}

TEST(LasRoundTripChannels, NormalsCurvatureObjectIdsAndExtraFieldsComeBack) {
  TempDir dir;
  const std::string path = dir.File("extra.las");
  PointCloud cloud = MakeCloud(7, 100, 3);
  cloud.normals().resize(cloud.size());
  cloud.curvature().resize(cloud.size());
  cloud.object_ids().resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    cloud.normals()[i] = Eigen::Vector3f(0.6f, -0.8f, static_cast<float>(i) * 1e-3f);
    cloud.curvature()[i] = static_cast<float>(i) * 0.25f;
    cloud.object_ids()[i] = static_cast<int32_t>(i) - 50;
  }
  auto& deviation = cloud.AddField("deviation_mm", ScalarType::kFloat64);
  auto& tag = cloud.AddField("tag", ScalarType::kInt16);
  for (size_t i = 0; i < cloud.size(); ++i) {
    deviation.Set(i, 0.1 * static_cast<double>(i) - 3.3);
    tag.Set(i, -static_cast<double>(i));
  }
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->report.format, "las 1.4 point format 7");
  EXPECT_EQ(read->cloud.normals(), cloud.normals());
  EXPECT_EQ(read->cloud.curvature(), cloud.curvature());
  EXPECT_EQ(read->cloud.object_ids(), cloud.object_ids());
  ExpectSameAttributes(cloud, read->cloud);
  EXPECT_THAT(read->report.kept_fields, ::testing::Contains("deviation_mm"));
}

TEST(LasRoundTripChannels, IntensityIsRoundedAndClamped) {
  TempDir dir;
  const std::string path = dir.File("i.las");
  PointCloud cloud;
  for (int i = 0; i < 5; ++i) cloud.AddGlobal(Eigen::Vector3d(i, 0, 0));
  cloud.intensity() = {-5.0f, 0.4f, 1.6f, 70000.0f, std::nanf("")};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->cloud.intensity(), (std::vector<float>{0, 0, 2, 65535, 0}));
}

TEST(LasRoundTripCrs, EpsgAndUnitsTravelAsGeoKeys) {
  TempDir dir;
  const std::string path = dir.File("crs.las");
  PointCloud cloud = MakeCloud(1, 10, 1);
  cloud.coordinate_system() = {"EPSG:32633", LengthUnit::kMetre};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->cloud.coordinate_system().crs, "EPSG:32633");
  EXPECT_EQ(read->cloud.coordinate_system().unit, LengthUnit::kMetre);
  cloud.coordinate_system() = {"EPSG:2263", LengthUnit::kUsSurveyFoot};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  read = ReadLas(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->cloud.coordinate_system().crs, "EPSG:2263");
  EXPECT_EQ(read->cloud.coordinate_system().unit, LengthUnit::kUsSurveyFoot);
  cloud.coordinate_system() = {"EPSG:4326", LengthUnit::kUnknown};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  read = ReadLas(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->cloud.coordinate_system().crs, "EPSG:4326");
  cloud.coordinate_system() = {"EPSG:900913", LengthUnit::kMetre};
  const Status s = WriteLas(path, cloud);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(s.error().message, HasSubstr("WKT"));
}

TEST(LasRoundTripCrs, WktTravelsWithTheWktBitInLas14) {
  TempDir dir;
  const std::string path = dir.File("wkt.las");
  const std::string wkt =
      "PROJCS[\"NAD83 / New York Long Island (ftUS)\",GEOGCS[\"NAD83\",UNIT[\"degree\",0.0174532925199433]],"
      "PROJECTION[\"Lambert_Conformal_Conic_2SP\"],UNIT[\"US survey foot\",0.304800609601219],"
      "AUTHORITY[\"EPSG\",\"2263\"]]";
  for (int minor : {2, 4}) {
    PointCloud cloud = MakeCloud(minor == 4 ? 6 : 0, 10, 2);
    cloud.coordinate_system() = {wkt, LengthUnit::kUsSurveyFoot};
    WriteOptions options;
    options.las_minor_version = minor;
    ASSERT_TRUE(WriteLas(path, cloud, options).ok());
    auto read = ReadLas(path);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->cloud.coordinate_system().crs, wkt);
    EXPECT_EQ(read->cloud.coordinate_system().unit, LengthUnit::kUsSurveyFoot);
    const std::string bytes = asbuilt::testing::ReadFile(path);
    const uint16_t encoding = static_cast<uint8_t>(bytes[6]) | (static_cast<uint8_t>(bytes[7]) << 8);
    EXPECT_EQ((encoding & kWktBit) != 0, minor == 4);
  }
}

TEST(LasRoundTripCrs, FramesLasCannotNameTravelInAsBuiltsVlr) {
  TempDir dir;
  const std::string path = dir.File("enu.las");
  PointCloud cloud = MakeCloud(0, 10, 2);
  cloud.coordinate_system() = {"ENU:52.5,13.4,34.0", LengthUnit::kMetre};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  auto read = ReadLas(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->cloud.coordinate_system().crs, "ENU:52.5,13.4,34.0");
  cloud.coordinate_system() = {"", LengthUnit::kFoot};
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  read = ReadLas(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->cloud.coordinate_system().crs, "");
  EXPECT_EQ(read->cloud.coordinate_system().unit, LengthUnit::kFoot);
}

TEST(LasWriter, RefusesEmptyCloudsAndImpossibleVersions) {
  TempDir dir;
  const std::string path = dir.File("bad.las");
  Status s = WriteLas(path, PointCloud());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(s.error().message, HasSubstr("bad.las"));
  PointCloud cloud = MakeCloud(6, 10, 4);
  cloud.labels()[3] = 200;
  WriteOptions options;
  options.las_minor_version = 2;
  s = WriteLas(path, cloud, options);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("class labels above 31"));
  EXPECT_FALSE(std::filesystem::exists(path));
  LasWritePlan plan;
  plan.point_format = 6;
  plan.minor_version = 2;
  s = WriteLasWithPlan(path, cloud, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("does not define point format 6"));
}

TEST(LasWriter, RefusesNonFinitePointsAndBadScales) {
  TempDir dir;
  const std::string path = dir.File("nan.las");
  PointCloud cloud = MakeCloud(0, 10, 4);
  WriteOptions options;
  options.las_scale = -1.0;
  Status s = WriteLas(path, cloud, options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(s.error().message, HasSubstr("nan.las"));
  EXPECT_THAT(s.error().message, HasSubstr("las_scale"));
  cloud.positions()[2].x() = std::numeric_limits<float>::quiet_NaN();
  s = WriteLas(path, cloud);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(LasWriter, WritesReturnCountsAndExactBounds) {
  TempDir dir;
  const std::string path = dir.File("counts.las");
  PointCloud cloud = MakeCloud(1, 200, 8);
  ASSERT_TRUE(WriteLas(path, cloud).ok());
  const std::string bytes = asbuilt::testing::ReadFile(path);
  std::vector<std::string> warnings;
  auto h = ParseLasHeader({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()},
                          bytes.size(), path, warnings);
  ASSERT_TRUE(h.ok());
  const ScalarField* rn = cloud.FindField("return_number");
  std::array<uint32_t, 5> expected{};
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int r = static_cast<int>(rn->Get(i));
    if (r >= 1 && r <= 5) ++expected[r - 1];
  }
  EXPECT_EQ(h->legacy_points_by_return, expected);
  EXPECT_EQ(h->legacy_point_count, 200u);
  const Bounds3d b = cloud.GlobalBounds();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(h->min[a], b.min[a], h->scale[a] / 2 + 1e-6);
    EXPECT_NEAR(h->max[a], b.max[a], h->scale[a] / 2 + 1e-6);
  }
}

TEST(LasWriter, CancelledWriteLeavesNoFile) {
  TempDir dir;
  const std::string path = dir.File("cancel.las");
  WriteOptions options;
  options.progress = Progress([](std::string_view, double) { return false; });
  const Status s = WriteLas(path, MakeCloud(0, 10, 1), options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kCancelled);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace asbuilt::io::las
