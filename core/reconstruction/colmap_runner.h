// COLMAP 3.8's sparse pipeline driven as subprocesses on a workspace folder:
// feature extraction (CPU SIFT, one camera per folder so images of the same
// physical camera share intrinsics), matching (exhaustive, spatial by the
// EXIF GPS, or sequential), incremental mapping, and model_aligner to the
// ENU camera positions (robust, with a residual threshold). Each stage
// reports progress parsed from COLMAP's log, and stops COLMAP's process
// group when the job is cancelled.
//
// Workspace layout: images/<camera folder>/<name> (links the caller made),
// database.db, sparse/<n>/ (mapper), logs/<stage>.log.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/colmap_log.h"

namespace asbuilt::reconstruction {

enum class MatcherKind { kExhaustive, kSpatial, kSequential };

struct ColmapSettings {
  std::string executable = "colmap";
  int threads = 2;
  int max_image_size = 3200;   // px, longest side for SIFT
  int max_features = 8192;
  std::string camera_model = "SIMPLE_RADIAL";
  MatcherKind matcher = MatcherKind::kExhaustive;
  int spatial_max_neighbors = 30;
  double spatial_max_distance_m = 0.0;  // 0 = no limit
  int sequential_overlap = 10;
  uint32_t random_seed = 1;  // COLMAP's RANSAC and mapper: the same set reconstructs the same way
};

class ColmapRunner {
 public:
  // `images` is the number of images in workspace/images (for progress).
  ColmapRunner(ColmapSettings settings, std::filesystem::path workspace, size_t images);

  const std::filesystem::path& workspace() const { return workspace_; }
  std::filesystem::path database() const { return workspace_ / "database.db"; }
  std::filesystem::path image_dir() const { return workspace_ / "images"; }

  Status ExtractFeatures(const Progress& progress) const;
  Status Match(const Progress& progress) const;
  // The model with the most registered images (the mapper may split the set
  // into several). kDegenerate when no model came out: the images do not
  // overlap enough (or are unrelated).
  Result<std::filesystem::path> Map(const Progress& progress) const;
  // model_aligner onto `reference` ("name x y z" lines, ENU metres) with
  // robust alignment at `max_error_m`; writes the aligned model to
  // `output`. kDegenerate when COLMAP could not align (too few images with
  // a reference, or none within max_error_m).
  Status Align(const std::filesystem::path& model, const std::filesystem::path& reference, double max_error_m,
               const std::filesystem::path& output, const Progress& progress) const;

  // Runs one COLMAP command with the stage's progress parsing; kCancelled,
  // or kFailedPrecondition naming the command and COLMAP's reason.
  Status Run(ColmapStage stage, const std::vector<std::string>& args, const Progress& progress) const;

 private:
  std::vector<std::string> MatcherArgs() const;
  ColmapSettings settings_;
  std::filesystem::path workspace_;
  size_t images_;
};

// True when `executable` is a COLMAP built with CUDA (its banner says
// "with CUDA"; Debian's says "without CUDA"). False when it does not run.
bool ColmapHasCuda(const std::string& executable = "colmap");

}  // namespace asbuilt::reconstruction
