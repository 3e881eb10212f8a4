#include "core/registration/scan_registration.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <span>

#include "core/geometry/voxel_downsample.h"
#include "core/registration/design_sampling.h"
#include "core/registration/fast_global_registration.h"
#include "core/registration/feature_matching.h"
#include "core/registration/fpfh_features.h"
#include "core/registration/point_to_plane_icp.h"
#include "core/registration/ransac_prerejective.h"
#include "core/registration/registration_options.h"

namespace asbuilt::registration {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The scan's finite points in a local frame centred on their centroid.
struct LocalScan {
  PointCloud cloud;
  size_t skipped = 0;
};

Result<LocalScan> PrepareScan(const PointCloud& scan) {
  if (scan.empty()) return MakeError(ErrorCode::kInvalidData, "registration: the scan is empty");
  LocalScan out;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t finite = 0;
  for (const Eigen::Vector3f& p : scan.positions()) {
    if (p.allFinite()) {
      sum += p.cast<double>();
      ++finite;
    }
  }
  out.skipped = scan.size() - finite;
  if (finite == 0) {
    return MakeError(ErrorCode::kInvalidData,
                     fmt::format("registration: none of the scan's {} points is finite", scan.size()));
  }
  const Eigen::Vector3d centre = scan.origin() + sum / static_cast<double>(finite);
  out.cloud = PointCloud(centre);
  out.cloud.positions().reserve(finite);
  const Eigen::Vector3d shift = scan.origin() - centre;
  for (const Eigen::Vector3f& p : scan.positions()) {
    if (p.allFinite()) out.cloud.positions().push_back((shift + p.cast<double>()).cast<float>());
  }
  return out;
}

// Local (scan frame -> design frame) from global, and back.
Eigen::Isometry3d ToLocal(const Eigen::Isometry3d& global, const Eigen::Vector3d& scan_origin,
                          const Eigen::Vector3d& design_origin) {
  return Eigen::Translation3d(-design_origin) * global * Eigen::Translation3d(scan_origin);
}
Eigen::Isometry3d ToGlobal(const Eigen::Isometry3d& local, const Eigen::Vector3d& scan_origin,
                           const Eigen::Vector3d& design_origin) {
  return Eigen::Translation3d(design_origin) * local * Eigen::Translation3d(-scan_origin);
}

Result<std::vector<Eigen::Vector3d>> IcpSource(const PointCloud& local_scan, const RegistrationOptions& options,
                                               const Progress& progress) {
  auto voxels = VoxelDownsample(local_scan, VoxelOptions{options.icp_voxel_size}, progress);
  if (!voxels.ok()) return voxels.error();
  std::vector<Eigen::Vector3d> points;
  points.reserve(voxels->size());
  for (const Eigen::Vector3f& p : voxels->positions()) points.push_back(p.cast<double>());
  std::vector<Eigen::Vector3d> kept = EvenSubset(points, options.max_icp_points);
  return kept.empty() ? points : kept;
}

Error NoOverlap(const AlignmentQuality& q, double min_fraction) {
  return MakeError(ErrorCode::kFailedPrecondition,
                   fmt::format("scan does not overlap the design: {:.1f} % of points within {} m of its structure "
                               "(at least {:.1f} % needed)",
                               100.0 * q.fitness, q.distance, 100.0 * min_fraction));
}

RegistrationStep StepFrom(std::string method, const AlignmentQuality& q, int iterations, double seconds) {
  RegistrationStep s;
  s.method = std::move(method);
  s.rmse = q.rmse;
  s.fitness = q.fitness;
  s.correspondences = q.correspondences;
  s.distance = q.distance;
  s.iterations = iterations;
  s.seconds = seconds;
  return s;
}

// The design's coarse target: structure (+ MEP) samples at the feature voxel.
Result<PointCloud> CoarseTarget(const bim::DesignModel& design, const Eigen::Vector3d& origin, double voxel,
                                bool with_mep, size_t& mep_points) {
  DesignSamplingOptions sampling;
  sampling.spacing = 0.5 * voxel;
  sampling.origin = origin;
  auto target = SampleStructure(design, sampling);
  if (!target.ok()) return target.error();
  mep_points = 0;
  if (with_mep && !design.components.empty()) {
    auto mep = SampleMepComponents(design, sampling);
    if (!mep.ok()) return mep.error();
    mep_points = mep->size();
    for (size_t i = 0; i < mep->size(); ++i) {
      target->positions().push_back(mep->positions()[i]);
      target->normals().push_back(mep->normals()[i]);
      target->object_ids().push_back(-1);
      target->labels().push_back(-1);
    }
  }
  return target;
}

// The design's coarse-target surface area (m^2), from a sparse sampling.
Result<double> DesignSurfaceArea(const bim::DesignModel& design, bool with_mep) {
  DesignSamplingOptions sparse;
  sparse.spacing = 0.25;
  auto structure = SampleStructure(design, sparse);
  if (!structure.ok()) return structure.error();
  double count = static_cast<double>(structure->size());
  if (with_mep) {
    auto mep = SampleMepComponents(design, sparse);
    if (!mep.ok()) return mep.error();
    count += static_cast<double>(mep->size());
  }
  return count * sparse.spacing * sparse.spacing;
}

// The feature voxel: the option, or 5 cm grown until the scan's voxels and
// the design's surface (area / voxel^2 cells) both fit max_feature_points
// (a surface's voxel count falls with the square of the voxel).
Result<double> DeriveFeatureVoxel(const PointCloud& local_scan, const bim::DesignModel& design,
                                  const RegistrationOptions& options) {
  if (options.feature_voxel_size > 0.0) return options.feature_voxel_size;
  auto area = DesignSurfaceArea(design, options.coarse_with_mep);
  if (!area.ok()) return area.error();
  const double max_points = static_cast<double>(options.max_feature_points);
  double voxel = std::max(0.05, 1.1 * std::sqrt(*area / max_points));
  for (int attempt = 0; attempt < 6; ++attempt) {
    auto voxels = VoxelDownsample(local_scan, VoxelOptions{voxel});
    if (!voxels.ok()) return voxels.error();
    if (voxels->size() <= options.max_feature_points) break;
    voxel *= 1.05 * std::sqrt(static_cast<double>(voxels->size()) / max_points);
  }
  return voxel;
}

struct CoarseOutcome {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  std::string method;
  int iterations = 0;
  std::vector<Eigen::Isometry3d> alternatives;  // further poses worth an ICP trial (FGR's wider mu levels)
};

// FGR's last pose and three of its wider mu levels (evenly spread).
std::vector<Eigen::Isometry3d> FgrAlternatives(const std::vector<Eigen::Isometry3d>& levels) {
  std::vector<Eigen::Isometry3d> out;
  const size_t n = levels.size();
  for (const size_t k : {n * 3 / 4, n / 2, n / 4}) {
    if (n >= 4 && k + 1 < n) out.push_back(levels[k]);
  }
  return out;
}

// Runs ICP on an even subset from the coarse pose and from each alternative
// and keeps the start whose ICP ends with the most structure within the last
// distance: on a column grid, a pose one bay off also converges, to fewer
// inliers. Returns the index (0 = the coarse pose, k = alternative k - 1).
Result<size_t> ChooseStart(const CoarseOutcome& coarse, std::span<const Eigen::Vector3d> source,
                           const IcpTarget& target, IcpOptions icp, const Progress& progress) {
  if (coarse.alternatives.empty()) return size_t{0};
  const std::vector<Eigen::Vector3d> few = EvenSubset(source, icp.early_stage_points);
  const std::span<const Eigen::Vector3d> subset = few.empty() ? source : std::span<const Eigen::Vector3d>(few);
  icp.early_stage_points = 0;
  size_t best = 0;
  double best_fitness = -1.0;
  for (size_t k = 0; k <= coarse.alternatives.size(); ++k) {
    const Eigen::Isometry3d& start = k == 0 ? coarse.local : coarse.alternatives[k - 1];
    const double share = 1.0 / static_cast<double>(coarse.alternatives.size() + 1);
    auto trial = PointToPlaneIcp(subset, target, start, icp, progress.Sub(k * share, (k + 1) * share));
    if (!trial.ok()) {
      if (trial.error().code == ErrorCode::kCancelled) return trial.error();
      continue;  // a degenerate start is no candidate
    }
    if (trial->quality.fitness > best_fitness + 0.01) {
      best_fitness = trial->quality.fitness;
      best = k;
    }
  }
  return best;
}

Result<CoarseOutcome> RunFgr(const FeatureCloud& scan_fc, const FeatureCloud& design_fc, const ResolvedOptions& r,
                             double global_distance, RegistrationReport& report, const Progress& progress) {
  auto mutual = MutualFeatureMatches(scan_fc.features, design_fc.features, progress.Sub(0.0, 0.5));
  if (!mutual.ok()) return mutual.error();
  report.feature_matches = mutual->size();
  TupleOptions tuples;
  tuples.scale = r.raw.fgr_tuple_scale;
  tuples.max_tuples = r.raw.fgr_max_tuples;
  tuples.seed = r.raw.seed;
  if (mutual->size() < 3) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("scan does not overlap the design: {} mutual FPFH matches between {} scan and {} "
                                 "design feature points (at least 3 needed)",
                                 mutual->size(), scan_fc.points.size(), design_fc.points.size()));
  }
  std::vector<Correspondence> kept = TupleTest(*mutual, scan_fc.points, design_fc.points, tuples);
  report.tuple_matches = kept.size();
  if (kept.size() < 30) {
    report.notes.push_back(fmt::format("FGR: only {} tuple-tested matches; used all {} mutual matches", kept.size(),
                                       mutual->size()));
    kept = *mutual;
  }
  FgrOptions fgr;
  fgr.iterations = r.global_iterations;
  fgr.max_correspondence_distance = global_distance;
  auto result = OptimizeFgr(scan_fc.points, design_fc.points, kept, fgr, progress.Sub(0.5, 1.0));
  if (!result.ok()) return result.error();
  report.global_inliers = result->inliers;
  return CoarseOutcome{result->source_to_target, "fgr (fpfh)", result->iterations,
                       FgrAlternatives(result->level_poses)};
}

