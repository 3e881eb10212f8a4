#include "core/reconstruction/reconstruction_pipeline.h"

#include <fmt/format.h>

#include <chrono>

#include "core/geometry/voxel_downsample.h"
#include "core/io/base/local_frame_builder.h"

namespace asbuilt::reconstruction {
namespace {

using Clock = std::chrono::steady_clock;

Status RunDense(ReconstructionResult& result, const std::filesystem::path& workspace,
                const ReconstructionOptions& options, const Progress& progress) {
  auto dense = MakeDenseReconstructor(options.dense_options);
  if (!dense.ok()) return dense.error();
  auto run = (*dense)->Reconstruct(result.sparse.model, workspace / "images", workspace, progress);
  if (!run.ok()) return run.error();
  result.times.insert(result.times.end(), run->times.begin(), run->times.end());
  PointCloud cloud = FusedPointsToCloud(run->points, result.crs);
  if (options.output_voxel_size_m > 0.0 && !cloud.empty()) {
    const auto start = Clock::now();
    auto thinned = VoxelDownsample(cloud, VoxelOptions{options.output_voxel_size_m});
    if (!thinned.ok()) return thinned.error();
    cloud = std::move(*thinned);
    result.times.push_back({"voxel thinning", std::chrono::duration<double>(Clock::now() - start).count()});
  }
  result.dense_cloud = std::move(cloud);
  result.dense = std::move(*run);
  return Status::Ok();
}

}  // namespace

PointCloud SparseModelToCloud(const ColmapModel& model, const std::string& crs) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& [id, p] : model.points) centre += p.xyz;
  if (!model.points.empty()) centre /= static_cast<double>(model.points.size());
  PointCloud cloud(io::LocalFrameBuilder::OriginNear(centre));
  cloud.coordinate_system().crs = crs;
  cloud.Resize(model.points.size());
  cloud.colors().resize(model.points.size());
  ScalarField& error = cloud.AddField("error", ScalarType::kFloat32);
  ScalarField& track = cloud.AddField("track", ScalarType::kUInt32);
  size_t i = 0;
  for (const auto& [id, p] : model.points) {
    cloud.positions()[i] = cloud.LocalFromGlobal(p.xyz);
    cloud.colors()[i] = Rgb16{static_cast<uint16_t>(p.rgb[0] * 257), static_cast<uint16_t>(p.rgb[1] * 257),
                              static_cast<uint16_t>(p.rgb[2] * 257)};
    error.Set(i, p.error);
    track.Set(i, static_cast<double>(p.track.size()));
    ++i;
  }
  return cloud;
}

Result<ReconstructionResult> ReconstructImages(const std::vector<std::filesystem::path>& images,
                                               const std::filesystem::path& workspace,
                                               const ReconstructionOptions& options, const Progress& progress) {
  ReconstructionResult result;
  auto start = Clock::now();
  auto geotags = ReadGeotags(images, options.geotags, progress.Sub(0.0, 0.02));
  if (!geotags.ok()) return geotags.error();
  result.geotags = std::move(*geotags);
  result.times.push_back({"read EXIF", std::chrono::duration<double>(Clock::now() - start).count()});
  auto sparse = ReconstructSparse(result.geotags, workspace, options.sparse, progress.Sub(0.02, 0.45));
  if (!sparse.ok()) return sparse.error();
  result.sparse = std::move(*sparse);
  result.times.insert(result.times.end(), result.sparse.times.begin(), result.sparse.times.end());
  if (result.sparse.georeferenced) result.crs = result.geotags.frame->CrsText();
  result.sparse_cloud = SparseModelToCloud(result.sparse.model, result.crs);
  if (options.dense) {
    if (auto st = RunDense(result, workspace, options, progress.Sub(0.45, 1.0)); !st.ok()) return st.error();
  }
  return result;
}

}  // namespace asbuilt::reconstruction
