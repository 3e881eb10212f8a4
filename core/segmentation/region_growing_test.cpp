#include "core/segmentation/region_growing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/normal_estimation.h"
#include "core/segmentation/segmentation_test_scenes.h"
#include "core/segmentation/surface_preparation.h"

namespace asbuilt {
namespace {

using segmentation_testing::BestRegion;
using segmentation_testing::ObjectsOfType;
using segmentation_testing::PointsOfObject;

// PCL's RegionGrowing written out plainly (std::queue, std::sort of
// (curvature, index) pairs, a brute-force k-nearest search), to check the
// fast implementation decision by decision.
std::vector<int32_t> ReferenceGrowth(const PointCloud& cloud, int k, double smoothness_deg, float curvature_threshold,
                                     size_t min_size) {
  const auto& pts = cloud.positions();
  const size_t n = pts.size();
  std::vector<std::vector<uint32_t>> nb(n);
  for (size_t i = 0; i < n; ++i) {
    std::vector<std::pair<float, uint32_t>> d(n);
    for (size_t j = 0; j < n; ++j) d[j] = {(pts[j] - pts[i]).squaredNorm(), static_cast<uint32_t>(j)};
    std::sort(d.begin(), d.end());
    for (int m = 0; m < k; ++m) nb[i].push_back(d[static_cast<size_t>(m)].second);
  }
  std::vector<std::pair<float, uint32_t>> seeds;
  for (size_t i = 0; i < n; ++i) seeds.push_back({cloud.curvature()[i], static_cast<uint32_t>(i)});
  std::sort(seeds.begin(), seeds.end());
  const float cos_t = std::cos(static_cast<float>(smoothness_deg * M_PI / 180.0));
  std::vector<int32_t> label(n, -1);
  std::vector<size_t> sizes;
  for (const auto& [c, seed] : seeds) {
    if (label[seed] != -1) continue;
    const auto id = static_cast<int32_t>(sizes.size());
    std::queue<uint32_t> q;
    q.push(seed);
    label[seed] = id;
    size_t count = 1;
    while (!q.empty()) {
      const uint32_t cur = q.front();
      q.pop();
      for (const uint32_t j : nb[cur]) {
        if (label[j] != -1) continue;
        if (std::abs(cloud.normals()[j].dot(cloud.normals()[cur])) < cos_t) continue;
        label[j] = id;
        ++count;
        if (!(cloud.curvature()[j] > curvature_threshold)) q.push(j);
      }
    }
    sizes.push_back(count);
  }
  for (auto& l : label) {
    if (l >= 0 && sizes[static_cast<size_t>(l)] < min_size) l = -1;
  }
  return label;
}

// PCA plane normals of the k nearest (the estimator PCL's RegionGrowing is used with).
void PlaneNormals(PointCloud& cloud, int k, const KdTree* tree = nullptr) {
  NormalOptions no;
  no.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  no.neighborhood.k = k;
  no.model = NormalModel::kPlane;
  auto r = tree ? EstimateNormals(cloud, *tree, no) : EstimateNormals(cloud, no);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
}

RegionGrowingOptions Options(int k, double smoothness_deg, double curvature_threshold, size_t min_region_size) {
  RegionGrowingOptions o;
  o.k = k;
  o.smoothness_deg = smoothness_deg;
  o.curvature_threshold = curvature_threshold;
  o.min_region_size = min_region_size;
  return o;
}

// Two planes at a right angle and a half cylinder beside them, 1 mm noise.
PointCloud PlanesAndCylinder() {
  testing::TestRng rng(11);
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      cloud.AddGlobal({0.02 * i, 0.02 * j, 0.001 * rng.Normal()});           // floor
      cloud.AddGlobal({0.02 * i, 0.001 * rng.Normal(), 0.02 + 0.02 * j});    // wall
    }
  }
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 30; ++j) {
      const double a = M_PI * j / 29.0;
      cloud.AddGlobal({0.4 + 0.1 * std::cos(a), 0.4 + 0.1 * std::sin(a) + 0.001 * rng.Normal(), 0.02 * i});
    }
  }
  return cloud;
}

