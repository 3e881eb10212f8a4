// Scan-to-design registration (issue 7, step 2) beside Open3D's FPFH + Fast
// Global Registration + point-to-plane ICP, on the same data in one run.
//
//   asbuilt-bench-registration [--points 2000000] [--seed 2026] [--threads 0] [--feature-voxel 0] [--fgr-only | --ransac-only]
//
// Data: the generated MEP ceiling (core/synth/mep_ceiling_scene.h), its
// design (structure boxes + MEP) and its multi-station scan in the scanner
// frame, with the truth scan_to_design. AsBuilt runs RegisterScanToDesign in
// FGR and RANSAC modes. Open3D gets what a user would give it: the scan and
// the design samples (structure + MEP for the coarse step, structure only
// for ICP, as ours) in the same local frames, voxelised at the feature voxel
// AsBuilt derived, normals at 2 voxels, FPFH at 5 voxels, FGR with the same
// correspondence distance, then one point-to-plane ICP at 0.3 m (the
// proto's default) and one at 0.02 m. Both results are scored the same way:
// rotation error and worst displacement over the scan's bounds against the
// truth (after the coarse step: "c. deg", "c. mm"; at the end), and AsBuilt's
// point-to-plane RMSE / fitness at 0.02 m.
//
// Open3D's headers are in /usr/include (found without flags) and its
// library comes with asbuilt_bench_references; no other bench file sees them.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/FastGlobalRegistration.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/registration/design_sampling.h"
#include "core/registration/point_to_plane_icp.h"
#include "core/registration/scan_registration.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::bench {
namespace {

namespace o3r = open3d::pipelines::registration;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Score {
  double angle_deg = 0.0;
  double worst_mm = 0.0;
  double rmse_mm = 0.0;
  double fitness = 0.0;
};

// The frames RegisterScanToDesign uses: the scan's finite centroid, the design's centre.
struct Frames {
  Eigen::Vector3d scan_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d design_origin = Eigen::Vector3d::Zero();
  Eigen::Isometry3d ToGlobal(const Eigen::Isometry3d& local) const {
    return Eigen::Translation3d(design_origin) * local * Eigen::Translation3d(-scan_origin);
  }
  Eigen::Isometry3d ToLocal(const Eigen::Isometry3d& global) const {
    return Eigen::Translation3d(-design_origin) * global * Eigen::Translation3d(scan_origin);
  }
};

struct Data {
  synth::MepCeilingScene scene;
  Frames frames;
  std::vector<Eigen::Vector3d> scan_local;       // all finite scan points
  std::vector<Eigen::Vector3d> icp_source;       // scan voxels at the ICP voxel
  std::unique_ptr<registration::IcpTarget> structure;  // design structure samples (scoring)
  PointCloud structure_cloud;
};

Score ScoreOf(const Data& d, const Eigen::Isometry3d& scan_to_design) {
  Score s;
  const Eigen::Isometry3d& truth = d.scene.scan_to_design;
  s.angle_deg = Eigen::AngleAxisd(scan_to_design.linear() * truth.linear().transpose()).angle() * 180.0 / M_PI;
  const Bounds3d b = d.scene.scan.GlobalBounds();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? b.max.x() : b.min.x(), (c & 2) ? b.max.y() : b.min.y(),
                            (c & 4) ? b.max.z() : b.min.z());
    s.worst_mm = std::max(s.worst_mm, 1000.0 * (scan_to_design * p - truth * p).norm());
  }
  const auto q = registration::EvaluateAlignment(d.icp_source, *d.structure, d.frames.ToLocal(scan_to_design), 0.02);
  s.rmse_mm = 1000.0 * q.rmse;
  s.fitness = q.fitness;
  return s;
}

std::shared_ptr<open3d::geometry::PointCloud> ToOpen3d(const std::vector<Eigen::Vector3d>& points) {
  auto cloud = std::make_shared<open3d::geometry::PointCloud>();
  cloud->points_ = points;
  return cloud;
}

std::vector<Eigen::Vector3d> LocalPoints(const PointCloud& cloud, const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.positions()[i].allFinite()) out.push_back(cloud.GlobalPosition(i) - origin);
  }
  return out;
}