Result<CoarseOutcome> RunRansac(const FeatureCloud& scan_fc, const FeatureCloud& design_fc,
                                const ResolvedOptions& r, double global_distance, RegistrationReport& report,
                                const Progress& progress) {
  RansacOptions ransac;
  ransac.iterations = r.global_iterations;
  ransac.max_correspondence_distance = global_distance;
  ransac.seed = r.raw.seed;
  auto result = RansacPrerejective(scan_fc, design_fc, ransac, progress);
  if (!result.ok() && result.error().code == ErrorCode::kDegenerate) {
    return MakeError(ErrorCode::kFailedPrecondition, "scan does not overlap the design: " + result.error().message);
  }
  if (!result.ok()) return result.error();
  report.global_inliers = result->inliers;
  return CoarseOutcome{result->source_to_target, "ransac prerejective (fpfh)", r.global_iterations, {}};
}

// FPFH on both sides, then FGR or RANSAC: the pose in local frames.
Result<CoarseOutcome> GlobalRegistration(const LocalScan& scan, const bim::DesignModel& design,
                                         const Eigen::Vector3d& design_origin, const ResolvedOptions& r,
                                         RegistrationReport& report, const Progress& progress) {
  const Clock::time_point start = Clock::now();
  auto voxel = DeriveFeatureVoxel(scan.cloud, design, r.raw);
  if (!voxel.ok()) return voxel.error();
  const FeatureScale scale = ForFeatureVoxel(r.raw, *voxel);
  report.feature_voxel_size = scale.voxel;
  FeatureOptions features{scale.voxel, scale.normal_radius, scale.feature_radius, r.raw.threads};
  auto scan_fc = BuildFeatureCloud(scan.cloud, features, progress.Sub(0.0, 0.4));
  if (!scan_fc.ok()) return scan_fc.error();
  auto target = CoarseTarget(design, design_origin, scale.voxel, r.raw.coarse_with_mep, report.design_mep_points);
  if (!target.ok()) return target.error();
  auto design_fc = BuildFeatureCloud(*target, features, progress.Sub(0.4, 0.7));
  if (!design_fc.ok()) return design_fc.error();
  report.scan_feature_points = scan_fc->points.size();
  report.design_feature_points = design_fc->points.size();
  report.seconds_features = SecondsSince(start);
  if (r.raw.mode == RegistrationMode::kRansacIcp) {
    return RunRansac(*scan_fc, *design_fc, r, scale.global_distance, report, progress.Sub(0.7, 1.0));
  }
  return RunFgr(*scan_fc, *design_fc, r, scale.global_distance, report, progress.Sub(0.7, 1.0));
}

