#include "core/cloud/point_cloud.h"
#include "core/common/ascii_text.h"

#include <cctype>
#include <cmath>
#include <limits>

namespace asbuilt {

std::string_view LengthUnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return "metre";
    case LengthUnit::kMillimetre: return "millimetre";
    case LengthUnit::kFoot: return "foot";
    case LengthUnit::kUsSurveyFoot: return "us_survey_foot";
    case LengthUnit::kUnknown: return "unknown";
  }
  return "unknown";
}

LengthUnit ParseLengthUnit(std::string_view name) {
  // Names as PLY/PCD comments, LAS WKT UNIT[...] and users write them.
  const std::string n = AsciiLower(TrimAsciiSpace(name));
  if (n == "metre" || n == "meter" || n == "metres" || n == "meters" || n == "m") return LengthUnit::kMetre;
  if (n == "millimetre" || n == "millimeter" || n == "mm") return LengthUnit::kMillimetre;
  if (n == "us survey foot" || n == "us_survey_foot" || n == "foot_us" || n == "us foot" ||
      n == "foot us" || n == "us-ft" || n == "ftus") {
    return LengthUnit::kUsSurveyFoot;
  }
  if (n == "foot" || n == "feet" || n == "ft" || n == "international foot" || n == "foot_international") {
    return LengthUnit::kFoot;
  }
  return LengthUnit::kUnknown;
}

double MetresPerUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 1.0;
    case LengthUnit::kMillimetre: return 1e-3;
    case LengthUnit::kFoot: return 0.3048;
    case LengthUnit::kUsSurveyFoot: return 1200.0 / 3937.0;
    case LengthUnit::kUnknown: break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void PointCloud::SetOrigin(const Eigen::Vector3d& origin) {
  const Eigen::Vector3d shift = origin_ - origin;
  for (auto& p : positions_) p = (p.cast<double>() + shift).cast<float>();
  origin_ = origin;
}

bool PointCloud::FitsLocal(const Eigen::Vector3d& global) const {
  return ((global - origin_).array().abs() <= kMaxLocalOffset).all();
}

ScalarField* PointCloud::FindField(std::string_view name) {
  for (auto& f : extra_fields_) {
    if (f.name() == name) return &f;
  }
  return nullptr;
}

const ScalarField* PointCloud::FindField(std::string_view name) const {
  return const_cast<PointCloud*>(this)->FindField(name);
}

ScalarField& PointCloud::AddField(std::string name, ScalarType type) {
  extra_fields_.emplace_back(std::move(name), type, size());
  return extra_fields_.back();
}

namespace {
template <typename V>
void ResizeIfEnabled(V& channel, size_t n) {
  if (!channel.empty()) channel.resize(n);
}
template <typename V>
void ReserveIfEnabled(V& channel, size_t n) {
  if (!channel.empty()) channel.reserve(n);
}
template <typename V>
V GatherChannel(const V& channel, std::span<const uint32_t> indices) {
  V out;
  if (channel.empty()) return out;
  out.resize(indices.size());
  for (size_t i = 0; i < indices.size(); ++i) out[i] = channel[indices[i]];
  return out;
}
}  // namespace

void PointCloud::Reserve(size_t n) {
  positions_.reserve(n);
  ReserveIfEnabled(normals_, n);
  ReserveIfEnabled(curvature_, n);
  ReserveIfEnabled(colors_, n);
  ReserveIfEnabled(intensity_, n);
  ReserveIfEnabled(labels_, n);
  ReserveIfEnabled(object_ids_, n);
  ReserveIfEnabled(original_index_, n);
  for (auto& f : extra_fields_) f.Reserve(n);
}

void PointCloud::Resize(size_t n) {
  positions_.resize(n, Eigen::Vector3f::Zero());
  ResizeIfEnabled(normals_, n);
  ResizeIfEnabled(curvature_, n);
  ResizeIfEnabled(colors_, n);
  ResizeIfEnabled(intensity_, n);
  ResizeIfEnabled(labels_, n);
  ResizeIfEnabled(object_ids_, n);
  ResizeIfEnabled(original_index_, n);
  for (auto& f : extra_fields_) f.Resize(n);
}

Bounds3d PointCloud::GlobalBounds() const {
  Bounds3d b;
  if (positions_.empty()) return b;
  const Eigen::AlignedBox3f local = LocalBounds();
  b.min = origin_ + local.min().cast<double>();
  b.max = origin_ + local.max().cast<double>();
  return b;
}

Eigen::AlignedBox3f PointCloud::LocalBounds() const {
  Eigen::AlignedBox3f box;  // empty
  for (const auto& p : positions_) box.extend(p);
  return box;
}

PointCloud PointCloud::Gather(std::span<const uint32_t> indices) const {
  PointCloud out(origin_);
  out.coordinate_system_ = coordinate_system_;
  out.positions_ = GatherChannel(positions_, indices);
  out.normals_ = GatherChannel(normals_, indices);
  out.curvature_ = GatherChannel(curvature_, indices);
  out.colors_ = GatherChannel(colors_, indices);
  out.intensity_ = GatherChannel(intensity_, indices);
  out.labels_ = GatherChannel(labels_, indices);
  out.object_ids_ = GatherChannel(object_ids_, indices);
  out.original_index_ = GatherChannel(original_index_, indices);
  out.extra_fields_.reserve(extra_fields_.size());
  for (const auto& f : extra_fields_) out.extra_fields_.push_back(f.Gather(indices));
  return out;
}

PointCloud PointCloud::EmptyLike() const {
  PointCloud out(origin_);
  out.coordinate_system_ = coordinate_system_;
  for (const auto& f : extra_fields_) out.extra_fields_.emplace_back(f.name(), f.type(), 0);
  return out;
}

size_t PointCloud::BytesPerPoint() const {
  size_t bytes = sizeof(Eigen::Vector3f);
  if (has_normals()) bytes += sizeof(Eigen::Vector3f);
  if (has_curvature()) bytes += sizeof(float);
  if (has_colors()) bytes += sizeof(Rgb16);
  if (has_intensity()) bytes += sizeof(float);
  if (has_labels()) bytes += sizeof(int32_t);
  if (has_object_ids()) bytes += sizeof(int32_t);
  if (has_original_index()) bytes += sizeof(uint32_t);
  for (const auto& f : extra_fields_) bytes += f.element_size();
  return bytes;
}

Status PointCloud::Validate() const {
  const size_t n = size();
  auto check = [n](size_t channel_size, const char* name) -> Status {
    if (channel_size != 0 && channel_size != n) {
      return MakeError(ErrorCode::kInternal, std::string("channel '") + name + "' has " +
                                                 std::to_string(channel_size) + " values for " +
                                                 std::to_string(n) + " points");
    }
    return Status::Ok();
  };
  for (const auto& s : {check(normals_.size(), "normals"), check(curvature_.size(), "curvature"),
                        check(colors_.size(), "colors"), check(intensity_.size(), "intensity"),
                        check(labels_.size(), "labels"), check(object_ids_.size(), "object_ids"),
                        check(original_index_.size(), "original_index")}) {
    if (!s.ok()) return s;
  }
  for (const auto& f : extra_fields_) {
    if (f.size() != n) {
      return MakeError(ErrorCode::kInternal, "field '" + f.name() + "' has " +
                                                 std::to_string(f.size()) + " values for " +
                                                 std::to_string(n) + " points");
    }
  }
  if (!origin_.allFinite()) return MakeError(ErrorCode::kInvalidData, "cloud origin is not finite");
  for (size_t i = 0; i < n; ++i) {
    if (!positions_[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidData, "point " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

}  // namespace asbuilt
