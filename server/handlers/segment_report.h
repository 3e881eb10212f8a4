// segments.json of a segment job: the method and parameters used, counts,
// and per segment its id, points, bounds (global), centroid, and for region
// growing the fitted plane (equation in global coordinates, rms).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt::handlers {

struct SegmentSummary {
  int32_t id = 0;
  uint64_t points = 0;
  Bounds3d bounds;                 // global
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // global
  std::optional<PlaneFit> plane;   // region growing; local frame of the cloud
};

struct SegmentReport {
  std::string method;     // "region_growing" or "dbscan"
  std::string input;
  std::string parameters;  // JSON object text of the parameters used
  uint64_t points = 0;     // segmented (the component's with dual seeds)
  uint64_t unlabelled = 0;
  std::optional<uint64_t> ground_points_removed;  // with dual seeds
  std::vector<SegmentSummary> segments;
};

// Summaries of each label >= 0 (plane fits when with_planes).
std::vector<SegmentSummary> SummariseSegments(const PointCloud& cloud, const std::vector<int32_t>& labels,
                                              bool with_planes);

Result<std::string> SegmentReportJson(const SegmentReport& report, const Eigen::Vector3d& origin);

}  // namespace asbuilt::handlers