Data Prepare(size_t points, uint64_t seed) {
  synth::MepCeilingOptions options;
  options.target_points = static_cast<int64_t>(points);
  auto scene = synth::BuildMepCeilingScene(options, seed);
  if (!scene.ok()) {
    fmt::print(stderr, "scene: {}\n", scene.error().ToString());
    std::exit(1);
  }
  Data d;
  d.scene = std::move(*scene);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (size_t i = 0; i < d.scene.scan.size(); ++i) {
    if (d.scene.scan.positions()[i].allFinite()) {
      sum += d.scene.scan.positions()[i].cast<double>();
      ++n;
    }
  }
  d.frames.scan_origin = d.scene.scan.origin() + sum / static_cast<double>(n);
  d.frames.design_origin = registration::DefaultDesignOrigin(d.scene.design);
  d.scan_local = LocalPoints(d.scene.scan, d.frames.scan_origin);
  const registration::RegistrationOptions defaults;
  d.icp_source = ToOpen3d(d.scan_local)->VoxelDownSample(defaults.icp_voxel_size)->points_;
  registration::DesignSamplingOptions sampling;
  sampling.spacing = defaults.design_spacing;
  sampling.origin = d.frames.design_origin;
  d.structure_cloud = std::move(*registration::SampleStructure(d.scene.design, sampling));
  d.structure = std::make_unique<registration::IcpTarget>(d.structure_cloud.positions(), d.structure_cloud.normals(),
                                                          defaults.design_spacing);
  return d;
}

void PrintRow(const std::string& name, double coarse_s, double fine_s, const Score& coarse, const Score& s) {
  fmt::print("{:<36} {:>8.2f} {:>8.2f} {:>8.2f} {:>10.3f} {:>10.0f} {:>10.4f} {:>9.2f} {:>8.2f} {:>8.3f}\n", name,
             coarse_s, fine_s, coarse_s + fine_s, coarse.angle_deg, coarse.worst_mm, s.angle_deg, s.worst_mm,
             s.rmse_mm, s.fitness);
}

double RunAsBuilt(const Data& d, registration::RegistrationMode mode, int threads, double feature_voxel,
                  const std::string& name) {
  registration::RegistrationOptions options;
  options.mode = mode;
  options.threads = threads;
  options.feature_voxel_size = feature_voxel;
  auto report = registration::RegisterScanToDesign(d.scene.scan, d.scene.design, options);
  if (!report.ok()) {
    fmt::print("{:<34} failed: {}\n", name, report.error().ToString());
    return 0.05;
  }
  const double prepare = report->seconds_prepare;
  PrintRow(name, prepare + report->coarse.seconds, report->fine.seconds, ScoreOf(d, report->coarse_scan_to_design),
           ScoreOf(d, report->scan_to_design));
  fmt::print("{:<34} feature voxel {:.3f} m, {} scan / {} design feature points, {} mutual, {} tuple-tested; "
             "{} ICP points, {} ICP iterations\n",
             "", report->feature_voxel_size, report->scan_feature_points, report->design_feature_points,
             report->feature_matches, report->tuple_matches, report->icp_points, report->fine.iterations);
  for (const std::string& note : report->notes) fmt::print("{:<34} note: {}\n", "", note);
  return report->feature_voxel_size;
}

std::shared_ptr<open3d::geometry::PointCloud> Open3dFeatureCloud(const std::vector<Eigen::Vector3d>& points,
                                                                 double voxel,
                                                                 std::shared_ptr<o3r::Feature>& feature) {
  auto down = ToOpen3d(points)->VoxelDownSample(voxel);
  down->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(2.0 * voxel, 30));
  feature = o3r::ComputeFPFHFeature(*down, open3d::geometry::KDTreeSearchParamHybrid(5.0 * voxel, 100));
  return down;
}

