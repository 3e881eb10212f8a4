// Appends points read in global (file) coordinates to a PointCloud, choosing
// the cloud's origin so that float offsets keep millimetre precision. Readers
// that know the bounds up front (LAS) pass them; others let the first point
// decide. A point that would not fit is an error naming the byte offset.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/cloud/point_cloud.h"
#include "core/io/base/file_reader.h"

namespace asbuilt::io {

class LocalFrameBuilder {
 public:
  // `expected_center`: the centre of the file's declared bounds, if known.
  explicit LocalFrameBuilder(PointCloud& cloud,
                             std::optional<Eigen::Vector3d> expected_center = std::nullopt);

  // Appends the point; an error (for `reader` at byte `at`) when it lies too
  // far from the origin.
  Status Add(const Eigen::Vector3d& global, const FileReader& reader, uint64_t at);

  // The origin a cloud around `p` should get: p rounded to 100 m when far
  // from zero, else zero (so small local clouds keep their coordinates).
  static Eigen::Vector3d OriginNear(const Eigen::Vector3d& p);

 private:
  PointCloud& cloud_;
  bool origin_set_ = false;
};

}  // namespace asbuilt::io
