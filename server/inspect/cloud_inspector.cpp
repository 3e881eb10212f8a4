#include "server/inspect/cloud_inspector.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "asbuilt/v1/datasets.pb.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "core/io/cloud_io.h"
#include "server/inspect/content_sniffer.h"
#include "server/inspect/utf8_text.h"

namespace asbuilt::inspect {

namespace {

constexpr std::string_view kExpected = "a point cloud (PLY, LAS, PCD or XYZ/CSV text)";

// The name DatasetMetadata.format uses for a cloud format.
std::string FormatName(io::CloudFormat format) {
  if (format == io::CloudFormat::kText) return "xyz";
  return std::string(io::CloudFormatName(format));
}

// Content that cannot be a cloud at all gets "looks like ..., not a point
// cloud" before any reader sees it (a text reader would otherwise try to
// parse an IFC file as numbers).
bool CannotBeCloud(ContentKind kind) {
  switch (kind) {
    case ContentKind::kPly: case ContentKind::kLas: case ContentKind::kLaz:
    case ContentKind::kPcd: case ContentKind::kE57: case ContentKind::kText:
      return false;
    default:
      return true;
  }
}

std::vector<std::string> AttributeNames(const PointCloud& cloud) {
  std::vector<std::string> names;
  if (cloud.has_normals()) names.emplace_back("normal");
  if (cloud.has_curvature()) names.emplace_back("curvature");
  if (cloud.has_colors()) names.emplace_back("rgb");
  if (cloud.has_intensity()) names.emplace_back("intensity");
  if (cloud.has_labels()) names.emplace_back("label");
  if (cloud.has_object_ids()) names.emplace_back("object_id");
  for (const auto& field : cloud.extra_fields()) names.push_back(field.name());
  return names;
}

void SetVec(v1::Vec3d* out, const Eigen::Vector3d& v) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

// max_points distinct indices below n, uniformly at random (Floyd's
// algorithm: no O(n) permutation of a 10M-point cloud), sorted so the
// gather reads memory in order.
std::vector<uint32_t> RandomSubset(size_t n, size_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::unordered_set<uint32_t> chosen;
  chosen.reserve(count * 2);
  for (size_t j = n - count; j < n; ++j) {
    std::uniform_int_distribution<size_t> pick(0, j);
    const auto t = static_cast<uint32_t>(pick(rng));
    if (!chosen.insert(t).second) chosen.insert(static_cast<uint32_t>(j));
  }
  std::vector<uint32_t> out(chosen.begin(), chosen.end());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Result<double> EstimateSampledSpacing(const PointCloud& cloud, size_t max_points,
                                      const Progress& progress) {
  if (max_points < 20) {
    return MakeError(ErrorCode::kInvalidArgument, "spacing sample: max_points must be >= 20");
  }
  if (cloud.size() < 20) return 0.0;
  PointCloud sample(cloud.origin());
  double scale = 1.0;
  if (cloud.size() > max_points) {
    const std::vector<uint32_t> indices = RandomSubset(cloud.size(), max_points, 0x5eed5eedULL);
    sample.positions().reserve(indices.size());
    for (const uint32_t i : indices) sample.positions().push_back(cloud.positions()[i]);
    scale = std::sqrt(static_cast<double>(max_points) / static_cast<double>(cloud.size()));
  } else {
    sample.positions() = cloud.positions();
  }
  const KdTree tree(sample.positions());
  CloudScaleOptions options;
  options.max_samples = 10000;  // the median settles long before; keeps 10M-point files quick
  auto estimate = EstimateCloudScale(sample, tree, options, progress);
  if (!estimate.ok()) {
    if (estimate.error().code == ErrorCode::kDegenerate) return 0.0;  // e.g. all points coincide
    return estimate.error();
  }
  return estimate->spacing * scale;
}

Result<v1::DatasetMetadata> InspectPointCloud(const std::filesystem::path& file,
                                              const Progress& progress) {
  auto content = SniffContent(file);
  if (!content.ok()) return content.error();
  if (*content == ContentKind::kEmpty) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": byte 0: file is empty");
  }
  if (CannotBeCloud(*content)) return WrongKindError(file, *content, kExpected);
  auto format = io::DetectCloudFormat(file.string());
  if (!format.ok()) return format.error();

  io::ReadOptions options;
  options.progress = progress.Sub(0.0, 0.8);
  auto read = io::ReadPointCloud(file.string(), options);
  if (!read.ok()) return read.error();
  const PointCloud& cloud = read->cloud;
  if (cloud.empty()) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": the file holds no points");
  }

  v1::DatasetMetadata metadata;
  metadata.set_format(FormatName(*format));
  v1::PointCloudMetadata* details = metadata.mutable_point_cloud();
  details->set_point_count(cloud.size());
  const Bounds3d bounds = cloud.GlobalBounds();
  SetVec(details->mutable_bounds()->mutable_min(), bounds.min);
  SetVec(details->mutable_bounds()->mutable_max(), bounds.max);
  for (const std::string& name : AttributeNames(cloud)) {
    details->add_attribute_names(SanitizeUtf8(name));
  }
  const std::string& crs = cloud.coordinate_system().crs;
  details->set_crs(SanitizeUtf8(crs));
  const double extent = std::max(bounds.min.cwiseAbs().maxCoeff(), bounds.max.cwiseAbs().maxCoeff());
  details->set_georeferenced(!crs.empty() || extent > kGeoreferencedThresholdM);

  auto spacing = EstimateSampledSpacing(cloud, kMaxSpacingSamplePoints, progress.Sub(0.8, 1.0));
  if (!spacing.ok()) return spacing.error();
  details->set_mean_spacing(*spacing);
  if (!progress.Update("inspect", 1.0)) return MakeError(ErrorCode::kCancelled, "cancelled");
  return metadata;
}

}  // namespace asbuilt::inspect
