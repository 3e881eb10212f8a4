#include "core/io/las/las_write_plan.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/io/las/las_fields.h"
#include "core/io/las/las_point_layout.h"

namespace asbuilt::io::las {

namespace {

int MaxOfField(const PointCloud& cloud, std::string_view name) {
  const ScalarField* f = cloud.FindField(name);
  if (f == nullptr) return 0;
  double m = 0;
  for (size_t i = 0; i < f->size(); ++i) m = std::max(m, f->Get(i));
  return static_cast<int>(std::min(m, 255.0));
}

bool AnyBit(const PointCloud& cloud, std::string_view name, uint32_t bit) {
  const ScalarField* f = cloud.FindField(name);
  if (f == nullptr) return false;
  for (size_t i = 0; i < f->size(); ++i) {
    const double v = f->Get(i);
    if (v >= 0 && v < 256 && (static_cast<uint32_t>(v) & bit)) return true;
  }
  return false;
}

}  // namespace

LasCloudTraits InspectCloud(const PointCloud& cloud) {
  LasCloudTraits t;
  t.point_count = cloud.size();
  t.has_colors = cloud.has_colors();
  t.has_gps_time = cloud.FindField(kGpsTime.name) != nullptr;
  t.has_nir = cloud.FindField(kNir.name) != nullptr;
  for (const auto& w : kWaveFields) t.has_wave |= cloud.FindField(w.name) != nullptr;
  t.has_scanner_channel = cloud.FindField(kScannerChannel.name) != nullptr;
  t.has_overlap_flag = AnyBit(cloud, kClassificationFlags.name, 1u << 3);
  if (cloud.has_labels()) {
    t.min_label = std::numeric_limits<int32_t>::max();
    t.max_label = std::numeric_limits<int32_t>::min();
    for (int32_t l : cloud.labels()) {
      t.min_label = std::min(t.min_label, l);
      t.max_label = std::max(t.max_label, l);
    }
  }
  t.max_return = std::max(MaxOfField(cloud, kReturnNumber.name),
                          MaxOfField(cloud, kNumberOfReturns.name));
  return t;
}

namespace {

// Why the cloud needs a LAS 1.4 format, or "" when a legacy one holds it.
std::string ExtendedReason(const LasCloudTraits& t) {
  if (t.max_label > 31) return "class labels above 31";
  if (t.has_nir) return "a near-infrared (nir) field";
  if (t.has_scanner_channel) return "a scanner_channel field";
  if (t.max_return > 7) return "more than 7 returns per pulse";
  if (t.has_overlap_flag) return "the overlap classification flag";
  if (t.point_count > std::numeric_limits<uint32_t>::max()) return "more than 2^32-1 points";
  return "";
}

}  // namespace

Result<LasFormatChoice> ChoosePointFormat(const LasCloudTraits& t, int forced_minor) {
  if (forced_minor < 0 || forced_minor > 4) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "las_minor_version " + std::to_string(forced_minor) +
                         " is not a LAS 1.x version AsBuilt writes (0 = auto, 1-4)");
  }
  if (t.min_label < -1 || t.max_label > 255) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "class labels range " + std::to_string(t.min_label) + ".." +
                         std::to_string(t.max_label) +
                         "; LAS classification holds 0-255 (-1 = none, written as 0)");
  }
  const std::string reason = ExtendedReason(t);
  if (!reason.empty() && forced_minor != 0 && forced_minor < 4) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "LAS 1." + std::to_string(forced_minor) + " cannot hold " + reason +
                         "; write LAS 1.4 (las_minor_version 4 or 0 = auto)");
  }
  const bool extended = !reason.empty() || forced_minor == 4;
  LasFormatChoice c;
  c.point_format = PointFormatFor(extended, t.has_gps_time, t.has_colors, t.has_nir, t.has_wave);
  const int needed = std::max(MinimumMinorVersion(c.point_format), 2);
  if (forced_minor != 0 && forced_minor < MinimumMinorVersion(c.point_format)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "point format " + std::to_string(c.point_format) +
                         " (the cloud's channels) needs LAS 1." +
                         std::to_string(MinimumMinorVersion(c.point_format)) + ", not 1." +
                         std::to_string(forced_minor));
  }
  c.minor_version = forced_minor != 0 ? forced_minor : needed;
  return c;
}

namespace {

bool FitsInt32(const Bounds3d& bounds, const std::array<double, 3>& offset, double scale) {
  // One unit of margin for the rounding of the quantized value.
  constexpr double kLimit = static_cast<double>(std::numeric_limits<int32_t>::max()) - 1.0;
  for (int a = 0; a < 3; ++a) {
    const double m = std::max(std::abs(bounds.min[a] - offset[a]), std::abs(bounds.max[a] - offset[a]));
    if (!(m / scale <= kLimit)) return false;
  }
  return true;
}

}  // namespace

Result<LasWritePlan> ChooseScaleAndOffset(const Bounds3d& bounds, const Eigen::Vector3d& origin,
                                          double requested_scale, LasWritePlan plan) {
  if (requested_scale != 0.0 && !(std::isfinite(requested_scale) && requested_scale > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "las_scale " + std::to_string(requested_scale) +
                         " must be a positive finite number of metres (0 = auto)");
  }
  if (bounds.empty() || !bounds.min.allFinite() || !bounds.max.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "cloud bounds are empty or not finite");
  }
  const Eigen::Vector3d centre = bounds.center();
  const std::array<std::array<double, 3>, 2> offsets = {
      std::array<double, 3>{origin.x(), origin.y(), origin.z()},
      std::array<double, 3>{std::round(centre.x()), std::round(centre.y()), std::round(centre.z())}};
  const std::vector<double> scales =
      requested_scale != 0.0 ? std::vector<double>{requested_scale}
                             : std::vector<double>{0.0001, 0.001, 0.01};
  for (double s : scales) {
    for (const auto& off : offsets) {
      if (FitsInt32(bounds, off, s)) {
        plan.scale = {s, s, s};
        plan.offset = off;
        return plan;
      }
    }
  }
  const Eigen::Vector3d size = bounds.size();
  return MakeError(ErrorCode::kInvalidArgument,
                   "the cloud spans " + std::to_string(size.maxCoeff()) +
                       " m, too much for 32-bit LAS coordinates at scale " +
                       std::to_string(scales.back()) + " m");
}

Result<LasWritePlan> PlanLasWrite(const PointCloud& cloud, const WriteOptions& options) {
  auto choice = ChoosePointFormat(InspectCloud(cloud), options.las_minor_version);
  if (!choice) return choice.error();
  LasWritePlan plan;
  plan.point_format = choice->point_format;
  plan.minor_version = choice->minor_version;
  return ChooseScaleAndOffset(cloud.GlobalBounds(), cloud.origin(), options.las_scale, plan);
}

}  // namespace asbuilt::io::las
