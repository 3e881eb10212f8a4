#include "core/synth/tls_scanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "core/synth/cylinder_surface.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/polygon_surface.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/prism_surface.h"
#include "core/synth/scene_test_util.h"
#include "core/synth/sections.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;
using testing::AddSurfaceObject;
using testing::DistanceToObject;

// One coarse scan of the default pipe rack, shared by the tests that only read it.
class PipeRackScan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(std::move(BuildPipeRack({}, 1)).value());
    TlsOptions o;
    o.stations = scene_->default_stations();
    o.horizontal_step_deg = o.vertical_step_deg = 0.5;
    o.part_ids = true;
    o.normals = true;
    scan_ = new ScanResult(std::move(ScanTls(*scene_, o, 7)).value());
  }
  static void TearDownTestSuite() {
    delete scan_;
    delete scene_;
  }
  static Scene* scene_;
  static ScanResult* scan_;
};
Scene* PipeRackScan::scene_ = nullptr;
ScanResult* PipeRackScan::scan_ = nullptr;

TEST_F(PipeRackScan, PointsLieOnTheirObjectWithinTheRangeNoise) {
  const PointCloud& cloud = scan_->cloud;
  ASSERT_GT(cloud.size(), 50000u);
  ASSERT_TRUE(cloud.Validate().ok());
  const double sigma = 0.002;
  size_t inliers = 0, within = 0;
  double worst = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t id = cloud.object_ids()[i];
    if (id == kNoObject) {
      EXPECT_TRUE(IsOutlierLabel(cloud.labels()[i]));
      continue;
    }
    EXPECT_EQ(cloud.labels()[i], Label(scene_->object(id).truth.label()));
    const double d = DistanceToObject(*scene_, id, cloud.positions()[i].cast<double>());
    ++inliers;
    within += d <= 4 * sigma;
    worst = std::max(worst, d);
  }
  EXPECT_GT(static_cast<double>(within), 0.999 * static_cast<double>(inliers));
  EXPECT_LT(worst, 6 * sigma + 1e-3);  // Gaussian tail plus encoder jitter at range
}

TEST_F(PipeRackScan, EveryObjectTypeIsSeenAndCountsAreConsistent) {
  const ScanStats& s = scan_->stats;
  EXPECT_EQ(s.points, scan_->cloud.size());
  EXPECT_EQ(s.rays, s.points + s.no_return + s.grazing_dropped);
  EXPECT_GT(s.mixed_pixels, 0u);
  EXPECT_GT(s.outliers, 0u);
  const SceneTruth truth = TruthFor(*scene_, *scan_);
  for (const auto& o : truth.objects) {
    if (o.type == ObjectType::kPipe || o.type == ObjectType::kElbow || o.type == ObjectType::kFloor ||
        o.type == ObjectType::kWall) {
      EXPECT_GT(o.point_count, 0u) << o.name;
    }
  }
  uint64_t outliers = 0, mixed = 0;
  for (int32_t l : scan_->cloud.labels()) {
    outliers += l == Label(SynthClass::kOutlier);
    mixed += l == Label(SynthClass::kMixedPixel);
  }
  EXPECT_EQ(outliers, s.outliers);
  EXPECT_EQ(mixed, s.mixed_pixels);
  EXPECT_EQ(truth.acquisition->kind, "tls");
  EXPECT_EQ(truth.acquisition->positions.size(), 2u);
}

TEST_F(PipeRackScan, IntensityAndNormalsAreSane) {
  const PointCloud& cloud = scan_->cloud;
  ASSERT_EQ(cloud.intensity().size(), cloud.size());
  ASSERT_EQ(cloud.normals().size(), cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_GE(cloud.intensity()[i], 0.0f);
    ASSERT_LE(cloud.intensity()[i], 1.0f);
    ASSERT_NEAR(cloud.normals()[i].norm(), 1.0f, 1e-5f);
  }
}