std::string MethodName(RegistrationMode mode) {
  switch (mode) {
    case RegistrationMode::kFgrIcp: return "fgr+icp";
    case RegistrationMode::kRansacIcp: return "ransac+icp";
    case RegistrationMode::kIcpOnly: return "icp";
    case RegistrationMode::kNone: return "none";
  }
  return "unknown";
}

}  // namespace

std::string_view RegistrationModeName(RegistrationMode mode) {
  switch (mode) {
    case RegistrationMode::kFgrIcp: return "fgr_icp";
    case RegistrationMode::kRansacIcp: return "ransac_icp";
    case RegistrationMode::kIcpOnly: return "icp_only";
    case RegistrationMode::kNone: return "none";
  }
  return "unknown";
}

Result<RegistrationReport> RegisterScanToDesign(const PointCloud& scan, const bim::DesignModel& design,
                                                const RegistrationOptions& options, const Progress& progress) {
  const Clock::time_point start = Clock::now();
  auto resolved = ResolveOptions(options);
  if (!resolved.ok()) return resolved.error();
  const ResolvedOptions& r = *resolved;
  auto local_scan = PrepareScan(scan);
  if (!local_scan.ok()) return local_scan.error();
  RegistrationReport report;
  report.mode = options.mode;
  report.method = MethodName(options.mode);
  report.scan_points = local_scan->cloud.size();
  report.skipped_non_finite = local_scan->skipped;
  if (report.skipped_non_finite > 0) {
    report.notes.push_back(fmt::format("{} non-finite scan points skipped", report.skipped_non_finite));
  }
  if (design.structure.empty()) {
    if (options.mode != RegistrationMode::kNone) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       "registration: the design has no structural elements (walls, columns, beams, slabs) to "
                       "register the scan to");
    }
    report.notes.push_back("the design has no structure: identity kept, not evaluated");
    report.seconds_total = SecondsSince(start);
    return report;
  }
  const Eigen::Vector3d scan_origin = local_scan->cloud.origin();
  const Eigen::Vector3d design_origin = DefaultDesignOrigin(design);

  // The ICP target (structure) and source (scan voxels).
  DesignSamplingOptions sampling;
  sampling.spacing = options.design_spacing;
  sampling.origin = design_origin;
  auto structure = SampleStructure(design, sampling);
  if (!structure.ok()) return structure.error();
  report.design_structure_points = structure->size();
  if (structure->empty()) {
    return MakeError(ErrorCode::kFailedPrecondition, "registration: the design's structural elements have no surface");
  }
  const IcpTarget target(std::move(structure->positions()), std::move(structure->normals()), options.design_spacing);
  auto source = IcpSource(local_scan->cloud, options, progress.Sub(0.0, 0.05));
  if (!source.ok()) return source.error();
  report.icp_points = source->size();
  report.seconds_prepare = SecondsSince(start);

  // Coarse.
  const Clock::time_point coarse_start = Clock::now();
  CoarseOutcome coarse;
  if (options.mode == RegistrationMode::kFgrIcp || options.mode == RegistrationMode::kRansacIcp) {
    auto global = GlobalRegistration(*local_scan, design, design_origin, r, report, progress.Sub(0.05, 0.6));
    if (!global.ok()) return global.error();
    coarse = std::move(*global);
    // A box-shaped floor's structure fits nearly as well after half a turn
    // about any of its axes through the design's centre (the local origin;
    // upside down the floor slab takes the soffit's place): RANSAC ended
    // there on the generated ceiling (76 % vs 88 % inliers), so those twins
    // of the coarse pose get an ICP trial too.
    for (int axis = 2; axis >= 0; --axis) {
      coarse.alternatives.push_back(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(axis)) * coarse.local);
    }
  } else {
    const Eigen::Isometry3d start_pose =
        options.mode == RegistrationMode::kIcpOnly ? options.initial_scan_to_design : Eigen::Isometry3d::Identity();
    coarse.local = ToLocal(start_pose, scan_origin, design_origin);
    coarse.method = options.mode == RegistrationMode::kIcpOnly ? "initial pose" : "identity";
  }
  IcpOptions icp;
  icp.max_correspondence_distance = r.icp_max_distance;
  icp.min_correspondence_distance = options.icp_min_correspondence_distance;
  icp.max_iterations = r.icp_max_iterations;
  icp.relative_rmse = r.icp_relative_rmse;
  icp.threads = options.threads;
  auto chosen = ChooseStart(coarse, *source, target, icp, progress.Sub(0.6, 0.75));
  if (!chosen.ok()) return chosen.error();
  if (*chosen > 0) {
    coarse.local = coarse.alternatives[*chosen - 1];
    report.notes.push_back(fmt::format("coarse: alternative start {} of {} (a wider FGR level or a half-turn twin "
                                       "of the coarse pose) gave the better ICP fit and was kept",
                                       *chosen, coarse.alternatives.size()));
  }
  const AlignmentQuality coarse_quality =
      EvaluateAlignment(*source, target, coarse.local, r.icp_max_distance, options.threads);
  report.coarse = StepFrom(coarse.method, coarse_quality, coarse.iterations, SecondsSince(coarse_start));
  report.coarse_scan_to_design = ToGlobal(coarse.local, scan_origin, design_origin);
  if (coarse_quality.fitness < options.min_overlap_fraction || coarse_quality.correspondences < 6) {
    return NoOverlap(coarse_quality, options.min_overlap_fraction);
  }

  // Fine.
  Eigen::Isometry3d local = coarse.local;
  if (options.mode == RegistrationMode::kNone) {
    report.fine = StepFrom("none", EvaluateAlignment(*source, target, local, options.icp_min_correspondence_distance,
                                                     options.threads), 0, 0.0);
  } else {
    const Clock::time_point icp_start = Clock::now();
    auto fine = PointToPlaneIcp(*source, target, local, icp, progress.Sub(0.75, 1.0));
    if (!fine.ok() && fine.error().code == ErrorCode::kDegenerate) {
      return MakeError(ErrorCode::kDegenerate,
                       fmt::format("registration failed after {}: {}; the coarse pose is likely wrong (try another "
                                   "mode or a finer feature_voxel_size)",
                                   coarse.method, fine.error().message));
    }
    if (!fine.ok()) return fine.error();
    local = fine->source_to_target;
    report.fine = StepFrom("point-to-plane icp", fine->quality, fine->iterations, SecondsSince(icp_start));
  }
  if (report.fine.fitness < options.min_overlap_fraction) {
    AlignmentQuality q;
    q.fitness = report.fine.fitness;
    q.distance = report.fine.distance;
    return NoOverlap(q, options.min_overlap_fraction);
  }
  report.scan_to_design = ToGlobal(local, scan_origin, design_origin);
  report.seconds_total = SecondsSince(start);
  progress.Update("registration: icp", 1.0);
  return report;
}

}  // namespace asbuilt::registration
