// Normals and scale estimates against the generator's truth: a pipe rack
// scanned by the TLS simulator (true surface normals per point) and a
// precast yard from the UAV sampler (known isotropic noise). The measured
// numbers are printed and recorded (docs/performance.md quotes them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/geometry/kdtree.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/normal_estimation.h"
#include "core/synth/object_type.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/precast_yard_scene.h"
#include "core/synth/tls_scanner.h"
#include "core/synth/uav_sampler.h"

namespace asbuilt {
namespace {

using synth::SynthClass;

double AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d x = a.cast<double>().normalized(), y = b.cast<double>().normalized();
  return std::atan2(x.cross(y).norm(), std::abs(x.dot(y))) * 180.0 / M_PI;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::ptrdiff_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<size_t>(k)];
}

// Angle errors of estimated vs true normals, per synth class.
std::map<int32_t, std::vector<double>> ErrorsByClass(const PointCloud& cloud,
                                                     const std::vector<Eigen::Vector3f>& truth) {
  std::map<int32_t, std::vector<double>> errors;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int32_t c = cloud.labels()[i];
    if (c == static_cast<int32_t>(SynthClass::kOutlier) ||
        c == static_cast<int32_t>(SynthClass::kMixedPixel)) {
      continue;
    }
    if (!truth[i].allFinite() || truth[i].squaredNorm() < 0.5f || !cloud.normals()[i].allFinite()) continue;
    errors[c].push_back(AngleDeg(cloud.normals()[i], truth[i]));
  }
  return errors;
}

TEST(NormalsOnSynth, TlsPipeRackAgainstTrueNormals) {
  synth::PipeRackOptions rack;
  rack.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  auto scene = synth::BuildPipeRack(rack, 11);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.2;
  tls.range_noise_sigma_m = 0.002;
  tls.normals = true;
  auto scan = synth::ScanTls(*scene, tls, 11);
  ASSERT_TRUE(scan.ok()) << scan.error().ToString();
  PointCloud cloud = std::move(scan->cloud);
  const std::vector<Eigen::Vector3f> truth = cloud.normals();

  auto rep = EstimateNormals(cloud);
  ASSERT_TRUE(rep.ok()) << rep.error().ToString();
  // 2 mm range noise, seen at all incidence angles: the off-surface noise is
  // between cos(75 deg) * 2 mm and 2 mm.
  EXPECT_GT(rep->scale.noise, 0.0006);
  EXPECT_LT(rep->scale.noise, 0.0024);
  EXPECT_EQ(rep->invalid, 0u);

  const auto errors = ErrorsByClass(cloud, truth);
  std::printf("TLS pipe rack, %zu points, spacing %.2f mm, noise %.2f mm, radius %.1f mm\n",
              cloud.size(), 1000 * rep->scale.spacing, 1000 * rep->scale.noise, 1000 * rep->radius);
  for (const auto& [c, e] : errors) {
    std::printf("  class %d: %zu points, median %.2f deg, p90 %.2f deg\n", c, e.size(),
                Percentile(e, 0.5), Percentile(e, 0.9));
  }
  const auto& ground = errors.at(static_cast<int32_t>(SynthClass::kGround));
  const auto& wall = errors.at(static_cast<int32_t>(SynthClass::kWall));
  const auto& pipe = errors.at(static_cast<int32_t>(SynthClass::kPipe));
  // Measured (seed 11): ground 0.63 / 1.30 deg, wall 0.80 / 1.68, pipes
  // 1.96 / 8.8 (median / p90). Bounds leave room for other seeds.
  EXPECT_LT(Percentile(ground, 0.5), 1.0);
  EXPECT_LT(Percentile(ground, 0.9), 2.5);
  EXPECT_LT(Percentile(wall, 0.5), 1.2);
  EXPECT_LT(Percentile(wall, 0.9), 3.0);
  EXPECT_LT(Percentile(pipe, 0.5), 3.0);
  EXPECT_LT(Percentile(pipe, 0.9), 12.0);
  RecordProperty("ground_median_deg", std::to_string(Percentile(ground, 0.5)));
  RecordProperty("pipe_median_deg", std::to_string(Percentile(pipe, 0.5)));
}

TEST(NormalsOnSynth, UavPrecastNoiseAndFaceNormals) {
  synth::PrecastYardOptions yard;
  yard.origin = Eigen::Vector3d(500000.0, 4000000.0, 100.0);
  yard.rebar = false;
  auto scene = synth::BuildPrecastYard(yard, 5);
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  for (const double sigma : {0.002, 0.005}) {
    synth::UavOptions uav;
    uav.density_per_m2 = 1000;
    uav.noise_sigma_m = sigma;
    uav.normals = true;
    auto sample = synth::SampleUav(*scene, uav, 5);
    ASSERT_TRUE(sample.ok()) << sample.error().ToString();
    PointCloud cloud = std::move(sample->cloud);
    const std::vector<Eigen::Vector3f> truth = cloud.normals();
    auto rep = EstimateNormals(cloud);
    ASSERT_TRUE(rep.ok());
    // Isotropic noise sigma per axis: sigma across the surface, too.
    EXPECT_NEAR(rep->scale.noise, sigma, 0.2 * sigma) << "sigma " << sigma;
    EXPECT_NEAR(rep->scale.spacing, 1.0 / std::sqrt(uav.density_per_m2), 0.35 / std::sqrt(uav.density_per_m2));
    const auto errors = ErrorsByClass(cloud, truth);
    const auto& precast = errors.at(static_cast<int32_t>(SynthClass::kPrecast));
    std::printf("UAV precast, sigma %.0f mm: %zu points, spacing %.2f mm, noise %.2f mm, radius %.1f mm, "
                "precast faces median %.2f deg p90 %.2f deg\n",
                1000 * sigma, cloud.size(), 1000 * rep->scale.spacing, 1000 * rep->scale.noise,
                1000 * rep->radius, Percentile(precast, 0.5), Percentile(precast, 0.9));
    // Points within a radius of an edge get blended normals (p90 ~ 20 deg at
    // these 80-90 mm radii); the bulk of each face is within 1-2 degrees.
    EXPECT_LT(Percentile(precast, 0.5), 2.5);
    EXPECT_LT(Percentile(precast, 0.75), 5.0);
    std::printf("  precast faces p75 %.2f deg\n", Percentile(precast, 0.75));
  }
}

}  // namespace
}  // namespace asbuilt
