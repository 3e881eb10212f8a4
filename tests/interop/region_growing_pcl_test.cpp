// AsBuilt's region growing beside PCL's pcl::RegionGrowing on the same
// points, in the same order, with the same normals, curvature, k and
// thresholds: the regions must be the same.
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <gtest/gtest.h>

#include <cmath>

#include "core/segmentation/region_agreement.h"
#include "core/segmentation/surface_preparation.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/tls_scanner.h"
#include "tests/interop/interop_clouds.h"

namespace asbuilt {
namespace {

// Per-point labels from PCL's RegionGrowing given our normals and curvature.
std::vector<int32_t> PclRegionLabels(const PointCloud& cloud, const RegionGrowingOptions& o, double curvature_threshold) {
  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  points->resize(cloud.size());
  normals->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.positions()[i];
    const Eigen::Vector3f& n = cloud.normals()[i];
    (*points)[i] = pcl::PointXYZ(p.x(), p.y(), p.z());
    (*normals)[i] = pcl::Normal(n.x(), n.y(), n.z(), cloud.curvature()[i]);
  }
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud(points);
  rg.setInputNormals(normals);
  rg.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  rg.setNumberOfNeighbours(static_cast<unsigned>(o.k));
  rg.setSmoothnessThreshold(static_cast<float>(o.smoothness_deg * M_PI / 180.0));
  rg.setCurvatureThreshold(static_cast<float>(curvature_threshold));
  rg.setMinClusterSize(static_cast<pcl::uindex_t>(o.min_region_size));
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  std::vector<int32_t> labels(cloud.size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (const auto i : clusters[c].indices) labels[static_cast<size_t>(i)] = static_cast<int32_t>(c);
  }
  return labels;
}

PointCloud ScannedRack(double step_deg, uint64_t seed) {
  synth::PipeRackOptions rack;
  rack.length_m = 6.0;
  rack.walls = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  EXPECT_TRUE(scene.ok());
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.horizontal_step_deg = tls.vertical_step_deg = step_deg;
  auto scan = synth::ScanTls(*scene, tls, seed);
  EXPECT_TRUE(scan.ok());
  return std::move(scan->cloud);
}

TEST(RegionGrowingInterop, SameRegionsAsPclRegionGrowing) {
  interop::QuietPcl();
  PointCloud cloud = ScannedRack(0.4, 3);
  ASSERT_GT(cloud.size(), 100000u);
  for (const double smoothness : {1.8, 4.0}) {
    SurfacePreparationOptions o;
    o.regions.smoothness_deg = smoothness;
    auto ours = PrepareSurfaces(cloud, o);
    ASSERT_TRUE(ours.ok()) << ours.error().ToString();
    const std::vector<int32_t> pcl = PclRegionLabels(cloud, o.regions, ours->regions.curvature_threshold);
    const RegionAgreement a = CompareRegionLabels(ours->regions.labels, pcl);
    const std::string tag = "smoothness_" + std::to_string(static_cast<int>(smoothness * 10));
    RecordProperty(tag + "_agreement", std::to_string(a.agreement));
    RecordProperty(tag + "_regions", std::to_string(a.regions_a) + " ours, " + std::to_string(a.regions_b) +
                                         " PCL, " + std::to_string(a.identical_regions) + " identical");
    // Measured: every region identical (14 at 1.8 deg, 17 at 4 deg). The
    // slack allows for neighbours at exactly the k-th distance, which the two
    // k-d trees may break differently.
    EXPECT_GE(a.agreement, 0.999) << "smoothness " << smoothness;
    EXPECT_EQ(a.regions_a, a.regions_b) << "smoothness " << smoothness;
    EXPECT_GE(a.identical_regions + 1, a.regions_a) << "smoothness " << smoothness;
    EXPECT_GE(a.regions_a, 10u);
  }
}

}  // namespace
}  // namespace asbuilt
