#include "core/registration/ransac_prerejective.h"

#include <fmt/format.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>

#include <cstdlib>

namespace asbuilt::registration {

namespace {

pcl::PointCloud<pcl::PointNormal>::Ptr PclPoints(const FeatureCloud& cloud) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    (*out)[i].getVector3fMap() = cloud.points[i].cast<float>();
    (*out)[i].getNormalVector3fMap() = cloud.normals[i];
  }
  return out;
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr PclFeatures(const FeatureCloud& cloud) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
  out->resize(cloud.features.size());
  for (size_t i = 0; i < cloud.features.size(); ++i) {
    for (int b = 0; b < 33; ++b) (*out)[i].histogram[b] = cloud.features[i][b];
  }
  return out;
}

}  // namespace

Result<RansacResult> RansacPrerejective(const FeatureCloud& source, const FeatureCloud& target,
                                        const RansacOptions& options, const Progress& progress) {
  if (!progress.Update("registration: global", 0.0)) {
    return MakeError(ErrorCode::kCancelled, "registration cancelled before RANSAC");
  }
  pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> ransac;
  const auto source_points = PclPoints(source);
  ransac.setInputSource(source_points);
  ransac.setSourceFeatures(PclFeatures(source));
  ransac.setInputTarget(PclPoints(target));
  ransac.setTargetFeatures(PclFeatures(target));
  ransac.setMaximumIterations(options.iterations);
  ransac.setNumberOfSamples(3);
  ransac.setCorrespondenceRandomness(options.correspondence_randomness);
  ransac.setSimilarityThreshold(static_cast<float>(options.similarity));
  ransac.setMaxCorrespondenceDistance(options.max_correspondence_distance);
  ransac.setInlierFraction(static_cast<float>(options.inlier_fraction));
  // PCL samples with rand(); seeding it makes a run repeatable (not when
  // other threads draw from rand() at the same time).
  std::srand(static_cast<unsigned>(options.seed));
  pcl::PointCloud<pcl::PointNormal> aligned;
  ransac.align(aligned);
  if (!progress.Update("registration: global", 1.0)) {
    return MakeError(ErrorCode::kCancelled, "registration cancelled during RANSAC");
  }
  if (!ransac.hasConverged()) {
    return MakeError(ErrorCode::kDegenerate,
                     fmt::format("RANSAC found no pose with {} % of the scan's feature points within {} m in {} "
                                 "iterations",
                                 100.0 * options.inlier_fraction, options.max_correspondence_distance,
                                 options.iterations));
  }
  RansacResult result;
  result.source_to_target.matrix() = ransac.getFinalTransformation().cast<double>();
  result.inliers = ransac.getInliers().size();
  return result;
}

}  // namespace asbuilt::registration
