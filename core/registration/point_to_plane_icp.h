// Point-to-plane ICP (Chen and Medioni 1992; the linearised least squares of
// Low 2004) of scan points onto the design's structure samples, whose
// normals are exact. Robust by trimming: a scan point farther than the
// correspondence distance from the surface of its nearest design sample (the
// sample's plane, within a sample spacing along it) has no partner (pipes,
// ducts, hangers, clutter) and is left out. The distance shrinks in stages
// (a third each, from the largest to the smallest), so that objects close to a
// wall or the slab stop pulling once the pose is near.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"

namespace asbuilt::registration {

// The design side: local float positions (of one double origin) and unit
// normals, with a k-d tree on the positions. `spacing` is the samples'
// spacing: a point over the middle of a sample cell is that far from the
// nearest sample though it lies on the surface.
class IcpTarget {
 public:
  IcpTarget(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals, double spacing);
  size_t size() const { return points_.size(); }
  double spacing() const { return spacing_; }
  // Nearest sample to `p` (target frame): index, or -1 beyond max_distance.
  int64_t Nearest(const Eigen::Vector3d& p, double max_distance, std::vector<uint32_t>& scratch_i,
                  std::vector<float>& scratch_d) const;
  const Eigen::Vector3f& point(size_t i) const { return points_[i]; }
  const Eigen::Vector3f& normal(size_t i) const { return normals_[i]; }

 private:
  std::vector<Eigen::Vector3f> points_;
  std::vector<Eigen::Vector3f> normals_;
  double spacing_ = 0.0;
  KdTree tree_;
};

struct IcpOptions {
  double max_correspondence_distance = 0.3;   // m, the first stage
  double min_correspondence_distance = 0.02;  // m, the last stage
  int max_iterations = 50;                    // per stage
  double relative_rmse = 1e-6;                // a stage ends when RMSE changes less than this (relative)
  size_t early_stage_points = 20000;          // stages before the last use an even subset of this size
  int threads = 0;                            // 0 = all cores
};

// How well a pose fits at one correspondence distance.
struct AlignmentQuality {
  double rmse = 0.0;          // point-to-plane RMS of the inliers (m)
  double fitness = 0.0;       // inliers (within `distance` of the structure's surface) / source points
  size_t correspondences = 0; // inliers
  double distance = 0.0;      // the correspondence distance used (m)
};

struct IcpResult {
  Eigen::Isometry3d source_to_target = Eigen::Isometry3d::Identity();
  AlignmentQuality quality;  // at the last stage's distance
  int iterations = 0;        // over all stages
  int stages = 0;
};

// kDegenerate when the structure in view does not fix all six degrees of
// freedom; kCancelled. Fewer than 6 partners end ICP early (the quality
// then shows the missing overlap).
Result<IcpResult> PointToPlaneIcp(std::span<const Eigen::Vector3d> source, const IcpTarget& target,
                                  const Eigen::Isometry3d& initial, const IcpOptions& options,
                                  const Progress& progress = {});

// Every k-th point so that `count` remain, evenly over the input; empty
// when the input has no more than `count` points (then use it whole).
std::vector<Eigen::Vector3d> EvenSubset(std::span<const Eigen::Vector3d> points, size_t count);

AlignmentQuality EvaluateAlignment(std::span<const Eigen::Vector3d> source, const IcpTarget& target,
                                   const Eigen::Isometry3d& source_to_target, double distance, int threads = 0);

}  // namespace asbuilt::registration
