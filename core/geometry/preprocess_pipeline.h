// The preprocessing chain on a cloud in memory: non-finite points, the
// near-duplicate filter, the voxel grid, statistical outlier removal, PCA
// normals and the Morton sort, each optional, in that order. One
// implementation for the server's preprocess job and `asbuilt-cloud
// preprocess`, so both give the same cloud for the same settings.
//
// Progress is reported under one stage name per step ("finite",
// "duplicates", "voxel", "outliers", "normals", "sort", "measure") with the
// fraction of the whole chain, weighted by the usual cost of each step and
// never going back.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/duplicate_removal.h"
#include "core/geometry/normal_estimation.h"
#include "core/geometry/statistical_outlier_removal.h"

namespace asbuilt {

struct PreprocessOptions {
  // Points with a NaN/Inf coordinate: dropped when true, else kInvalidData
  // naming how many there are and the first one.
  bool drop_non_finite = false;
  bool remove_duplicates = false;
  DuplicateOptions duplicates;  // tolerance 0 = derived (see duplicate_removal.h)
  double voxel_size = 0.0;      // m; 0 = no voxel grid
  bool remove_outliers = false;
  OutlierOptions outliers;
  bool estimate_normals = false;
  NormalOptions normals;
  bool morton_sort = false;
  // Measure spacing and noise of the result (reused from the normals step
  // when that measured them).
  bool measure_scale = true;
  int threads = 0;  // for outliers, normals and the measurement; 0 = all cores
};

struct PreprocessStep {
  std::string name;  // the progress stage name
  size_t points_in = 0;
  size_t points_out = 0;
  double seconds = 0.0;
  // A step the cloud is too small for (e.g. outlier removal with k >= the
  // point count) is skipped instead of failing the whole chain; the reason
  // says why.
  bool skipped = false;
  std::string skip_reason;
};

struct PreprocessReport {
  std::vector<PreprocessStep> steps;  // the steps that were enabled, in run order
  size_t input_points = 0;
  size_t output_points = 0;
  size_t non_finite = 0;                  // points with a NaN/Inf coordinate (dropped)
  std::optional<DuplicateResult> duplicates;  // `kept` cleared; tolerance = the one used
  std::optional<OutlierResult> outliers;      // `inliers` cleared
  std::optional<NormalReport> normals;
  std::optional<CloudScale> scale;        // of the output cloud, when measured
  std::string scale_skip_reason;          // why not, when not
};

// The relative cost of running `options`, in units of reading the cloud
// once from a binary file: lets a caller that also reads and writes weight
// its own progress stages against the chain's.
double PreprocessWork(const PreprocessOptions& options);

// Runs the enabled steps on `cloud` in place. kCancelled when the progress
// callback asked to stop; step errors name the step. When morton_sort is on,
// original_index() ends up holding each point's index in the cloud as given
// (set to 0..n-1 first if the cloud had none).
Result<PreprocessReport> RunPreprocess(PointCloud& cloud, const PreprocessOptions& options,
                                       const Progress& progress = {});

// No writer stores original_index(); as an extra uint32 field of that name
// it survives in PLY, PCD and LAS (extra bytes). No-op when the cloud has no
// original_index or already has such a field.
void StoreOriginalIndexAsField(PointCloud& cloud);

}  // namespace asbuilt
