#include "core/registration/fpfh_features.h"

#include <fmt/format.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <thread>

#include "core/geometry/normal_estimation.h"
#include "core/geometry/voxel_downsample.h"

namespace asbuilt::registration {

namespace {

Status CheckFeatureOptions(const FeatureOptions& o) {
  const auto bad = [](double v) { return !(std::isfinite(v) && v > 0.0 && v <= 100.0); };
  if (bad(o.voxel_size)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("feature voxel_size must be in (0, 100] m, got {}", o.voxel_size));
  }
  if (bad(o.normal_radius)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("normal_radius must be in (0, 100] m, got {}", o.normal_radius));
  }
  if (bad(o.feature_radius)) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("feature_radius must be in (0, 100] m, got {}", o.feature_radius));
  }
  return Status::Ok();
}

Eigen::Vector3d GlobalCentroid(const PointCloud& cloud) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : cloud.positions()) sum += p.cast<double>();
  return cloud.origin() + sum / static_cast<double>(std::max<size_t>(1, cloud.size()));
}

// The PCL cloud of the points whose normal is finite; `kept` maps back.
pcl::PointCloud<pcl::PointNormal>::Ptr ToPcl(const PointCloud& cloud, std::vector<uint32_t>& kept) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& n = cloud.normals()[i];
    if (!n.allFinite()) continue;
    pcl::PointNormal p;
    p.getVector3fMap() = cloud.positions()[i];
    p.getNormalVector3fMap() = n;
    p.curvature = 0.0f;
    out->push_back(p);
    kept.push_back(static_cast<uint32_t>(i));
  }
  return out;
}

}  // namespace

Result<FeatureCloud> BuildFeatureCloud(const PointCloud& cloud, const FeatureOptions& options,
                                       const Progress& progress) {
  if (Status s = CheckFeatureOptions(options); !s) return s.error();
  auto voxels = VoxelDownsample(cloud, VoxelOptions{options.voxel_size}, progress.Sub(0.0, 0.2));
  if (!voxels.ok()) return voxels.error();
  NormalOptions normal_options;
  normal_options.neighborhood.mode = NeighborhoodOptions::Mode::kRadius;
  normal_options.neighborhood.radius = options.normal_radius;
  normal_options.model = NormalModel::kPlane;
  normal_options.viewpoint = GlobalCentroid(*voxels);
  normal_options.threads = options.threads;
  auto normals = EstimateNormals(*voxels, normal_options, progress.Sub(0.2, 0.4));
  if (!normals.ok()) return normals.error();

  std::vector<uint32_t> kept;
  const auto pcl_cloud = ToPcl(*voxels, kept);
  if (pcl_cloud->size() < 10) {
    return MakeError(ErrorCode::kDegenerate,
                     fmt::format("only {} of {} voxels ({} m) have a normal at radius {} m: too sparse to register",
                                 pcl_cloud->size(), voxels->size(), options.voxel_size, options.normal_radius));
  }
  if (!progress.Update("registration: features", 0.4)) {
    return MakeError(ErrorCode::kCancelled, "registration cancelled while computing features");
  }
  pcl::FPFHEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fpfh;
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  fpfh.setNumberOfThreads(static_cast<unsigned>(std::max(1, threads)));
  fpfh.setInputCloud(pcl_cloud);
  fpfh.setInputNormals(pcl_cloud);
  fpfh.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
  fpfh.setRadiusSearch(options.feature_radius);
  pcl::PointCloud<pcl::FPFHSignature33> features;
  fpfh.compute(features);

  FeatureCloud out;
  for (size_t i = 0; i < features.size(); ++i) {
    FpfhFeature f;
    bool finite = true;
    float sum = 0.0f;
    for (int b = 0; b < 33; ++b) {
      f[b] = features[i].histogram[b];
      finite = finite && std::isfinite(f[b]);
      sum += f[b];
    }
    if (!finite || !(sum > 0.0f)) continue;  // no neighbours within the radius
    const uint32_t src = kept[i];
    out.points.push_back(voxels->positions()[src].cast<double>() + (voxels->origin() - cloud.origin()));
    out.normals.push_back(voxels->normals()[src]);
    out.features.push_back(f);
  }
  if (out.points.size() < 10) {
    return MakeError(ErrorCode::kDegenerate,
                     fmt::format("only {} points have an FPFH feature at radius {} m (voxel {} m): too few to register",
                                 out.points.size(), options.feature_radius, options.voxel_size));
  }
  if (!progress.Update("registration: features", 1.0)) {
    return MakeError(ErrorCode::kCancelled, "registration cancelled while computing features");
  }
  return out;
}

}  // namespace asbuilt::registration
