#include "core/synth/uav_image_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/synth/flight_plan.h"
#include "core/synth/precast_yard_scene.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

class UavImageRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PrecastYardOptions yard;
    yard.beams = 0;
    yard.bent_caps = 1;
    auto scene = BuildPrecastYard(yard, 5);
    ASSERT_TRUE(scene.ok());
    scene_ = std::make_unique<Scene>(std::move(scene).value());
    for (const SceneObject& o : scene_->objects()) {
      if (o.truth.type == ObjectType::kBentCap) cap_ = o.truth.id;
    }
    ASSERT_GE(cap_, 0);
  }

  PinholeCamera Camera(double k1 = 0.0, int width = 320, int height = 240) const {
    UavCameraOptions o;
    o.width_px = width;
    o.height_px = height;
    o.k1 = k1;
    auto k = IntrinsicsFor(o);
    EXPECT_TRUE(k.ok());
    const Vector3d target = SubjectBounds(*scene_).center();
    const Vector3d centre = target + Vector3d(-9, -7, 8);
    auto look = LookAt(centre, target);
    EXPECT_TRUE(look.ok());
    return {*k, PoseFromYawPitchRoll(centre, look->yaw_deg, look->pitch_deg)};
  }

  static UavRenderOptions Options(int spp = 1) {
    UavRenderOptions o;
    o.samples_per_pixel = spp;
    o.depth_and_ids = true;
    o.threads = 2;
    return o;
  }

  // Points on the visible faces of the cap: the centres of its faces that
  // face the camera and are not on the ground.
  std::vector<Vector3d> VisibleFacePoints(const PinholeCamera& camera) const {
    std::vector<Vector3d> points;
    for (const FaceTruth& f : scene_->object(cap_).truth.faces) {
      if (f.on_ground || f.vertices.empty()) continue;
      Vector3d c = Vector3d::Zero();
      for (const Vector3d& v : f.vertices) c += v;
      c /= static_cast<double>(f.vertices.size());
      if (f.normal.dot(camera.pose.Centre() - c) <= 0.2 * (camera.pose.Centre() - c).norm()) continue;
      Ray ray{camera.pose.Centre(), (c - camera.pose.Centre()).normalized()};
      const auto hit = scene_->Intersect(ray);
      if (hit && hit->object_id == cap_ && std::abs(hit->t - (c - camera.pose.Centre()).norm()) < 1e-6) {
        points.push_back(c);
      }
    }
    return points;
  }

  std::unique_ptr<Scene> scene_;
  int32_t cap_ = -1;
};

double Luminance(const RenderedImage& image, size_t pixel) {
  return 0.299 * image.rgb[3 * pixel] + 0.587 * image.rgb[3 * pixel + 1] + 0.114 * image.rgb[3 * pixel + 2];
}

TEST_F(UavImageRendererTest, KnownPointsLandOnTheirPixelsWithAndWithoutDistortion) {
  for (const double k1 : {0.0, -0.12}) {
    const PinholeCamera camera = Camera(k1);
    auto image = RenderUavImage(*scene_, camera, Options(), 1);
    ASSERT_TRUE(image.ok()) << image.error().ToString();
    const std::vector<Vector3d> points = VisibleFacePoints(camera);
    ASSERT_GE(points.size(), 2u);
    for (const Vector3d& p : points) {
      const auto uv = camera.Project(p);
      ASSERT_TRUE(uv && camera.InImage(*uv));
      const size_t pixel = static_cast<size_t>(std::floor(uv->y())) * camera.intrinsics.width +
                           static_cast<size_t>(std::floor(uv->x()));
      EXPECT_EQ(image->object_ids[pixel], cap_) << "k1 " << k1;
      // Within half a pixel the depth changes by at most the pixel's
      // footprint (depth / fx) times the slope of an oblique face (< 5).
      const double z = (camera.pose.R * p + camera.pose.t).z();
      EXPECT_NEAR(image->depth[pixel], z, 5.0 * z / camera.intrinsics.fx) << "k1 " << k1;
    }
  }
}

struct ClassStats {
  double mean[2] = {0, 0}, sigma[2] = {0, 0}, gradient[2] = {0, 0};
  int count[2] = {0, 0};
};

