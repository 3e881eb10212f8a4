#include "core/geometry/preprocess_pipeline.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <numeric>
#include <utility>

#include "core/geometry/kdtree.h"
#include "core/geometry/morton_order.h"
#include "core/geometry/voxel_downsample.h"

namespace asbuilt {
namespace {

// Relative cost per point of each step, in units of a binary read, measured
// roughly on scanner clouds: they only weight the progress fraction.
constexpr double kFiniteWork = 0.05;
constexpr double kDuplicateWork = 1.5;
constexpr double kVoxelWork = 0.6;
constexpr double kOutlierWork = 2.0;
constexpr double kAutoNormalWork = 5.0;
constexpr double kFixedNormalWork = 4.0;
constexpr double kSortWork = 0.4;
constexpr double kMeasureWork = 0.5;

Error Cancelled(const std::string& step) { return MakeError(ErrorCode::kCancelled, step + ": cancelled"); }

bool NormalsMeasureScale(const PreprocessOptions& o) {
  return o.estimate_normals && o.normals.neighborhood.mode == NeighborhoodOptions::Mode::kAuto;
}

// The steps in run order with their weights. The sort runs before the
// normals: the permutation depends on positions only, so the output is the
// same as sorting last, and the normals' k-d tree queries run 1.6-3x faster
// on a spatially sorted cloud.
std::vector<std::pair<std::string, double>> PlannedSteps(const PreprocessOptions& o) {
  std::vector<std::pair<std::string, double>> steps;
  steps.emplace_back("finite", kFiniteWork);
  if (o.remove_duplicates) steps.emplace_back("duplicates", kDuplicateWork);
  if (o.voxel_size > 0.0) steps.emplace_back("voxel", kVoxelWork);
  if (o.remove_outliers) steps.emplace_back("outliers", kOutlierWork);
  if (o.morton_sort) steps.emplace_back("sort", kSortWork);
  if (o.estimate_normals) steps.emplace_back("normals", NormalsMeasureScale(o) ? kAutoNormalWork : kFixedNormalWork);
  if (o.measure_scale) steps.emplace_back("measure", NormalsMeasureScale(o) ? 0.0 : kMeasureWork);
  return steps;
}

// Maps each step's own progress (under whatever stage names the core
// function uses) to its stage name and its share of the chain, and keeps the
// reported fraction from going back (parallel loops may deliver their chunk
// counts slightly out of order).
class ChainProgress {
 public:
  ChainProgress(const Progress& parent, const std::vector<std::pair<std::string, double>>& steps)
      : parent_(parent), last_(std::make_shared<Last>()) {
    double total = 0.0;
    for (const auto& [name, work] : steps) total += work;
    double at = 0.0;
    for (const auto& [name, work] : steps) {
      const double share = total > 0.0 ? work / total : 0.0;
      ranges_.push_back({name, at, at + share});
      at += share;
    }
  }

  // A Progress for one step; its Update returns false once the parent's did.
  Progress For(const std::string& stage) const {
    const Range range = Find(stage);
    return Progress(
        [parent = parent_, last = last_, range](std::string_view, double fraction) {
          double overall = range.begin + (range.end - range.begin) * std::clamp(fraction, 0.0, 1.0);
          {
            std::lock_guard lock(last->mutex);
            overall = std::max(overall, last->fraction);
            last->fraction = overall;
          }
          return parent.Update(range.name, overall);
        },
        std::chrono::milliseconds(0));  // the parent throttles
  }

  // Reports the start of a step; false when cancelled.
  bool Begin(const std::string& stage) const { return For(stage).Update(stage, 0.0); }
  bool End(const std::string& stage) const { return For(stage).Update(stage, 1.0); }

 private:
  struct Range {
    std::string name;
    double begin = 0.0;
    double end = 0.0;
  };
  struct Last {
    std::mutex mutex;
    double fraction = 0.0;
  };
  Range Find(const std::string& stage) const {
    for (const Range& r : ranges_) {
      if (r.name == stage) return r;
    }
    return {stage, 1.0, 1.0};
  }

