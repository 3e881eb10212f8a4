// The whole reconstruction of a photo set: EXIF and GPS (image_geotags.h),
// the sparse model on the ENU frame (sparse_reconstruction.h), and the
// dense cloud (dense_reconstruction.h); what the reconstruct job and the
// benchmark run. Progress: geotags 0-2 %, sparse 2-45 %, dense 45-100 %.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/dense_reconstruction.h"
#include "core/reconstruction/image_geotags.h"
#include "core/reconstruction/sparse_reconstruction.h"

namespace asbuilt::reconstruction {

struct ReconstructionOptions {
  GeotagOptions geotags;
  SparseOptions sparse;
  bool dense = true;
  DenseOptions dense_options;
  double output_voxel_size_m = 0.0;  // thin the dense cloud to this grid; 0 = keep all
};

struct ReconstructionResult {
  GeotagSet geotags;
  SparseResult sparse;
  std::optional<DenseResult> dense;
  PointCloud dense_cloud;   // the model's frame (ENU metres when georeferenced), crs set
  PointCloud sparse_cloud;  // the sparse model's points, same frame
  std::string crs;          // "ENU:lat,lon,h", or "" when the scale is unknown
  std::vector<StageTime> times;  // every stage, in order
};

// `workspace`: an empty or missing folder for COLMAP's files. Errors are
// those of the stages (see their headers); bad images name the file.
Result<ReconstructionResult> ReconstructImages(const std::vector<std::filesystem::path>& images,
                                               const std::filesystem::path& workspace,
                                               const ReconstructionOptions& options, const Progress& progress = {});

// The sparse model's points as a cloud (COLMAP's colours, the reprojection
// error as the extra field "error", track length as "track").
PointCloud SparseModelToCloud(const ColmapModel& model, const std::string& crs);

}  // namespace asbuilt::reconstruction