// Luminance statistics of the cap (0) and the ground (1), away from edges:
// spread and mean absolute difference to the right-hand neighbour.
ClassStats Stats(const RenderedImage& image, int32_t cap) {
  ClassStats out;
  const int w = image.width, h = image.height;
  double sum[2] = {0, 0}, sum2[2] = {0, 0};
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col + 1 < w; ++col) {
      const size_t pixel = static_cast<size_t>(row) * w + col;
      const int32_t id = image.object_ids[pixel];
      if (id != image.object_ids[pixel + 1]) continue;  // not across an edge
      const int c = id == cap ? 0 : (id == 0 || id == kNoObject) ? 1 : -1;
      if (c < 0) continue;
      const double l = Luminance(image, pixel);
      sum[c] += l;
      sum2[c] += l * l;
      out.gradient[c] += std::abs(Luminance(image, pixel + 1) - l);
      ++out.count[c];
    }
  }
  for (int c = 0; c < 2; ++c) {
    if (out.count[c] == 0) continue;
    out.mean[c] = sum[c] / out.count[c];
    out.sigma[c] = std::sqrt(std::max(0.0, sum2[c] / out.count[c] - out.mean[c] * out.mean[c]));
    out.gradient[c] /= out.count[c];
  }
  return out;
}

TEST_F(UavImageRendererTest, ImageIsNotBlankAndTheConcreteAndGroundAreTextured) {
  auto image = RenderUavImage(*scene_, Camera(), Options(4), 1);
  ASSERT_TRUE(image.ok());
  const ClassStats s = Stats(*image, cap_);
  ASSERT_GT(s.count[0], 2000);  // the cap covers a good part of the image
  ASSERT_GT(s.count[1], 10000);
  for (int c = 0; c < 2; ++c) {
    EXPECT_GT(s.mean[c], 40.0) << c;   // neither black
    EXPECT_LT(s.mean[c], 230.0) << c;  // nor burnt out
    EXPECT_GT(s.sigma[c], 8.0) << c;   // texture, not a flat colour
    EXPECT_GT(s.gradient[c], 2.0) << c;  // detail at the pixel scale
  }
}

TEST_F(UavImageRendererTest, TextureContrastScalesTheDetail) {
  UavRenderOptions flat = Options(4), weak = Options(4);
  flat.texture_contrast = 0.0;
  flat.shadows = false;
  weak.texture_contrast = 0.3;
  auto a = RenderUavImage(*scene_, Camera(), flat, 1);
  auto b = RenderUavImage(*scene_, Camera(), weak, 1);
  auto c = RenderUavImage(*scene_, Camera(), Options(4), 1);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  const ClassStats sa = Stats(*a, cap_), sb = Stats(*b, cap_), sc = Stats(*c, cap_);
  // Flat colour without shadows: the ground (one plane, one sun angle) is nearly uniform.
  EXPECT_LT(sa.gradient[1], 0.6);
  // The cap keeps the steps between its faces and the rebar shadows; its texture adds to them.
  EXPECT_LT(sa.gradient[0], sb.gradient[0]);
  EXPECT_LT(sb.gradient[0], sc.gradient[0]);
  EXPECT_LT(sb.gradient[1], 0.6 * sc.gradient[1]);
}

TEST_F(UavImageRendererTest, DeterministicAndIndependentOfThreads) {
  UavRenderOptions one = Options(4), two = Options(4);
  one.threads = 1;
  two.threads = 2;
  auto a = RenderUavImage(*scene_, Camera(), one, 9);
  auto b = RenderUavImage(*scene_, Camera(), two, 9);
  auto c = RenderUavImage(*scene_, Camera(), two, 10);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->rgb, b->rgb);
  EXPECT_NE(a->rgb, c->rgb);  // the seed changes the texture
}

TEST_F(UavImageRendererTest, BadOptionsAndScenesAreRefused) {
  UavRenderOptions o = Options();
  o.samples_per_pixel = 3;
  auto r = RenderUavImage(*scene_, Camera(), o, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("samples_per_pixel"), std::string::npos);
  o = Options();
  o.sun_direction = Vector3d(0, 0, -1);
  EXPECT_NE(RenderUavImage(*scene_, Camera(), o, 1).error().message.find("sun_direction"), std::string::npos);
  PinholeCamera bad = Camera();
  bad.pose.t.x() = std::nan("");
  EXPECT_EQ(RenderUavImage(*scene_, bad, Options(), 1).error().code, ErrorCode::kInvalidArgument);
  Scene unfinished("empty", 1, Vector3d::Zero());
  EXPECT_EQ(RenderUavImage(unfinished, Camera(), Options(), 1).error().code, ErrorCode::kFailedPrecondition);
  const Progress cancel([](std::string_view, double) { return false; });
  EXPECT_EQ(RenderUavImage(*scene_, Camera(), Options(), 1, cancel).error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::synth
