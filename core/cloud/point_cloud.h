// The point cloud of AsBuilt.
//
// Positions are stored as float offsets from a double-precision origin, so a
// georeferenced cloud (x = 500 000 m, y = 4 000 000 m) keeps sub-millimetre
// precision at 12 bytes a point: a float's rounding error stays below 0.5 mm
// for offsets up to kMaxLocalOffset (8192 m). Readers pick the origin from the
// data and refuse a cloud that would not fit.
//
// Every other attribute is an optional channel, either empty or exactly
// size() long. Bytes per point: 12 for positions, +12 normals, +4 curvature,
// +6 colour (16 bit, as LAS stores it), +4 intensity, +4 class label,
// +4 object id, +4 original index, + the size of each extra field.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/scalar_field.h"
#include "core/common/error.h"

namespace asbuilt {

// Largest |local offset| that keeps the float rounding error <= 0.49 mm.
inline constexpr double kMaxLocalOffset = 8192.0;

enum class LengthUnit : uint8_t { kMetre, kMillimetre, kFoot, kUsSurveyFoot, kUnknown };
std::string_view LengthUnitName(LengthUnit unit);
// Inverse of LengthUnitName, lenient: "Meter", "m", "ft", "us-ft"...; else kUnknown.
LengthUnit ParseLengthUnit(std::string_view name);
double MetresPerUnit(LengthUnit unit);  // NaN for kUnknown

// The frame a cloud's global coordinates are expressed in.
struct CoordinateSystem {
  std::string crs;  // "EPSG:32633", a WKT string, "ENU:lat,lon,h", or "" for a local frame
  LengthUnit unit = LengthUnit::kMetre;
};

struct Rgb16 {
  uint16_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb16&, const Rgb16&) = default;
};

// Axis-aligned bounds in double precision. Empty when min > max.
struct Bounds3d {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return (min.array() > max.array()).any(); }
  void Extend(const Eigen::Vector3d& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  Eigen::Vector3d size() const { return empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(max - min); }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
};

class PointCloud {
 public:
  PointCloud() = default;
  explicit PointCloud(const Eigen::Vector3d& origin) : origin_(origin) {}

  size_t size() const { return positions_.size(); }
  bool empty() const { return positions_.empty(); }

  // --- positions -----------------------------------------------------------
  const Eigen::Vector3d& origin() const { return origin_; }
  // Moves the origin; local offsets are recomputed in double so global
  // positions do not change (beyond float rounding of the new offsets).
  void SetOrigin(const Eigen::Vector3d& origin);
  // True when `global` can be stored as a float offset from origin().
  bool FitsLocal(const Eigen::Vector3d& global) const;

  std::vector<Eigen::Vector3f>& positions() { return positions_; }
  const std::vector<Eigen::Vector3f>& positions() const { return positions_; }
  Eigen::Vector3d GlobalPosition(size_t i) const { return origin_ + positions_[i].cast<double>(); }
  Eigen::Vector3f LocalFromGlobal(const Eigen::Vector3d& global) const {
    return (global - origin_).cast<float>();
  }
  // Appends a point given in global coordinates (no other channel is touched).
  void AddGlobal(const Eigen::Vector3d& global) { positions_.push_back(LocalFromGlobal(global)); }

  // --- optional channels: empty, or size() long ----------------------------
  std::vector<Eigen::Vector3f>& normals() { return normals_; }
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }
  std::vector<float>& curvature() { return curvature_; }
  const std::vector<float>& curvature() const { return curvature_; }
  std::vector<Rgb16>& colors() { return colors_; }
  const std::vector<Rgb16>& colors() const { return colors_; }
  std::vector<float>& intensity() { return intensity_; }
  const std::vector<float>& intensity() const { return intensity_; }
  // Per-point class (e.g. LAS classification, a synth class id); -1 = none.
  std::vector<int32_t>& labels() { return labels_; }
  const std::vector<int32_t>& labels() const { return labels_; }
  // Per-point object/instance id; -1 = none.
  std::vector<int32_t>& object_ids() { return object_ids_; }
  const std::vector<int32_t>& object_ids() const { return object_ids_; }
  // Index of each point in the file it was read from, kept when the cloud is
  // reordered (e.g. spatially sorted on ingest).
  std::vector<uint32_t>& original_index() { return original_index_; }
  const std::vector<uint32_t>& original_index() const { return original_index_; }

  bool has_normals() const { return !normals_.empty(); }
  bool has_curvature() const { return !curvature_.empty(); }
  bool has_colors() const { return !colors_.empty(); }
  bool has_intensity() const { return !intensity_.empty(); }
  bool has_labels() const { return !labels_.empty(); }
  bool has_object_ids() const { return !object_ids_.empty(); }
  bool has_original_index() const { return !original_index_.empty(); }

  // Attributes not interpreted by the core, kept for round trips.
  std::vector<ScalarField>& extra_fields() { return extra_fields_; }
  const std::vector<ScalarField>& extra_fields() const { return extra_fields_; }
  ScalarField* FindField(std::string_view name);
  const ScalarField* FindField(std::string_view name) const;
  ScalarField& AddField(std::string name, ScalarType type);  // sized to size()

  CoordinateSystem& coordinate_system() { return coordinate_system_; }
  const CoordinateSystem& coordinate_system() const { return coordinate_system_; }

  // --- whole-cloud operations ----------------------------------------------
  void Reserve(size_t n);
  // Resizes positions and every enabled channel.
  void Resize(size_t n);
  Bounds3d GlobalBounds() const;
  Eigen::AlignedBox3f LocalBounds() const;

  // Subset / reorder of every channel: out[i] = this[indices[i]].
  PointCloud Gather(std::span<const uint32_t> indices) const;
  // A cloud with the same origin, frame and (empty) set of channels.
  PointCloud EmptyLike() const;

  size_t BytesPerPoint() const;
  // Channel sizes agree and positions are finite; names the first fault.
  Status Validate() const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Eigen::Vector3f> normals_;
  std::vector<float> curvature_;
  std::vector<Rgb16> colors_;
  std::vector<float> intensity_;
  std::vector<int32_t> labels_;
  std::vector<int32_t> object_ids_;
  std::vector<uint32_t> original_index_;
  std::vector<ScalarField> extra_fields_;
  CoordinateSystem coordinate_system_;
};

}  // namespace asbuilt
