#include "server/handlers/fitting_preparation.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/geometry/duplicate_removal.h"
#include "core/io/cloud_io.h"
#include "core/segmentation/surface_preparation.h"
#include "server/handlers/scratch_file.h"

namespace asbuilt::handlers {
namespace {

// The cache may hold this much; the least recently used preparations go first.
constexpr uint64_t kCacheBudgetBytes = uint64_t{32} << 30;

Result<PointCloud> ReadCloud(const std::filesystem::path& path, const std::string& what, const Progress& progress) {
  io::ReadOptions options;
  options.non_finite = io::NonFinitePolicy::kDrop;  // a fit has no use for a NaN point
  options.progress = progress;
  auto read = io::ReadPointCloud(path.string(), options);
  if (!read.ok()) return MakeError(read.error().code, what + ": " + read.error().message);
  return std::move(read->cloud);
}

std::vector<std::vector<uint32_t>> RegionsFromLabels(const std::vector<int32_t>& labels) {
  int32_t top = -1;
  for (int32_t l : labels) top = std::max(top, l);
  std::vector<std::vector<uint32_t>> regions(static_cast<size_t>(top + 1));
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) regions[static_cast<size_t>(labels[i])].push_back(static_cast<uint32_t>(i));
  }
  return regions;
}

Status Finish(PreparedCloud& prepared, int threads) {
  prepared.tree = std::make_unique<KdTree>(prepared.cloud.positions());
  CloudScaleOptions scale_options;
  scale_options.threads = threads;
  auto scale = EstimateCloudScale(prepared.cloud, *prepared.tree, scale_options);
  if (!scale.ok()) return scale.error();
  prepared.scale = *scale;
  prepared.regions = RegionsFromLabels(prepared.cloud.labels());
  return Status::Ok();
}

Result<PreparedCloud> FromCache(jobs::JobContext& context, const std::string& key, const Progress& progress) {
  auto entry = context.store().GetDerivedBlob(key);
  if (!entry.ok() || !entry->has_value()) return MakeError(ErrorCode::kNotFound, "no cached preparation");
  auto path = context.blobs().Path((*entry)->sha256);
  if (!path.ok()) return path.error();
  auto cloud = ReadCloud(*path, "cached preparation " + key, progress);
  if (!cloud.ok()) return cloud.error();
  if (!cloud->has_normals() || !cloud->has_curvature() || !cloud->has_labels()) {
    return MakeError(ErrorCode::kInvalidData, "cached preparation " + key + " lacks normals, curvature or labels");
  }
  PreparedCloud prepared;
  prepared.cloud = std::move(*cloud);
  prepared.from_cache = true;
  prepared.cache_key = key;
  return prepared;
}

Status Store(jobs::JobContext& context, const PreparedCloud& prepared) {
  ScratchFile file(context.blobs(), context.job().id, "prepared.ply");
  if (auto st = io::WritePointCloud(file.path().string(), prepared.cloud); !st.ok()) return st;
  auto blob = context.blobs().PutFile(file.path());
  if (!blob.ok()) return blob.error();
  storage::DerivedBlobRecord record;
  record.key = prepared.cache_key;
  record.sha256 = blob->sha256;
  record.size = blob->size;
  if (auto st = context.store().PutDerivedBlob(record); !st.ok()) return st;
  (void)context.store().PruneDerivedBlobs(kCacheBudgetBytes);
  return Status::Ok();
}

}  // namespace

std::string FittingPreparationKey(const std::string& input_sha256, const FittingPreparationOptions& o) {
  return fmt::format("fitprep:v1:{}:k{}:s{:.4f}:c{:.6f}:m{}", input_sha256, o.k, o.smoothness_deg,
                     o.curvature_threshold, o.min_region_size);
}

Result<PreparedCloud> PrepareForFitting(jobs::JobContext& context, const ResolvedInput& input,
                                        const FittingPreparationOptions& options, const Progress& progress) {
  const std::string key = FittingPreparationKey(input.sha256, options);
  if (auto cached = FromCache(context, key, progress.Sub(0.0, 0.8)); cached.ok()) {
    if (auto st = Finish(*cached, options.threads); !st.ok()) return st.error();
    return cached;
  } else if (cached.error().code != ErrorCode::kNotFound) {
    spdlog::warn("job {}: cached preparation unusable, preparing again: {}", context.job().id, cached.error().message);
  }
  auto read = ReadCloud(input.path, DescribeInput(input), progress.Sub(0.0, 0.2));
  if (!read.ok()) return read.error();
  if (!progress.Update("duplicates", 0.2)) return MakeError(ErrorCode::kCancelled, "cancelled");
  auto duplicates = FindNearDuplicates(*read, {}, progress.Sub(0.2, 0.3));
  if (!duplicates.ok()) return MakeError(duplicates.error().code, DescribeInput(input) + ": " + duplicates.error().message);
  PreparedCloud prepared;
  prepared.cache_key = key;
  prepared.duplicates_removed = duplicates->removed;
  prepared.cloud = duplicates->removed > 0 ? read->Gather(duplicates->kept) : std::move(*read);
  SurfacePreparationOptions surface;
  surface.regions.k = options.k;
  surface.regions.smoothness_deg = options.smoothness_deg;
  surface.regions.curvature_threshold = options.curvature_threshold;
  surface.regions.min_region_size = options.min_region_size;
  surface.regions.threads = options.threads;
  // Without a tree of ours: it works on a Z-ordered copy (faster on scan-order clouds, same result).
  auto surfaces = PrepareSurfaces(prepared.cloud, surface, progress.Sub(0.3, 0.9));
  if (!surfaces.ok()) return MakeError(surfaces.error().code, DescribeInput(input) + ": " + surfaces.error().message);
  prepared.cloud.labels() = std::move(surfaces->regions.labels);
  if (!progress.Update("cache", 0.9)) return MakeError(ErrorCode::kCancelled, "cancelled");
  if (auto st = Store(context, prepared); !st.ok()) {
    // A full cache or disk does not fail the fit; the next job prepares again.
    spdlog::warn("job {}: preparation not cached: {}", context.job().id, st.error().message);
  }
  if (auto st = Finish(prepared, options.threads); !st.ok()) return st.error();
  return prepared;
}

}  // namespace asbuilt::handlers
