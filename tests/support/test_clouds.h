// Test-only helpers shared by the PLY and PCD tests (header-only, so not part
// of the library): a georeferenced cloud with every channel and a few extra
// fields of different types, and comparisons with explicit error bounds.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/cloud/point_cloud.h"

namespace asbuilt::io::testing {

// n points around (x0, y0, z0), spread over ~100 m, with normals, colours
// (16-bit unless eight_bit), intensity, curvature, labels (some -1), object
// ids and extra fields uint8 "alpha", float32 "quality", float64 "gps_time",
// int16 "ring", uint32 "flags".
inline PointCloud MakeTestCloud(size_t n, double x0 = 500000.0, double y0 = 4000000.0,
                                double z0 = 100.0, bool eight_bit = false) {
  PointCloud cloud;
  cloud.SetOrigin(Eigen::Vector3d(std::round(x0 / 100) * 100, std::round(y0 / 100) * 100, 0));
  cloud.AddField("alpha", ScalarType::kUInt8);
  cloud.AddField("quality", ScalarType::kFloat32);
  cloud.AddField("gps_time", ScalarType::kFloat64);
  cloud.AddField("ring", ScalarType::kInt16);
  cloud.AddField("flags", ScalarType::kUInt32);
  // References only once the vector of fields has stopped growing.
  auto& alpha = *cloud.FindField("alpha");
  auto& quality = *cloud.FindField("quality");
  auto& gps = *cloud.FindField("gps_time");
  auto& ring = *cloud.FindField("ring");
  auto& flags = *cloud.FindField("flags");
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    cloud.AddGlobal(Eigen::Vector3d(x0 + std::fmod(t * 0.7311, 97.0) + 0.0001 * (i % 10),
                                    y0 + std::fmod(t * 1.3377, 89.0) - 0.0003 * (i % 7),
                                    z0 + std::fmod(t * 0.1234, 13.0)));
    Eigen::Vector3f nrm(std::sin(0.1f * i), std::cos(0.1f * i), 0.5f);
    cloud.normals().push_back(nrm.normalized());
    const auto c = [&](int k) {
      const uint16_t v = static_cast<uint16_t>((i * 2654435761u >> (k * 5)) & 0xFFFF);
      return eight_bit ? static_cast<uint16_t>((v & 0xFF) * 257) : v;
    };
    cloud.colors().push_back({c(0), c(1), c(2)});
    cloud.intensity().push_back(static_cast<float>(i % 4096) * 0.25f);
    cloud.curvature().push_back(static_cast<float>(i % 100) * 1e-3f);
    cloud.labels().push_back(i % 5 == 0 ? -1 : static_cast<int32_t>(i % 17));
    cloud.object_ids().push_back(i % 3 == 0 ? -1 : static_cast<int32_t>(i / 3));
    alpha.Push(static_cast<double>(i % 256));
    quality.Push(0.1 * t);
    gps.Push(1.7e9 + t * 1e-6);
    ring.Push(static_cast<double>(static_cast<int>(i % 64) - 32));
    flags.Push(static_cast<double>(4000000000u - i));
  }
  cloud.coordinate_system().crs = "EPSG:32633";
  cloud.coordinate_system().unit = LengthUnit::kMetre;
  return cloud;
}

// Global positions agree within `tolerance` metres.
inline void ExpectPositionsNear(const PointCloud& expected, const PointCloud& actual, double tolerance) {
  ASSERT_EQ(expected.size(), actual.size());
  double worst = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    worst = std::max(worst, (expected.GlobalPosition(i) - actual.GlobalPosition(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, tolerance);
}

// Extra field `name` exists in both with the same type and identical bytes.
inline void ExpectFieldBitExact(const PointCloud& expected, const PointCloud& actual, const std::string& name) {
  const ScalarField* a = expected.FindField(name);
  const ScalarField* b = actual.FindField(name);
  ASSERT_NE(a, nullptr) << name;
  ASSERT_NE(b, nullptr) << name << " missing after the round trip";
  EXPECT_EQ(a->type(), b->type()) << name;
  ASSERT_EQ(a->size(), b->size()) << name;
  for (size_t i = 0; i < a->size(); ++i) {
    ASSERT_EQ(0, std::memcmp(a->RawAt(i), b->RawAt(i), a->element_size())) << name << " at " << i;
  }
}

// `error` is kInvalidData/kUnsupportedFormat and names the file and a byte offset.
inline void ExpectFileError(const Error& error, const std::string& path, ErrorCode code) {
  EXPECT_EQ(error.code, code) << error.message;
  EXPECT_NE(error.message.find(path), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("byte"), std::string::npos) << error.message;
}

}  // namespace asbuilt::io::testing
