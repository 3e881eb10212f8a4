#include "tools/asbuilt_cloud/cloud_commands.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/geometry/cloud_statistics.h"
#include "core/geometry/duplicate_removal.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/morton_order.h"
#include "core/geometry/normal_estimation.h"
#include "core/geometry/statistical_outlier_removal.h"
#include "core/geometry/voxel_downsample.h"
#include "core/io/cloud_io.h"

namespace asbuilt::tools {

namespace {

// True once StderrProgress drew a line that a log message should not overwrite.
bool g_progress_line_open = false;

void EndProgressLine() {
  if (g_progress_line_open) std::fputc('\n', stderr);
  g_progress_line_open = false;
}

std::vector<std::string> ChannelNames(const PointCloud& c) {
  std::vector<std::string> names = {"xyz"};
  if (c.has_normals()) names.push_back("normals");
  if (c.has_curvature()) names.push_back("curvature");
  if (c.has_colors()) names.push_back("rgb");
  if (c.has_intensity()) names.push_back("intensity");
  if (c.has_labels()) names.push_back("label");
  if (c.has_object_ids()) names.push_back("object_id");
  if (c.has_original_index()) names.push_back("original_index");
  for (const auto& f : c.extra_fields()) {
    names.push_back(f.name() + ":" + std::string(ScalarTypeName(f.type())));
  }
  return names;
}

Result<io::ReadResult> Read(const std::string& path, io::ReadOptions options, bool drop) {
  if (drop) options.non_finite = io::NonFinitePolicy::kDrop;
  const auto start = std::chrono::steady_clock::now();
  auto result = io::ReadPointCloud(path, options);
  if (!result.ok()) return result;
  EndProgressLine();
  spdlog::info("read {}: {} points ({}) in {:.2f} s", path, result->cloud.size(), result->report.format,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (const auto& w : result->report.warnings) spdlog::warn("{}: {}", path, w);
  return result;
}

}  // namespace

Progress StderrProgress() {
  if (!::isatty(STDERR_FILENO)) return Progress();  // logs only, when not a terminal
  auto last_stage = std::make_shared<std::string>();
  return Progress(
      [last_stage](std::string_view stage, double fraction) {
        if (*last_stage != stage) EndProgressLine();
        *last_stage = std::string(stage);
        std::fprintf(stderr, "\r%-20.*s %5.1f %%", static_cast<int>(stage.size()), stage.data(),
                     100.0 * fraction);
        g_progress_line_open = true;
        if (fraction >= 1.0) EndProgressLine();
        std::fflush(stderr);
        return true;
      },
      std::chrono::milliseconds(250));
}

Status RunInfo(InfoArgs args) {
  auto read = Read(args.input, args.read, args.drop_non_finite);
  if (!read.ok()) return read.error();
  const PointCloud& cloud = read->cloud;
  const Bounds3d b = cloud.GlobalBounds();
  nlohmann::json j;
  j["file"] = args.input;
  j["format"] = read->report.format;
  j["declared_points"] = read->report.declared_points;
  j["points"] = cloud.size();
  j["non_finite_dropped"] = read->report.non_finite_dropped;
  j["attributes"] = ChannelNames(cloud);
  j["kept_fields"] = read->report.kept_fields;
  j["warnings"] = read->report.warnings;
  j["bytes_per_point"] = cloud.BytesPerPoint();
  j["origin"] = {cloud.origin().x(), cloud.origin().y(), cloud.origin().z()};
  j["bounds_min"] = {b.min.x(), b.min.y(), b.min.z()};
  j["bounds_max"] = {b.max.x(), b.max.y(), b.max.z()};
  j["crs"] = cloud.coordinate_system().crs;
  j["unit"] = std::string(LengthUnitName(cloud.coordinate_system().unit));
  if (!args.skip_scale && cloud.size() >= 20) {
    const KdTree tree(cloud.positions());
    auto scale = EstimateCloudScale(cloud, tree);
    if (scale.ok()) {
      j["spacing_m"] = scale->spacing;
      j["noise_m"] = scale->noise;
      j["auto_normal_radius_m"] = AutoRadius(*scale, NeighborhoodOptions{}.target_normal_error_deg);
    }
  }
  if (args.json) {
    fmt::print("{}\n", j.dump(2));
    return Status::Ok();
  }
  fmt::print("file          {}\n", args.input);
  fmt::print("format        {}\n", read->report.format);
  fmt::print("points        {} (declared {}, non-finite dropped {})\n", cloud.size(),
             read->report.declared_points, read->report.non_finite_dropped);
  fmt::print("attributes    {}\n", fmt::join(ChannelNames(cloud), " "));
  fmt::print("memory        {} bytes/point\n", cloud.BytesPerPoint());
  fmt::print("bounds min    {:.4f} {:.4f} {:.4f}\n", b.min.x(), b.min.y(), b.min.z());
  fmt::print("bounds max    {:.4f} {:.4f} {:.4f}\n", b.max.x(), b.max.y(), b.max.z());
  fmt::print("size          {:.3f} x {:.3f} x {:.3f}\n", b.size().x(), b.size().y(), b.size().z());
  fmt::print("crs           {} ({})\n", cloud.coordinate_system().crs.empty() ? "local" : cloud.coordinate_system().crs,
             LengthUnitName(cloud.coordinate_system().unit));
  if (j.contains("spacing_m")) {
    fmt::print("spacing       {:.2f} mm\n", 1000.0 * j["spacing_m"].get<double>());
    fmt::print("noise         {:.2f} mm\n", 1000.0 * j["noise_m"].get<double>());
    fmt::print("normal radius {:.2f} mm (auto)\n", 1000.0 * j["auto_normal_radius_m"].get<double>());
  }
  return Status::Ok();
}

Status RunConvert(ConvertArgs args) {
  auto read = Read(args.input, args.read, args.drop_non_finite);
  if (!read.ok()) return read.error();
  io::WriteOptions w;
  if (args.ascii) w.encoding = io::Encoding::kAscii;
  if (args.compressed) w.encoding = io::Encoding::kBinaryCompressed;
  if (args.big_endian) w.encoding = io::Encoding::kBinaryBigEndian;
  if (args.force_double) w.precision = io::CoordinatePrecision::kFloat64;
  w.text.columns = args.write_columns;
  w.progress = args.read.progress;
  if (Status s = io::WritePointCloud(args.output, read->cloud, w); !s.ok()) return s;
  EndProgressLine();
  spdlog::info("wrote {}: {} points", args.output, read->cloud.size());
  return Status::Ok();
}

Status RunPreprocess(PreprocessArgs args, const Progress& progress) {
  // Refuse absurd parameters before reading a large file, not after.
  if (!(args.voxel >= 0.0) || !std::isfinite(args.voxel)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "--voxel: voxel_size must be a positive length in metres (0 = off), got " +
                         std::to_string(args.voxel));
  }
  auto read = Read(args.input, args.read, args.drop_non_finite);
  if (!read.ok()) return read.error();
  PointCloud cloud = std::move(read->cloud);
  if (args.dedup) {
    auto r = FindNearDuplicates(cloud, {.tolerance = args.dedup_tolerance}, progress);
    if (!r.ok()) return r.error();
    spdlog::info("duplicates: removed {} (tolerance {:.3f} mm)", r->removed, 1000 * r->tolerance);
    cloud = cloud.Gather(r->kept);
  }
  if (args.voxel > 0.0) {
    auto r = VoxelDownsample(cloud, {.voxel_size = args.voxel}, progress);
    if (!r.ok()) return r.error();
    spdlog::info("voxel grid {:.1f} mm: {} -> {} points", 1000 * args.voxel, cloud.size(), r->size());
    cloud = std::move(*r);
  }
  if (args.sor) {
    const KdTree tree(cloud.positions());
    auto r = FindStatisticalOutliers(cloud, tree, {.k = args.sor_k, .std_ratio = args.sor_std, .threads = args.threads}, progress);
    if (!r.ok()) return r.error();
    spdlog::info("outliers (k={}, {}σ): removed {} (threshold {:.2f} mm)", args.sor_k, args.sor_std,
                 r->outliers, 1000 * r->threshold);
    cloud = cloud.Gather(r->inliers);
  }
  if (args.sort) {
    if (Status s = SortMorton(cloud, progress); !s.ok()) return s;
  }
  if (args.normals) {
    NormalOptions n;
    n.threads = args.threads;
    if (args.normals_k > 0) {
      n.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
      n.neighborhood.k = args.normals_k;
    } else if (args.normals_radius > 0.0) {
      n.neighborhood.mode = NeighborhoodOptions::Mode::kRadius;
      n.neighborhood.radius = args.normals_radius;
    }
    auto r = EstimateNormals(cloud, n, progress);
    if (!r.ok()) return r.error();
    EndProgressLine();
    spdlog::info("normals: radius {:.2f} mm, mean {:.1f} neighbours, {} widened to the nearest in "
                 "sparse parts, {} without a normal; spacing {:.2f} mm, noise {:.2f} mm",
                 1000 * r->radius, r->mean_neighbors, r->sparse_fallback, r->invalid,
                 1000 * r->scale.spacing, 1000 * r->scale.noise);
  }
  io::WriteOptions w;
  w.progress = progress;
  if (Status s = io::WritePointCloud(args.output, cloud, w); !s.ok()) return s;
  EndProgressLine();
  spdlog::info("wrote {}: {} points", args.output, cloud.size());
  return Status::Ok();
}

}  // namespace asbuilt::tools
