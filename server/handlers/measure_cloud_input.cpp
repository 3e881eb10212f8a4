#include "server/handlers/measure_cloud_input.h"

#include "core/io/cloud_io.h"

namespace asbuilt::handlers {

Result<PointCloud> ReadInputCloud(const ResolvedInput& input, const Progress& progress) {
  if (input.kind && *input.kind != storage::DatasetKind::kPointCloud) {
    return MakeError(ErrorCode::kFailedPrecondition, DescribeInput(input) + " is not a point cloud");
  }
  io::ReadOptions options;
  options.non_finite = io::NonFinitePolicy::kDrop;
  options.progress = progress;
  auto read = io::ReadPointCloud(input.path.string(), options);
  if (!read.ok()) return MakeError(read.error().code, DescribeInput(input) + ": " + read.error().message);
  return std::move(read->cloud);
}

}  // namespace asbuilt::handlers