// A pipe, a box duct behind it and a floor, seen from one station.
struct OcclusionScene {
  Scene scene{"occlusion", 0, Vector3d::Zero()};
  int32_t pipe = 0, duct = 0, floor = 0;
  OcclusionScene() {
    floor = AddSurfaceObject(scene, ObjectType::kFloor, "floor",
                             std::make_shared<PolygonSurface>(
                                 PolygonSurface::Create({{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}}).value()));
    pipe = AddSurfaceObject(scene, ObjectType::kPipe, "pipe",
                            std::make_shared<CylinderSurface>(
                                CylinderSurface::Create({0, -3, 1}, Vector3d::UnitY(), 0.1, 6).value()),
                            StandardMaterial("painted_steel"));
    // Duct along y, 0.4 x 0.3, x in [1, 1.4], z in [2, 2.3]; section u = -x,
    // v = axis x u = +z, so faces 2..5 are bottom, front (x = 1), top, back.
    duct = AddSurfaceObject(scene, ObjectType::kClutter, "duct",
                            std::make_shared<PrismSurface>(
                                PrismSurface::Create({{-0.2, -0.15}, {0.2, -0.15}, {0.2, 0.15}, {-0.2, 0.15}},
                                                     {1.2, -3, 2.15}, Vector3d::UnitY(), -Vector3d::UnitX(), 6)
                                    .value()));
    scene.Finalize();
  }
};

TEST(TlsScanner, OccludedSidesGetNoPoints) {
  OcclusionScene s;
  TlsOptions o;
  o.stations = {Vector3d(-5, 0, 1.5)};
  o.horizontal_step_deg = o.vertical_step_deg = 0.1;
  o.horizontal_min_deg = -40;
  o.horizontal_max_deg = 40;
  o.vertical_min_deg = -30;
  o.vertical_max_deg = 30;
  o.range_noise_sigma_m = 0.0005;
  o.outlier_fraction = 0;
  o.part_ids = true;
  auto scan = ScanTls(s.scene, o, 3);
  ASSERT_TRUE(scan.ok()) << scan.error().ToString();
  const PointCloud& c = scan->cloud;
  int near_side = 0, far_side = 0, duct_front = 0, duct_back = 0, duct_top = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const Vector3d p = c.positions()[i].cast<double>();
    if (c.object_ids()[i] == s.pipe) {
      // The visible limb from 5 m reaches x = r^2 / 5 = 2 mm past the axis.
      (p.x() > 0.01 ? far_side : near_side)++;
    }
    if (c.object_ids()[i] == s.duct) {
      const int part = testing::PartId(c, i);
      duct_front += part == 3;
      duct_back += part == 5;
      duct_top += part == 4;
    }
  }
  EXPECT_GT(near_side, 100);
  EXPECT_EQ(far_side, 0);
  EXPECT_GT(duct_front, 100);
  EXPECT_EQ(duct_back, 0);
  EXPECT_EQ(duct_top, 0);  // the scanner is below the duct
}

TEST(TlsScanner, MixedPixelsAppearOnlyAtDepthEdgesAndAreLabelled) {
  Scene scene("edges", 0, Vector3d::Zero());
  AddSurfaceObject(scene, ObjectType::kWall, "wall",
                   std::make_shared<PolygonSurface>(
                       PolygonSurface::Create({{10, -5, -5}, {10, 5, -5}, {10, 5, 5}, {10, -5, 5}}).value()));
  AddSurfaceObject(scene, ObjectType::kClutter, "plate",
                   std::make_shared<PrismSurface>(PrismSurface::Create(RectangleSection(0.02, 1.0), {5, 0, -0.5},
                                                                       Vector3d::UnitY(), Vector3d::UnitX(), 1.0)
                                                      .value()));
  scene.Finalize();
  TlsOptions o;
  o.stations = {Vector3d::Zero()};
  o.horizontal_step_deg = o.vertical_step_deg = 0.04;
  o.horizontal_min_deg = -2;
  o.horizontal_max_deg = 14;
  o.vertical_min_deg = -6;
  o.vertical_max_deg = 6;
  o.outlier_fraction = 0;
  auto scan = ScanTls(scene, o, 5);
  ASSERT_TRUE(scan.ok()) << scan.error().ToString();
  const PointCloud& c = scan->cloud;
  int mixed = 0;
  Rng rng(1);
  for (size_t i = 0; i < c.size(); ++i) {
    if (c.labels()[i] != Label(SynthClass::kMixedPixel)) continue;
    ++mixed;
    EXPECT_EQ(c.object_ids()[i], kNoObject);
    const Vector3d p = c.positions()[i].cast<double>();
    const double range = p.norm();
    const Vector3d d = p / range;
    // Re-trace a cone twice the footprint around the beam: both the plate
    // and the wall must be in it, and the mixed range between their ranges.
    const double alpha = 2 * (0.5 * o.beam_exit_diameter_m / 5.0 + 0.5 * o.beam_divergence_rad);
    const Vector3d e1 = AnyPerpendicular(d), e2 = d.cross(e1);
    double near = 1e9, far = 0;
    for (int k = 0; k < 64; ++k) {
      const double a = 2 * std::numbers::pi * rng.Uniform(), r = alpha * std::sqrt(rng.Uniform());
      const Vector3d dir = (d + r * (std::cos(a) * e1 + std::sin(a) * e2)).normalized();
      if (auto hit = scene.Intersect(Ray{Vector3d::Zero(), dir})) {
        near = std::min(near, hit->t);
        far = std::max(far, hit->t);
      }
    }
    EXPECT_GT(far - near, 4.0) << "mixed pixel " << i << " is not at a depth edge";
    EXPECT_GT(range, near + 0.01);
    EXPECT_LT(range, far - 0.01);
  }
  EXPECT_GT(mixed, 10);
  EXPECT_EQ(static_cast<uint64_t>(mixed), scan->stats.mixed_pixels);

  o.mixed_pixels = false;
  auto clean = ScanTls(scene, o, 5);
  ASSERT_TRUE(clean.ok());
  EXPECT_EQ(clean->stats.mixed_pixels, 0u);
}