TEST(RegionGrowing, SameDecisionsAsAPlainPclStyleImplementation) {
  PointCloud cloud = PlanesAndCylinder();
  PlaneNormals(cloud, 30);
  for (const double smooth : {1.8, 5.0, 15.0}) {
    RegionGrowingOptions o;
    o.k = 30;
    o.smoothness_deg = smooth;
    o.curvature_threshold = 0.01;
    o.min_region_size = 20;
    auto r = GrowRegions(cloud, o);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    const std::vector<int32_t> ref = ReferenceGrowth(cloud, 30, smooth, 0.01f, 20);
    // Same partition (labels may be numbered differently).
    std::map<int32_t, int32_t> map;
    size_t mismatches = 0;
    for (size_t i = 0; i < cloud.size(); ++i) {
      if ((ref[i] < 0) != (r->labels[i] < 0)) {
        ++mismatches;
        continue;
      }
      if (ref[i] < 0) continue;
      auto [it, fresh] = map.emplace(ref[i], r->labels[i]);
      mismatches += it->second != r->labels[i];
    }
    EXPECT_EQ(mismatches, 0u) << "smoothness " << smooth;
    EXPECT_GE(r->regions.size(), 3u) << "smoothness " << smooth;
  }
}

TEST(RegionGrowing, RegionsAreSortedBySizeWithAscendingIndices) {
  PointCloud cloud = PlanesAndCylinder();
  PlaneNormals(cloud, 30);
  auto r = GrowRegions(cloud, Options(30, 5.0, 0.01, 20));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_GE(r->regions.size(), 2u);
  size_t labelled = 0;
  for (size_t g = 0; g < r->regions.size(); ++g) {
    const auto& reg = r->regions[g];
    EXPECT_GE(reg.size(), 20u);
    if (g > 0) {
      EXPECT_LE(reg.size(), r->regions[g - 1].size());
    }
    EXPECT_TRUE(std::is_sorted(reg.begin(), reg.end()));
    for (const uint32_t i : reg) EXPECT_EQ(r->labels[i], static_cast<int32_t>(g));
    labelled += reg.size();
  }
  EXPECT_EQ(labelled + r->unlabelled_points, cloud.size());
  // The two planes are the two largest regions, 1600 points each (edges excepted).
  EXPECT_GE(r->regions[1].size(), 1400u);
}

TEST(RegionGrowing, PipeRackPlanesAreOneRegionEachAndPipesStaySeparate) {
  auto s = segmentation_testing::ScanRack(0.4, 3);
  auto prep = PrepareSurfaces(s.cloud);
  ASSERT_TRUE(prep.ok()) << prep.error().ToString();
  const RegionGrowingResult& r = prep->regions;
  std::vector<int32_t> plane_labels;
  for (const auto type : {synth::ObjectType::kFloor, synth::ObjectType::kWall}) {
    for (const int32_t id : ObjectsOfType(s.scene, type)) {
      const auto truth = PointsOfObject(s.cloud, id);
      const auto m = BestRegion(r.labels, r.regions, truth);
      EXPECT_GE(m.iou, 0.9) << s.scene.object(id).truth.name << " (" << truth.size() << " points)";
      plane_labels.push_back(m.label);
    }
  }
  ASSERT_EQ(plane_labels.size(), 3u);  // floor, back wall, side wall
  std::sort(plane_labels.begin(), plane_labels.end());
  EXPECT_EQ(std::unique(plane_labels.begin(), plane_labels.end()), plane_labels.end()) << "two planes merged";
  // Pipes run 5 cm from the back wall and rest on beams: none leaks into a plane's region.
  size_t pipe_points = 0, in_planes = 0;
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    if (s.cloud.labels()[i] != synth::Label(synth::SynthClass::kPipe)) continue;
    ++pipe_points;
    in_planes += std::binary_search(plane_labels.begin(), plane_labels.end(), r.labels[i]);
  }
  ASSERT_GT(pipe_points, 1000u);
  EXPECT_LE(static_cast<double>(in_planes), 0.01 * static_cast<double>(pipe_points));
  EXPECT_GT(r.curvature_threshold, 0.0);
  EXPECT_LT(r.curvature_threshold, 0.05);
}