  Progress parent_;
  std::shared_ptr<Last> last_;
  std::vector<Range> ranges_;
};

class StepTimer {
 public:
  StepTimer(PreprocessReport& report, std::string name, size_t points_in) : report_(report) {
    step_.name = std::move(name);
    step_.points_in = points_in;
  }
  void Skip(std::string reason) {
    step_.skipped = true;
    step_.skip_reason = std::move(reason);
  }
  void Done(size_t points_out) {
    step_.points_out = points_out;
    step_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    report_.steps.push_back(std::move(step_));
  }

 private:
  PreprocessReport& report_;
  PreprocessStep step_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

Error InStep(const std::string& step, const Error& e) {
  return e.code == ErrorCode::kCancelled ? e : MakeError(e.code, step + ": " + e.message);
}

Status RunFinite(PointCloud& cloud, const PreprocessOptions& o, PreprocessReport& report) {
  StepTimer timer(report, "finite", cloud.size());
  const auto& pts = cloud.positions();
  std::vector<uint32_t> finite;
  finite.reserve(pts.size());
  size_t first_bad = pts.size();
  for (size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].allFinite()) {
      finite.push_back(static_cast<uint32_t>(i));
    } else if (first_bad == pts.size()) {
      first_bad = i;
    }
  }
  report.non_finite = pts.size() - finite.size();
  if (report.non_finite > 0 && !o.drop_non_finite) {
    return MakeError(ErrorCode::kInvalidData,
                     std::to_string(report.non_finite) + " of " + std::to_string(pts.size()) +
                         " points have a NaN/Inf coordinate (the first is point " + std::to_string(first_bad) +
                         "); drop_non_finite drops them");
  }
  if (finite.empty()) {
    return MakeError(ErrorCode::kInvalidData,
                     "all " + std::to_string(pts.size()) + " points have a NaN/Inf coordinate");
  }
  if (report.non_finite > 0) cloud = cloud.Gather(finite);
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunDuplicates(PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain,
                     PreprocessReport& report) {
  StepTimer timer(report, "duplicates", cloud.size());
  auto found = FindNearDuplicates(cloud, o.duplicates, chain.For("duplicates"));
  if (!found.ok()) return InStep("duplicates", found.error());
  if (found->removed > 0) cloud = cloud.Gather(found->kept);
  found->kept.clear();
  found->kept.shrink_to_fit();
  report.duplicates = std::move(found.value());
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunVoxel(PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain, PreprocessReport& report) {
  StepTimer timer(report, "voxel", cloud.size());
  auto grid = VoxelDownsample(cloud, {.voxel_size = o.voxel_size}, chain.For("voxel"));
  if (!grid.ok()) return InStep("voxel", grid.error());
  cloud = std::move(grid.value());
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunOutliers(PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain,
                   PreprocessReport& report) {
  StepTimer timer(report, "outliers", cloud.size());
  OutlierOptions options = o.outliers;
  options.threads = o.threads;
  if (cloud.size() <= static_cast<size_t>(std::max(options.k, 0))) {
    timer.Skip("k = " + std::to_string(options.k) + " needs more than k points, the cloud has " +
               std::to_string(cloud.size()));
    timer.Done(cloud.size());
    return Status::Ok();
  }
  const KdTree tree(cloud.positions());
  auto found = FindStatisticalOutliers(cloud, tree, options, chain.For("outliers"));
  if (!found.ok()) return InStep("outliers", found.error());
  if (found->outliers > 0) cloud = cloud.Gather(found->inliers);
  found->inliers.clear();
  found->inliers.shrink_to_fit();
  report.outliers = std::move(found.value());
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunSort(PointCloud& cloud, const ChainProgress& chain, PreprocessReport& report) {
  StepTimer timer(report, "sort", cloud.size());
  if (Status s = SortMorton(cloud, chain.For("sort")); !s.ok()) return InStep("sort", s.error());
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunNormals(PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain,
                  PreprocessReport& report) {
  StepTimer timer(report, "normals", cloud.size());
  NormalOptions options = o.normals;
  options.threads = o.threads;
  const KdTree tree(cloud.positions());
  auto normals = EstimateNormals(cloud, tree, options, chain.For("normals"));
  if (!normals.ok()) {
    // Too few points or all in one spot: no normal is defined, which is a
    // property of this cloud, not a failure of the job.
    if (normals.error().code != ErrorCode::kDegenerate) return InStep("normals", normals.error());
    cloud.normals().clear();
    cloud.curvature().clear();
    timer.Skip(normals.error().message);
  } else {
    report.normals = normals.value();
    if (NormalsMeasureScale(o)) report.scale = normals->scale;
  }
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunMeasure(PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain,
                  PreprocessReport& report) {
  StepTimer timer(report, "measure", cloud.size());
  if (!report.scale) {
    const KdTree tree(cloud.positions());
    auto scale = EstimateCloudScale(cloud, tree, {.threads = o.threads}, chain.For("measure"));
    if (scale.ok()) {
      report.scale = scale.value();
    } else if (scale.error().code == ErrorCode::kDegenerate) {
      report.scale_skip_reason = scale.error().message;
      timer.Skip(scale.error().message);
    } else {
      return InStep("measure", scale.error());
    }
  }
  timer.Done(cloud.size());
  return Status::Ok();
}

Status RunStep(const std::string& step, PointCloud& cloud, const PreprocessOptions& o, const ChainProgress& chain,
               PreprocessReport& report) {
  if (step == "finite") return RunFinite(cloud, o, report);
  if (step == "duplicates") return RunDuplicates(cloud, o, chain, report);
  if (step == "voxel") return RunVoxel(cloud, o, chain, report);
  if (step == "outliers") return RunOutliers(cloud, o, chain, report);
  if (step == "sort") return RunSort(cloud, chain, report);
  if (step == "normals") return RunNormals(cloud, o, chain, report);
  if (step == "measure") return RunMeasure(cloud, o, chain, report);
  return MakeError(ErrorCode::kInternal, "preprocess: unknown step " + step);
}

}  // namespace

double PreprocessWork(const PreprocessOptions& options) {
  double total = 0.0;
  for (const auto& [name, work] : PlannedSteps(options)) total += work;
  return total;
}

Result<PreprocessReport> RunPreprocess(PointCloud& cloud, const PreprocessOptions& options,
                                       const Progress& progress) {
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "preprocess: the cloud has no points");
  if (!cloud.origin().allFinite()) {
    return MakeError(ErrorCode::kInvalidData, "preprocess: the cloud's origin is not finite");
  }
  // Channel sizes must agree (kInternal); non-finite positions are the
  // "finite" step's business.
  if (Status s = cloud.Validate(); !s.ok() && s.error().code == ErrorCode::kInternal) {
    return InStep("preprocess", s.error());
  }
  const auto steps = PlannedSteps(options);
  const ChainProgress chain(progress, steps);
  PreprocessReport report;
  report.input_points = cloud.size();
  if (options.morton_sort && !cloud.has_original_index()) {
    cloud.original_index().resize(cloud.size());
    std::iota(cloud.original_index().begin(), cloud.original_index().end(), 0u);
  }
  for (const auto& [step, work] : steps) {
    if (!chain.Begin(step)) return Cancelled(step);
    if (Status s = RunStep(step, cloud, options, chain, report); !s.ok()) return s.error();
    if (!chain.End(step)) return Cancelled(step);
  }
  report.output_points = cloud.size();
  return report;
}

void StoreOriginalIndexAsField(PointCloud& cloud) {
  if (!cloud.has_original_index() || cloud.FindField("original_index") != nullptr) return;
  ScalarField& field = cloud.AddField("original_index", ScalarType::kUInt32);
  for (size_t i = 0; i < cloud.size(); ++i) field.Set(i, cloud.original_index()[i]);
}

}  // namespace asbuilt
