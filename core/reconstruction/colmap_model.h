// COLMAP's sparse model (cameras, registered images, 3-D points) and its
// binary files cameras.bin / images.bin / points3D.bin (COLMAP 3.x layout,
// little endian), read and written here so the pipeline can refine a model
// and hand it back to COLMAP. A world point X maps to the camera frame as
// R(q) X + t; the camera centre is -R^T t.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::reconstruction {

// COLMAP's camera model ids (src/base/camera_models.h).
enum class CameraModelId : int32_t {
  kSimplePinhole = 0,  // f cx cy
  kPinhole = 1,        // fx fy cx cy
  kSimpleRadial = 2,   // f cx cy k
  kRadial = 3,         // f cx cy k1 k2
  kOpenCv = 4,         // fx fy cx cy k1 k2 p1 p2
  kOpenCvFisheye = 5,
  kFullOpenCv = 6,
  kFov = 7,
  kSimpleRadialFisheye = 8,
  kRadialFisheye = 9,
  kThinPrismFisheye = 10,
};

// Number of parameters of a model; 0 for an unknown id.
size_t CameraModelParamCount(int32_t model_id);
// "SIMPLE_RADIAL", ...; "" for an unknown id.
std::string_view CameraModelName(int32_t model_id);

struct ColmapCamera {
  uint32_t id = 0;
  int32_t model_id = static_cast<int32_t>(CameraModelId::kSimpleRadial);
  uint64_t width = 0;
  uint64_t height = 0;
  std::vector<double> params;
};

inline constexpr uint64_t kInvalidPoint3dId = ~uint64_t{0};

struct ColmapObservation {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // px, origin at the top-left pixel's corner
  uint64_t point3d_id = kInvalidPoint3dId;
};

struct ColmapImage {
  uint32_t id = 0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // world -> camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  uint32_t camera_id = 0;
  std::string name;
  std::vector<ColmapObservation> observations;

  Eigen::Vector3d Center() const { return -(rotation.conjugate() * translation); }
};

struct ColmapTrackElement {
  uint32_t image_id = 0;
  uint32_t point2d_index = 0;
};

struct ColmapPoint3d {
  uint64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  uint8_t rgb[3] = {0, 0, 0};
  double error = 0.0;  // mean reprojection error, px
  std::vector<ColmapTrackElement> track;
};

struct ColmapModel {
  std::map<uint32_t, ColmapCamera> cameras;
  std::map<uint32_t, ColmapImage> images;
  std::map<uint64_t, ColmapPoint3d> points;

  // Mean of the points' reprojection errors weighted by track length (what
  // COLMAP's model_analyzer prints); 0 without points.
  double MeanReprojectionError() const;
  size_t ObservationCount() const;
};

// Reads <dir>/cameras.bin, images.bin, points3D.bin. kNotFound for a
// missing file; kInvalidData "<file>: byte <n>: <reason>" for a truncated
// file, an unknown camera model, or an image naming an unknown camera.
Result<ColmapModel> ReadColmapModel(const std::filesystem::path& dir);

// Writes the three files (atomically each); the directory must exist.
Status WriteColmapModel(const ColmapModel& model, const std::filesystem::path& dir);

}  // namespace asbuilt::reconstruction