TEST(RegionGrowing, PrecastYardGroundIsOneRegion) {
  auto s = segmentation_testing::ScanPrecastYard(0.4, 5);
  auto prep = PrepareSurfaces(s.cloud);
  ASSERT_TRUE(prep.ok()) << prep.error().ToString();
  const RegionGrowingResult& r = prep->regions;
  const auto ground = ObjectsOfType(s.scene, synth::ObjectType::kGround);
  ASSERT_EQ(ground.size(), 1u);
  const auto truth = PointsOfObject(s.cloud, ground[0]);
  const auto m = BestRegion(r.labels, r.regions, truth);
  EXPECT_GE(m.iou, 0.9);
  // Components stand on the ground: their points do not join its region.
  size_t component_points = 0, in_ground = 0;
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    const int32_t id = s.cloud.object_ids()[i];
    if (id < 0 || id == ground[0]) continue;
    ++component_points;
    in_ground += r.labels[i] == m.label;
  }
  ASSERT_GT(component_points, 1000u);
  EXPECT_LE(static_cast<double>(in_ground), 0.01 * static_cast<double>(component_points));
}

RegionGrowingOptions WithThreads(int threads) {
  RegionGrowingOptions o;
  o.threads = threads;
  return o;
}

TEST(RegionGrowing, SameLabelsForAnyThreadCount) {
  auto s = segmentation_testing::ScanRack(0.5, 4);
  const KdTree tree(s.cloud.positions());
  PlaneNormals(s.cloud, 50, &tree);
  std::vector<int32_t> first;
  for (const int threads : {1, 2, 3, 7}) {
    auto r = GrowRegions(s.cloud, tree, WithThreads(threads));
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    if (first.empty()) {
      first = r->labels;
      EXPECT_GE(r->regions.size(), 3u);
    } else {
      EXPECT_EQ(r->labels, first) << threads << " threads";
    }
  }
}

TEST(RegionGrowing, OnePlaneIsOneRegion) {
  PointCloud cloud = testing::PlaneGrid(120, 80, 0.01, 0.0005, 3, Eigen::Vector3d(500000, 4000000, 100));
  PlaneNormals(cloud, 50);
  auto r = GrowRegions(cloud);  // defaults: k 50, 1.8 deg, threshold from the noise
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->regions.size(), 1u);
  EXPECT_GE(r->regions[0].size(), cloud.size() * 99 / 100);
}

TEST(RegionGrowing, KLargerThanTheCloudUsesEveryPoint) {
  PointCloud cloud = testing::PlaneGrid(6, 5, 0.01, 0.0, 1);
  PlaneNormals(cloud, 10);
  auto r = GrowRegions(cloud, Options(50, 1.8, 0.05, 10));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->regions.size(), 1u);
  EXPECT_EQ(r->regions[0].size(), 30u);
}

TEST(RegionGrowing, NanNormalsJoinNoRegion) {
  PointCloud cloud = testing::PlaneGrid(50, 50, 0.01, 0.0005, 2);
  PlaneNormals(cloud, 30);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < cloud.size(); i += 7) cloud.normals()[i] = Eigen::Vector3f::Constant(nan);
  cloud.curvature()[3] = nan;
  auto r = GrowRegions(cloud, Options(30, 1.8, 0.05, 50));
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->invalid_points, (cloud.size() + 6) / 7 + 1);
  for (size_t i = 0; i < cloud.size(); i += 7) EXPECT_EQ(r->labels[i], -1);
  EXPECT_EQ(r->labels[3], -1);
  ASSERT_EQ(r->regions.size(), 1u);  // the rest still grows as one plane
  EXPECT_EQ(r->regions[0].size(), cloud.size() - r->invalid_points);
}