TEST(TlsScanner, GroundUnderAPrecastComponentGetsNoPoints) {
  auto scene = BuildPrecastYard({}, 2);
  ASSERT_TRUE(scene.ok());
  TlsOptions o;
  o.stations = scene->default_stations();
  o.horizontal_step_deg = o.vertical_step_deg = 0.6;
  o.vertical_max_deg = 30;
  o.part_ids = true;
  auto scan = ScanTls(*scene, o, 9);
  ASSERT_TRUE(scan.ok()) << scan.error().ToString();
  const PointCloud& c = scan->cloud;
  int ground = 0, under = 0, bottoms = 0, component_points = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const int32_t id = c.object_ids()[i];
    if (id == kNoObject) continue;
    const ObjectTruth& t = scene->object(id).truth;
    const Vector3d p = c.positions()[i].cast<double>();
    if (t.type == ObjectType::kGround) {
      ++ground;
      for (const auto& o2 : scene->objects()) {
        for (const auto& f : o2.truth.faces) {
          if (f.on_ground && testing::InsideFootprint(f, p, 0.02)) {
            if (under++ < 3) ADD_FAILURE() << o2.truth.name << " " << p.transpose() << " station " << i;
          }
        }
      }
    }
    if (t.type == ObjectType::kPrecastBeam || t.type == ObjectType::kBentCap) {
      ++component_points;
      bottoms += t.faces[static_cast<size_t>(testing::PartId(c, i))].on_ground;
    }
  }
  EXPECT_GT(ground, 10000);
  EXPECT_GT(component_points, 5000);
  EXPECT_EQ(under, 0);
  EXPECT_EQ(bottoms, 0);
}

TEST(TlsScanner, GrazingReturnsDropOut) {
  Scene scene("floor", 0, Vector3d::Zero());
  AddSurfaceObject(scene, ObjectType::kFloor, "floor",
                   std::make_shared<PolygonSurface>(
                       PolygonSurface::Create({{-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}}).value()));
  scene.Finalize();
  TlsOptions o;
  o.stations = {Vector3d(0, 0, 1.6)};
  o.horizontal_step_deg = 2.0;
  o.vertical_step_deg = 0.2;
  o.vertical_min_deg = -60;
  o.vertical_max_deg = -1;
  o.grazing_dropout_start_deg = 60;
  o.grazing_dropout_full_deg = 70;
  auto scan = ScanTls(scene, o, 1);
  ASSERT_TRUE(scan.ok());
  EXPECT_GT(scan->stats.grazing_dropped, 0u);
  double worst = 0;
  for (size_t i = 0; i < scan->cloud.size(); ++i) {
    if (scan->cloud.object_ids()[i] == kNoObject) continue;
    const Vector3d p = scan->cloud.positions()[i].cast<double>() - o.stations[0];
    worst = std::max(worst, std::acos(std::abs(p.normalized().z())) * 180 / std::numbers::pi);
  }
  EXPECT_LT(worst, 70.05);
  EXPECT_GT(worst, 65.0);
}

