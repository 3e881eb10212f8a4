#include "core/synth/uav_sampler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/synth/precast_yard_scene.h"
#include "core/synth/scene_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

bool IsComponent(const ObjectTruth& t) { return t.type == ObjectType::kPrecastBeam || t.type == ObjectType::kBentCap; }

Scene Yard() { return std::move(BuildPrecastYard({}, 5)).value(); }

// Signed distance of each component point to the plane of the face it was
// drawn from.
std::vector<double> FaceResiduals(const Scene& scene, const PointCloud& cloud) {
  std::vector<double> residuals;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t id = cloud.object_ids()[i];
    if (id == kNoObject || !IsComponent(scene.object(id).truth)) continue;
    const FaceTruth& f = scene.object(id).truth.faces[static_cast<size_t>(testing::PartId(cloud, i))];
    residuals.push_back(f.normal.dot(cloud.positions()[i].cast<double>()) + f.d);
  }
  return residuals;
}

double Rms(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

TEST(UavSampler, NoiseLevelMatchesSigma) {
  const Scene scene = Yard();
  for (bool along_normal : {false, true}) {
    UavOptions o;
    o.density_per_m2 = 400;
    o.noise_sigma_m = 0.005;
    o.noise_along_normal = along_normal;
    o.part_ids = true;
    auto r = SampleUav(scene, o, 3);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    const auto residuals = FaceResiduals(scene, r->cloud);
    ASSERT_GT(residuals.size(), 5000u);
    // Isotropic noise projects onto the normal with the same sigma.
    EXPECT_NEAR(Rms(residuals), 0.005, 0.0003) << along_normal;
  }
}

TEST(UavSampler, NoiseFreePointsLieOnTheTruthPlanes) {
  PrecastYardOptions geo;
  geo.origin = Vector3d(500000, 4000000, 100);
  const Scene scene = std::move(BuildPrecastYard(geo, 5)).value();
  UavOptions o;
  o.density_per_m2 = 200;
  o.noise_sigma_m = 0.0;
  o.part_ids = true;
  auto r = SampleUav(scene, o, 3);
  ASSERT_TRUE(r.ok());
  const SceneTruth truth = scene.Truth();
  size_t checked = 0;
  for (size_t i = 0; i < r->cloud.size(); ++i) {
    const int32_t id = r->cloud.object_ids()[i];
    if (id == kNoObject || !IsComponent(truth.objects[static_cast<size_t>(id)])) continue;
    const FaceTruth& f = truth.objects[static_cast<size_t>(id)].faces[static_cast<size_t>(testing::PartId(r->cloud, i))];
    // Global point against the global plane: float offsets keep well under 1 mm.
    EXPECT_LT(std::abs(f.normal.dot(r->cloud.GlobalPosition(i)) + f.d), 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 2000u);
}

TEST(UavSampler, BottomsOnTheGroundAndTheGroundUnderThemAreMissing) {
  const Scene scene = Yard();
  UavOptions o;
  o.density_per_m2 = 300;
  o.part_ids = true;
  auto r = SampleUav(scene, o, 4);
  ASSERT_TRUE(r.ok());
  const PointCloud& c = r->cloud;
  int bottoms = 0, under = 0, tops = 0, ground = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const int32_t id = c.object_ids()[i];
    if (id == kNoObject) continue;
    const ObjectTruth& t = scene.object(id).truth;
    if (IsComponent(t)) {
      const FaceTruth& f = t.faces[static_cast<size_t>(testing::PartId(c, i))];
      bottoms += f.on_ground;
      tops += f.normal.z() > 0.99;
    }
    if (t.type == ObjectType::kGround) {
      ++ground;
      for (const auto& other : scene.objects()) {
        for (const auto& f : other.truth.faces) under += f.on_ground && testing::InsideFootprint(f, c.positions()[i].cast<double>(), 0.03);
      }
    }
  }
  EXPECT_EQ(bottoms, 0);
  EXPECT_EQ(under, 0);
  EXPECT_GT(tops, 1000);
  EXPECT_GT(ground, 10000);
  EXPECT_GT(r->stats.no_return, 0u);
  EXPECT_EQ(r->cloud.colors().size(), c.size());
}

TEST(UavSampler, SeenSurfacesKeepTheRequestedDensity) {
  const Scene scene = Yard();
  UavOptions o;
  o.density_per_m2 = 500;
  o.part_ids = true;
  o.noise_sigma_m = 0;
  auto r = SampleUav(scene, o, 6);
  ASSERT_TRUE(r.ok());
  // Ground top: seen except under components and in their shadows; the
  // ground is 38 x 22 m, the components cover < 40 m^2.
  double ground_area = 0;
  int32_t ground_id = kNoObject;
  for (const auto& obj : scene.objects()) {
    if (obj.truth.type == ObjectType::kGround) {
      ground_area = obj.surfaces[0]->Area();
      ground_id = obj.truth.id;
    }
  }
  size_t ground_points = 0;
  for (int32_t id : r->cloud.object_ids()) ground_points += id == ground_id;
  const double density = static_cast<double>(ground_points) / ground_area;
  EXPECT_GT(density, 0.9 * 500);
  EXPECT_LT(density, 1.0 * 500 + 5);
}

TEST(UavSampler, DeterministicWhateverTheThreads) {
  const Scene scene = Yard();
  UavOptions o;
  o.density_per_m2 = 50;
  o.threads = 1;
  auto a = SampleUav(scene, o, 8);
  o.threads = 2;
  auto b = SampleUav(scene, o, 8);
  auto c = SampleUav(scene, o, 9);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->cloud.positions(), b->cloud.positions());
  EXPECT_EQ(a->cloud.colors(), b->cloud.colors());
  EXPECT_NE(a->cloud.positions(), c->cloud.positions());
}

TEST(UavSampler, OutliersFloatOffTheSurfacesAndAreLabelled) {
  const Scene scene = Yard();
  UavOptions o;
  o.density_per_m2 = 50;
  o.outlier_fraction = 0.02;
  o.noise_sigma_m = 0;
  auto r = SampleUav(scene, o, 2);
  ASSERT_TRUE(r.ok());
  size_t outliers = 0;
  for (size_t i = 0; i < r->cloud.size(); ++i) {
    if (r->cloud.labels()[i] != Label(SynthClass::kOutlier)) continue;
    ++outliers;
    EXPECT_EQ(r->cloud.object_ids()[i], kNoObject);
  }
  EXPECT_EQ(outliers, r->stats.outliers);
  EXPECT_NEAR(static_cast<double>(outliers) / static_cast<double>(r->cloud.size()), 0.02, 0.005);
}

TEST(UavSampler, RejectsDegenerateOptionsNamingThem) {
  const Scene scene = Yard();
  auto expect_invalid = [&](UavOptions o, const std::string& name) {
    auto r = SampleUav(scene, o, 1);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  };
  UavOptions o;
  o.density_per_m2 = 0;
  expect_invalid(o, "density_per_m2");
  o.density_per_m2 = -5;
  expect_invalid(o, "density_per_m2");
  o.density_per_m2 = 1e9;
  expect_invalid(o, "density_per_m2");
  o = {};
  o.noise_sigma_m = std::nan("");
  expect_invalid(o, "noise_sigma_m");
  o = {};
  o.max_view_angle_deg = 0;
  expect_invalid(o, "max_view_angle_deg");
  o = {};
  o.cameras = {Vector3d(0, 0, std::nan(""))};
  expect_invalid(o, "cameras[0]");
}

}  // namespace
}  // namespace asbuilt::synth
