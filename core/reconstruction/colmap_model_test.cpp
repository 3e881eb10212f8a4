#include "core/reconstruction/colmap_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/reconstruction/synthetic_model_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

using asbuilt::testing::TempDir;

void ExpectSameModel(const ColmapModel& a, const ColmapModel& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  ASSERT_EQ(a.images.size(), b.images.size());
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, c] : a.cameras) {
    const ColmapCamera& d = b.cameras.at(id);
    EXPECT_EQ(c.model_id, d.model_id);
    EXPECT_EQ(c.width, d.width);
    EXPECT_EQ(c.params, d.params);
  }
  for (const auto& [id, i] : a.images) {
    const ColmapImage& j = b.images.at(id);
    EXPECT_EQ(i.name, j.name);
    EXPECT_EQ(i.rotation.coeffs(), j.rotation.coeffs());
    EXPECT_EQ(i.translation, j.translation);
    ASSERT_EQ(i.observations.size(), j.observations.size());
    for (size_t k = 0; k < i.observations.size(); ++k) {
      EXPECT_EQ(i.observations[k].xy, j.observations[k].xy);
      EXPECT_EQ(i.observations[k].point3d_id, j.observations[k].point3d_id);
    }
  }
  for (const auto& [id, p] : a.points) {
    const ColmapPoint3d& q = b.points.at(id);
    EXPECT_EQ(p.xyz, q.xyz);
    EXPECT_EQ(p.rgb[0], q.rgb[0]);
    ASSERT_EQ(p.track.size(), q.track.size());
    EXPECT_EQ(p.track.back().image_id, q.track.back().image_id);
    EXPECT_EQ(p.track.back().point2d_index, q.track.back().point2d_index);
  }
}

TEST(ColmapModelTest, BinaryFilesRoundTripExactly) {
  TempDir dir;
  ColmapModel model = testing::SyntheticFlight(0.3);
  model.images.begin()->second.observations.push_back({Eigen::Vector2d(1.5, 2.5), kInvalidPoint3dId});
  ASSERT_TRUE(WriteColmapModel(model, dir.path()).ok());
  auto read = ReadColmapModel(dir.path());
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ExpectSameModel(model, *read);
  EXPECT_EQ(read->images.begin()->second.observations.back().point3d_id, kInvalidPoint3dId);
}

TEST(ColmapModelTest, CameraCentreIsMinusRTransposeT) {
  const ColmapImage image = testing::NadirImage(1, Eigen::Vector3d(3.0, -2.0, 20.0));
  EXPECT_LT((image.Center() - Eigen::Vector3d(3.0, -2.0, 20.0)).norm(), 1e-12);
}

TEST(ColmapModelTest, ModelTablesMatchColmap) {
  EXPECT_EQ(CameraModelParamCount(2), 4u);   // SIMPLE_RADIAL f cx cy k
  EXPECT_EQ(CameraModelParamCount(4), 8u);   // OPENCV
  EXPECT_EQ(CameraModelParamCount(10), 12u);
  EXPECT_EQ(CameraModelParamCount(11), 0u);
  EXPECT_EQ(CameraModelParamCount(-1), 0u);
  EXPECT_EQ(CameraModelName(1), "PINHOLE");
  EXPECT_EQ(CameraModelName(99), "");
}

TEST(ColmapModelTest, MeanReprojectionErrorIsTrackWeighted) {
  ColmapModel model;
  ColmapPoint3d a, b;
  a.error = 1.0, a.track.resize(3);
  b.error = 3.0, b.track.resize(1);
  model.points[1] = a;
  model.points[2] = b;
  EXPECT_DOUBLE_EQ(model.MeanReprojectionError(), 1.5);
  EXPECT_EQ(model.ObservationCount(), 4u);
  EXPECT_EQ(ColmapModel{}.MeanReprojectionError(), 0.0);
}

std::string Bytes(const std::filesystem::path& p) { return asbuilt::testing::ReadFile(p.string()); }

TEST(ColmapModelTest, TruncatedAndCorruptFilesNameFileAndByte) {
  TempDir dir;
  const ColmapModel model = testing::SyntheticFlight(0.0);
  ASSERT_TRUE(WriteColmapModel(model, dir.path()).ok());
  const std::string images = Bytes(dir.path() / "images.bin");
  for (size_t cut : {size_t{3}, size_t{40}, images.size() / 2, images.size() - 1}) {
    asbuilt::testing::WriteFile((dir.path() / "images.bin").string(), images.substr(0, cut));
    auto read = ReadColmapModel(dir.path());
    ASSERT_FALSE(read.ok()) << cut;
    EXPECT_EQ(read.error().code, ErrorCode::kInvalidData);
    EXPECT_NE(read.error().message.find("images.bin: byte "), std::string::npos) << read.error().message;
  }
  asbuilt::testing::WriteFile((dir.path() / "images.bin").string(), images + "x");
  EXPECT_NE(ReadColmapModel(dir.path()).error().message.find("data after the last record"), std::string::npos);
  asbuilt::testing::WriteFile((dir.path() / "images.bin").string(), images);

  std::string cameras = Bytes(dir.path() / "cameras.bin");
  cameras[12] = 42;  // model id of the first camera
  asbuilt::testing::WriteFile((dir.path() / "cameras.bin").string(), cameras);
  auto unknown = ReadColmapModel(dir.path());
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("unknown camera model 42"), std::string::npos) << unknown.error().message;

  std::string huge(8, '\xff');  // a count no file can hold
  asbuilt::testing::WriteFile((dir.path() / "cameras.bin").string(), huge);
  EXPECT_NE(ReadColmapModel(dir.path()).error().message.find("exceeds the file"), std::string::npos);

  std::filesystem::remove(dir.path() / "points3D.bin");
  EXPECT_EQ(ReadColmapModel(dir.path()).error().code, ErrorCode::kInvalidData);  // cameras.bin still broken
  ASSERT_TRUE(WriteColmapModel(model, dir.path()).ok());
  std::filesystem::remove(dir.path() / "points3D.bin");
  EXPECT_EQ(ReadColmapModel(dir.path()).error().code, ErrorCode::kNotFound);
}

TEST(ColmapModelTest, ImageOfAnUnknownCameraIsInvalid) {
  TempDir dir;
  ColmapModel model = testing::SyntheticFlight(0.0);
  model.images.begin()->second.camera_id = 9;
  ASSERT_TRUE(WriteColmapModel(model, dir.path()).ok());
  auto read = ReadColmapModel(dir.path());
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("unknown camera 9"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::reconstruction