TEST(TlsScanner, SameSeedSameCloudWhateverTheThreads) {
  OcclusionScene s;
  TlsOptions o;
  o.stations = {Vector3d(-5, 0, 1.5), Vector3d(-4, 2, 1.2)};
  o.horizontal_step_deg = o.vertical_step_deg = 1.0;
  o.threads = 1;
  auto a = ScanTls(s.scene, o, 42);
  o.threads = 2;
  auto b = ScanTls(s.scene, o, 42);
  auto c = ScanTls(s.scene, o, 43);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->cloud.size(), b->cloud.size());
  EXPECT_EQ(a->cloud.positions(), b->cloud.positions());
  EXPECT_EQ(a->cloud.labels(), b->cloud.labels());
  EXPECT_EQ(a->cloud.intensity(), b->cloud.intensity());
  EXPECT_NE(a->cloud.positions(), c->cloud.positions());
}

TEST(TlsScanner, GeoreferencedOriginKeepsMillimetres) {
  PipeRackOptions geo;
  geo.origin = Vector3d(500000.0, 4000000.0, 100.0);
  auto local_scene = BuildPipeRack({}, 6);
  auto geo_scene = BuildPipeRack(geo, 6);
  ASSERT_TRUE(local_scene.ok() && geo_scene.ok());
  TlsOptions o;
  o.stations = {local_scene->default_stations()[0]};
  o.horizontal_step_deg = o.vertical_step_deg = 1.0;
  auto a = ScanTls(*local_scene, o, 1);
  auto b = ScanTls(*geo_scene, o, 1);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(b->cloud.origin(), geo.origin);
  EXPECT_EQ(a->cloud.positions(), b->cloud.positions());  // the same local frame, bit for bit
  // Global points against the global truth, all in double: within the noise.
  const SceneTruth truth = geo_scene->Truth();
  int checked = 0;
  for (size_t i = 0; i < b->cloud.size(); ++i) {
    const int32_t id = b->cloud.object_ids()[i];
    if (id == kNoObject || !truth.objects[static_cast<size_t>(id)].cylinder) continue;
    const CylinderTruth& cyl = *truth.objects[static_cast<size_t>(id)].cylinder;
    const Vector3d rel = b->cloud.GlobalPosition(i) - cyl.axis_point;
    const double h = rel.dot(cyl.direction);
    if (h < 0.01 || h > cyl.length - 0.01) continue;  // near the rims the nearest surface may differ
    EXPECT_LT(std::abs((rel - h * cyl.direction).norm() - cyl.radius), 0.0085) << i;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(TlsScanner, RejectsDegenerateOptionsNamingThem) {
  OcclusionScene s;
  auto expect_invalid = [&](TlsOptions o, const std::string& name) {
    auto r = ScanTls(s.scene, o, 1);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  };
  TlsOptions base;
  base.stations = {Vector3d(-5, 0, 1.5)};
  TlsOptions o = base;
  o.stations.clear();
  expect_invalid(o, "stations");
  o = base;
  o.stations.push_back(Vector3d(std::nan(""), 0, 0));
  expect_invalid(o, "stations[1]");
  o = base;
  o.horizontal_step_deg = -0.1;
  expect_invalid(o, "horizontal_step_deg");
  o = base;
  o.vertical_step_deg = 0.0;
  expect_invalid(o, "vertical_step_deg");
  o = base;
  o.vertical_step_deg = std::nan("");
  expect_invalid(o, "vertical_step_deg");
  o = base;
  o.horizontal_step_deg = o.vertical_step_deg = 1e-4;
  expect_invalid(o, "1e8 rays");
  o = base;
  o.vertical_min_deg = 10;
  o.vertical_max_deg = -10;
  expect_invalid(o, "vertical_min_deg");
  o = base;
  o.max_range_m = 0.1;
  expect_invalid(o, "max_range_m");
  o = base;
  o.range_noise_sigma_m = -1;
  expect_invalid(o, "range_noise_sigma_m");
  o = base;
  o.outlier_fraction = 2;
  expect_invalid(o, "outlier_fraction");
  Scene unfinished("x", 0, Vector3d::Zero());
  EXPECT_EQ(ScanTls(unfinished, base, 1).error().code, ErrorCode::kInternal);
}

TEST(TlsScanner, CancellationStopsTheScan) {
  OcclusionScene s;
  TlsOptions o;
  o.stations = {Vector3d(-5, 0, 1.5)};
  o.horizontal_step_deg = o.vertical_step_deg = 0.5;
  o.progress = Progress([](std::string_view, double) { return false; });
  auto r = ScanTls(s.scene, o, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::synth