void RunOpen3d(const Data& d, double voxel) {
  const Clock::time_point start = Clock::now();
  // The coarse target, as ours: structure + MEP samples at half the voxel.
  registration::DesignSamplingOptions sampling;
  sampling.spacing = 0.5 * voxel;
  sampling.origin = d.frames.design_origin;
  const PointCloud structure = std::move(*registration::SampleStructure(d.scene.design, sampling));
  const PointCloud mep = std::move(*registration::SampleMepComponents(d.scene.design, sampling));
  std::vector<Eigen::Vector3d> target = LocalPoints(structure, d.frames.design_origin);
  const std::vector<Eigen::Vector3d> mep_points = LocalPoints(mep, d.frames.design_origin);
  target.insert(target.end(), mep_points.begin(), mep_points.end());
  std::shared_ptr<o3r::Feature> source_feature, target_feature;
  const auto source_down = Open3dFeatureCloud(d.scan_local, voxel, source_feature);
  const auto target_down = Open3dFeatureCloud(target, voxel, target_feature);
  o3r::FastGlobalRegistrationOption fgr_option(1.4, true, true, 1.5 * voxel, 64, 0.95, 1000);
  const o3r::RegistrationResult fgr = o3r::FastGlobalRegistrationBasedOnFeatureMatching(
      *source_down, *target_down, *source_feature, *target_feature, fgr_option);
  const double coarse_s = Since(start);
  Eigen::Isometry3d coarse(fgr.transformation_);
  const Score coarse_score = ScoreOf(d, d.frames.ToGlobal(coarse));

  // ICP onto the structure samples with their exact normals.
  auto icp_target = std::make_shared<open3d::geometry::PointCloud>();
  for (size_t i = 0; i < d.structure_cloud.size(); ++i) {
    icp_target->points_.push_back(d.structure_cloud.positions()[i].cast<double>());
    icp_target->normals_.push_back(d.structure_cloud.normals()[i].cast<double>());
  }
  const auto icp_source = ToOpen3d(d.icp_source);
  const Clock::time_point icp_start = Clock::now();
  const o3r::RegistrationResult icp_wide =
      o3r::RegistrationICP(*icp_source, *icp_target, 0.3, fgr.transformation_,
                           o3r::TransformationEstimationPointToPlane(), o3r::ICPConvergenceCriteria(1e-6, 1e-6, 50));
  const double wide_s = Since(icp_start);
  const o3r::RegistrationResult icp_fine =
      o3r::RegistrationICP(*icp_source, *icp_target, 0.02, icp_wide.transformation_,
                           o3r::TransformationEstimationPointToPlane(), o3r::ICPConvergenceCriteria(1e-6, 1e-6, 50));
  const double fine_s = Since(icp_start);
  PrintRow("Open3D FGR + ICP 0.3 m", coarse_s, wide_s, coarse_score,
           ScoreOf(d, d.frames.ToGlobal(Eigen::Isometry3d(icp_wide.transformation_))));
  PrintRow("Open3D FGR + ICP 0.3 m, then 0.02 m", coarse_s, fine_s, coarse_score,
           ScoreOf(d, d.frames.ToGlobal(Eigen::Isometry3d(icp_fine.transformation_))));
  fmt::print("{:<34} FGR: {} correspondences kept, fitness {:.3f}, inlier RMSE {:.1f} mm; "
             "ICP 0.3 m inlier RMSE {:.2f} mm (point-to-point)\n",
             "", fgr.correspondence_set_.size(), fgr.fitness_, 1000.0 * fgr.inlier_rmse_, 1000.0 * icp_wide.inlier_rmse_);
}

}  // namespace
}  // namespace asbuilt::bench

int main(int argc, char** argv) {
  CLI::App app{"Scan-to-design registration: AsBuilt vs Open3D FGR + point-to-plane ICP"};
  size_t points = 2'000'000;
  uint64_t seed = 2026;
  int threads = 0;
  double feature_voxel = 0.0;
  bool fgr_only = false;
  bool ransac_only = false;
  app.add_option("--points", points, "scan points of the generated MEP ceiling");
  app.add_option("--feature-voxel", feature_voxel, "feature voxel (m) of both; 0 = the one AsBuilt derives");
  app.add_flag("--fgr-only", fgr_only, "AsBuilt's FGR mode only");
  app.add_flag("--ransac-only", ransac_only, "AsBuilt's RANSAC mode only");
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--threads", threads, "AsBuilt threads (0 = all cores; Open3D uses OpenMP's default)");
  CLI11_PARSE(app, argc, argv);

  using namespace asbuilt::bench;
  const Clock::time_point start = Clock::now();
  const Data d = Prepare(points, seed);
  fmt::print("MEP ceiling: {} scan points, {} design components, {} structural elements (scene {:.1f} s)\n",
             d.scene.scan.size(), d.scene.design.components.size(), d.scene.design.structure.size(), Since(start));
  fmt::print("scored against the truth; RMSE (point-to-plane) and fitness at 0.02 m on {} scan voxels\n",
             d.icp_source.size());
  fmt::print("{:<36} {:>8} {:>8} {:>8} {:>10} {:>10} {:>10} {:>9} {:>8} {:>8}\n", "method", "coarse s", "fine s",
             "total s", "c. deg", "c. mm", "angle deg", "worst mm", "rmse mm", "fitness");
  const double voxel = ransac_only ? 0.0
                                   : RunAsBuilt(d, asbuilt::registration::RegistrationMode::kFgrIcp, threads,
                                                feature_voxel, "AsBuilt FGR + staged ICP");
  if (fgr_only) return 0;
  RunAsBuilt(d, asbuilt::registration::RegistrationMode::kRansacIcp, threads, feature_voxel,
             "AsBuilt RANSAC + staged ICP");
  if (ransac_only) return 0;
  RunOpen3d(d, voxel);
  return 0;
}
