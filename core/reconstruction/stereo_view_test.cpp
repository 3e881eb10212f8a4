#include "core/reconstruction/stereo_view.h"

#include <gtest/gtest.h>

#include "core/reconstruction/camera_projection.h"
#include "core/reconstruction/stereo_test_scene.h"

namespace asbuilt::reconstruction {
namespace {

// The plane photographed through a barrel-distorted SIMPLE_RADIAL lens:
// each distorted pixel shows what the pinhole ray through its undistorted
// position sees.
RgbImage Distorted(const StereoView& pinhole, double k) {
  RgbImage out;
  out.width = pinhole.width, out.height = pinhole.height;
  out.pixels.resize(pinhole.color.pixels.size());
  testing::TexturedPlane plane;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      // Invert u (1 + k r^2) = d by fixed-point iteration.
      const double du = (x + 0.5 - pinhole.cx) / pinhole.fx, dv = (y + 0.5 - pinhole.cy) / pinhole.fy;
      double u = du, v = dv;
      for (int it = 0; it < 20; ++it) {
        const double f = 1.0 + k * (u * u + v * v);
        u = du / f, v = dv / f;
      }
      Eigen::Vector3d hit;
      const Eigen::Vector3d dir = pinhole.rotation.transpose() * Eigen::Vector3d(u, v, 1.0);
      const double value = plane.Hit(pinhole.Center(), dir, hit) ? plane.Texture(hit) : 0.0;
      uint8_t* p = out.pixels.data() + 3 * (static_cast<size_t>(y) * out.width + x);
      p[0] = p[1] = p[2] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(value, 0.0, 1.0)));
    }
  }
  return out;
}

TEST(StereoViewTest, UndistortionRecoversThePinholeImage) {
  const testing::TexturedPlane plane;
  const StereoView truth = testing::RenderPlaneView(plane, 1, {0, 0, 10}, {0, 0, 0}, 320, 240, 300.0);
  ColmapCamera camera;
  camera.id = 1;
  camera.model_id = static_cast<int32_t>(CameraModelId::kSimpleRadial);
  camera.width = 320, camera.height = 240;
  camera.params = {300.0, 160.0, 120.0, -0.08};
  ColmapImage image;
  image.id = 1;
  image.rotation = Eigen::Quaterniond(truth.rotation);
  image.translation = truth.translation;
  auto view = UndistortView(camera, image, Distorted(truth, -0.08), 320);
  ASSERT_TRUE(view.ok()) << view.error().ToString();
  EXPECT_EQ(view->width, 320);
  double error = 0.0, distorted_error = 0.0;
  const RgbImage raw = Distorted(truth, -0.08);
  int n = 0;
  for (int y = 20; y < 220; ++y) {
    for (int x = 20; x < 300; ++x) {
      error += std::abs(view->gray.At(x, y) - truth.gray.At(x, y));
      distorted_error += std::abs(raw.At(x, y)[0] / 255.0 - truth.gray.At(x, y));
      ++n;
    }
  }
  EXPECT_LT(error / n, 0.01);                // resampling blur only
  EXPECT_GT(distorted_error / n, 4 * error / n);  // the lens did move the texture
  EXPECT_LT((view->Center() - truth.Center()).norm(), 1e-9);
}

TEST(StereoViewTest, ShrinksToTheWorkingSizeAndScalesIntrinsics) {
  const testing::TexturedPlane plane;
  const StereoView truth = testing::RenderPlaneView(plane, 1, {0, 0, 10}, {0, 0, 0}, 320, 240, 300.0);
  ColmapCamera camera;
  camera.model_id = static_cast<int32_t>(CameraModelId::kPinhole);
  camera.width = 640, camera.height = 480;  // the photo; decoded at half size
  camera.params = {600.0, 600.0, 320.0, 240.0};
  auto view = UndistortView(camera, ColmapImage{}, truth.color, 160);
  ASSERT_TRUE(view.ok());
  EXPECT_EQ(view->width, 160);
  EXPECT_EQ(view->height, 120);
  EXPECT_DOUBLE_EQ(view->fx, 150.0);
  EXPECT_DOUBLE_EQ(view->cx, 80.0);
  EXPECT_EQ(UndistortView(camera, ColmapImage{}, truth.color, 8).error().code, ErrorCode::kInvalidArgument);
  camera.height = 640;  // the aspect does not match the photo
  EXPECT_EQ(UndistortView(camera, ColmapImage{}, truth.color, 160).error().code, ErrorCode::kInvalidArgument);
  camera.model_id = static_cast<int32_t>(CameraModelId::kOpenCvFisheye);
  camera.params.resize(8);
  EXPECT_EQ(UndistortView(camera, ColmapImage{}, truth.color, 160).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::reconstruction
