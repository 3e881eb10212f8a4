// COLMAP's camera models that a frame camera of a drone needs (simple
// pinhole, pinhole, simple radial, radial, OpenCV), as one template so the
// same projection serves the bundle adjustment (Ceres jets) and plain
// doubles. Pixel coordinates follow COLMAP: the top-left pixel's centre is
// (0.5, 0.5). Fisheye and thin-prism models are not projected here.
#pragma once

#include <cstdint>
#include <vector>

#include "core/reconstruction/colmap_model.h"

namespace asbuilt::reconstruction {

// True for the models ProjectNormalized handles.
inline bool IsProjectableModel(int32_t model_id) { return model_id >= 0 && model_id <= 4; }

// Normalized image coordinates (x/z, y/z) -> pixel, with the model's
// distortion. False for a model IsProjectableModel rejects.
template <typename T>
bool ProjectNormalized(int32_t model_id, const T* params, const T& u, const T& v, T* pixel) {
  T fx, fy, cx, cy, du = u, dv = v;
  const T r2 = u * u + v * v;
  switch (static_cast<CameraModelId>(model_id)) {
    case CameraModelId::kSimplePinhole:
      fx = fy = params[0], cx = params[1], cy = params[2];
      break;
    case CameraModelId::kPinhole:
      fx = params[0], fy = params[1], cx = params[2], cy = params[3];
      break;
    case CameraModelId::kSimpleRadial:
      fx = fy = params[0], cx = params[1], cy = params[2];
      du = u * (T(1) + params[3] * r2), dv = v * (T(1) + params[3] * r2);
      break;
    case CameraModelId::kRadial: {
      fx = fy = params[0], cx = params[1], cy = params[2];
      const T radial = T(1) + params[3] * r2 + params[4] * r2 * r2;
      du = u * radial, dv = v * radial;
      break;
    }
    case CameraModelId::kOpenCv: {
      fx = params[0], fy = params[1], cx = params[2], cy = params[3];
      const T radial = T(1) + params[4] * r2 + params[5] * r2 * r2;
      const T p1 = params[6], p2 = params[7];
      du = u * radial + T(2) * p1 * u * v + p2 * (r2 + T(2) * u * u);
      dv = v * radial + T(2) * p2 * u * v + p1 * (r2 + T(2) * v * v);
      break;
    }
    default:
      return false;
  }
  pixel[0] = fx * du + cx;
  pixel[1] = fy * dv + cy;
  return true;
}

// The parameter indices a bundle adjustment keeps fixed (the principal
// point: it is poorly observable and COLMAP keeps it fixed too).
inline std::vector<int> PrincipalPointIndices(int32_t model_id) {
  switch (static_cast<CameraModelId>(model_id)) {
    case CameraModelId::kPinhole:
    case CameraModelId::kOpenCv:
      return {2, 3};
    default:
      return {1, 2};
  }
}

// Mean focal length in pixels (f, or (fx + fy) / 2).
inline double FocalLength(const ColmapCamera& camera) {
  const bool two = camera.model_id == static_cast<int32_t>(CameraModelId::kPinhole) ||
                   camera.model_id == static_cast<int32_t>(CameraModelId::kOpenCv);
  return two ? 0.5 * (camera.params[0] + camera.params[1]) : camera.params[0];
}

}  // namespace asbuilt::reconstruction