TEST(RegionGrowing, SizeBoundsDropRegions) {
  PointCloud cloud = PlanesAndCylinder();
  PlaneNormals(cloud, 30);
  RegionGrowingOptions o = Options(30, 5.0, 0.01, 20);
  auto all = GrowRegions(cloud, o);
  ASSERT_TRUE(all.ok());
  o.max_region_size = all->regions[0].size() - 1;  // drops the largest
  auto capped = GrowRegions(cloud, o);
  ASSERT_TRUE(capped.ok());
  EXPECT_EQ(capped->regions.size() + 1, all->regions.size());
  EXPECT_EQ(capped->dropped_regions, all->dropped_regions + 1);
  for (const uint32_t i : all->regions[0]) EXPECT_EQ(capped->labels[i], -1);
}

TEST(RegionGrowing, DegenerateInputsGiveTypedErrors) {
  PointCloud empty;
  EXPECT_EQ(GrowRegions(empty).error().code, ErrorCode::kInvalidData);

  PointCloud bare = testing::PlaneGrid(10, 10, 0.01, 0.0, 1);
  auto no_normals = GrowRegions(bare);
  ASSERT_FALSE(no_normals.ok());
  EXPECT_EQ(no_normals.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(no_normals.error().message.find("normals"), std::string::npos);

  PointCloud no_curv = bare;
  no_curv.normals().assign(no_curv.size(), Eigen::Vector3f::UnitZ());
  auto nc = GrowRegions(no_curv);
  ASSERT_FALSE(nc.ok());
  EXPECT_EQ(nc.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(nc.error().message.find("curvature"), std::string::npos);

  PointCloud ok = no_curv;
  ok.curvature().assign(ok.size(), 0.0f);
  PointCloud nan_pos = ok;
  nan_pos.positions()[4].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(GrowRegions(nan_pos, Options(50, 1.8, 0.01, 50)).error().code, ErrorCode::kInvalidData);

  // Too few points to measure the noise for the default threshold.
  PointCloud tiny = testing::PlaneGrid(3, 3, 0.01, 0.0, 1);
  tiny.normals().assign(tiny.size(), Eigen::Vector3f::UnitZ());
  tiny.curvature().assign(tiny.size(), 0.0f);
  auto tiny_auto = GrowRegions(tiny);
  ASSERT_FALSE(tiny_auto.ok());
  EXPECT_EQ(tiny_auto.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(tiny_auto.error().message.find("curvature threshold"), std::string::npos) << tiny_auto.error().message;
  EXPECT_TRUE(GrowRegions(tiny, Options(50, 1.8, 0.01, 1)).ok());

  const KdTree other(tiny.positions());
  EXPECT_EQ(GrowRegions(ok, other, Options(50, 1.8, 0.01, 50)).error().code, ErrorCode::kInvalidArgument);

  struct Bad {
    RegionGrowingOptions options;
    const char* field;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RegionGrowingOptions max_below_min = Options(50, 1.8, 0.0, 10);
  max_below_min.max_region_size = 9;
  const Bad bad[] = {
      {Options(2, 1.8, 0.0, 50), "k"},
      {Options(1001, 1.8, 0.0, 50), "k"},
      {Options(50, 0.0, 0.0, 50), "smoothness_deg"},
      {Options(50, 90.0, 0.0, 50), "smoothness_deg"},
      {Options(50, nan, 0.0, 50), "smoothness_deg"},
      {Options(50, 1.8, -0.1, 50), "curvature_threshold"},
      {Options(50, 1.8, 2.0, 50), "curvature_threshold"},
      {Options(50, 1.8, nan, 50), "curvature_threshold"},
      {Options(50, 1.8, 0.0, 0), "min_region_size"},
      {max_below_min, "max_region_size"},
  };
  for (const auto& b : bad) {
    auto r = GrowRegions(ok, b.options);
    ASSERT_FALSE(r.ok()) << b.field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument) << b.field;
    EXPECT_NE(r.error().message.find(b.field), std::string::npos) << r.error().message;
  }
}

TEST(RegionGrowing, CancellationStops) {
  PointCloud cloud = testing::PlaneGrid(200, 200, 0.01, 0.0005, 2);
  PlaneNormals(cloud, 30);
  const Progress cancel([](std::string_view, double) { return false; }, std::chrono::milliseconds(0));
  auto r = GrowRegions(cloud, Options(30, 1.8, 0.05, 50), cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt
