#include "core/reconstruction/stereo_view.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/reconstruction/camera_projection.h"

namespace asbuilt::reconstruction {
namespace {

// Bilinear RGB at image point (u, v) of the decoded image; the border
// pixels repeat outside (a barrel-distorted frame undistorts slightly past
// its edges).
void SampleRgb(const RgbImage& image, double u, double v, uint8_t* out) {
  const double x = std::clamp(u - 0.5, 0.0, image.width - 1.0);
  const double y = std::clamp(v - 0.5, 0.0, image.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), std::max(0, image.width - 2));
  const int y0 = std::min(static_cast<int>(y), std::max(0, image.height - 2));
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const double fx = x - x0, fy = y - y0;
  for (int c = 0; c < 3; ++c) {
    const double top = image.At(x0, y0)[c] + fx * (image.At(x1, y0)[c] - image.At(x0, y0)[c]);
    const double bottom = image.At(x0, y1)[c] + fx * (image.At(x1, y1)[c] - image.At(x0, y1)[c]);
    out[c] = static_cast<uint8_t>(std::lround(std::clamp(top + fy * (bottom - top), 0.0, 255.0)));
  }
}

Status CheckInputs(const ColmapCamera& camera, const RgbImage& decoded, int max_image_size) {
  if (!IsProjectableModel(camera.model_id) || camera.params.size() != CameraModelParamCount(camera.model_id)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("camera {}: model {} cannot be undistorted", camera.id, CameraModelName(camera.model_id)));
  }
  if (max_image_size < 16) return MakeError(ErrorCode::kInvalidArgument, "max_image_size must be >= 16");
  if (decoded.width <= 1 || decoded.height <= 1 || camera.width == 0 || camera.height == 0) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("camera {}: empty image", camera.id));
  }
  const double sx = static_cast<double>(decoded.width) / camera.width;
  const double sy = static_cast<double>(decoded.height) / camera.height;
  if (std::abs(sx - sy) > 2.0 / std::min(decoded.width, decoded.height)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("camera {} is {}x{} but its image decodes to {}x{}", camera.id, camera.width,
                                 camera.height, decoded.width, decoded.height));
  }
  return Status::Ok();
}

}  // namespace

Result<StereoView> UndistortView(const ColmapCamera& camera, const ColmapImage& image, const RgbImage& decoded,
                                 int max_image_size) {
  if (auto st = CheckInputs(camera, decoded, max_image_size); !st.ok()) return st.error();
  const double long_side = static_cast<double>(std::max(camera.width, camera.height));
  const double scale = std::min(1.0, max_image_size / long_side);
  StereoView view;
  view.image_id = image.id;
  view.name = image.name;
  view.width = std::max(2, static_cast<int>(std::lround(camera.width * scale)));
  view.height = std::max(2, static_cast<int>(std::lround(camera.height * scale)));
  const double sx = view.width / static_cast<double>(camera.width), sy = view.height / static_cast<double>(camera.height);
  const double f = FocalLength(camera);
  const std::vector<int> pp = PrincipalPointIndices(camera.model_id);
  view.fx = f * sx;
  view.fy = f * sy;
  view.cx = camera.params[pp[0]] * sx;
  view.cy = camera.params[pp[1]] * sy;
  view.rotation = image.rotation.normalized().toRotationMatrix();
  view.translation = image.translation;
  view.color.width = view.width;
  view.color.height = view.height;
  view.color.pixels.resize(static_cast<size_t>(view.width) * view.height * 3);
  const double to_decoded_x = decoded.width / static_cast<double>(camera.width);
  const double to_decoded_y = decoded.height / static_cast<double>(camera.height);
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const Eigen::Vector3d ray = view.Ray(x + 0.5, y + 0.5);
      double pixel[2] = {0.0, 0.0};
      ProjectNormalized(camera.model_id, camera.params.data(), ray.x(), ray.y(), pixel);
      SampleRgb(decoded, pixel[0] * to_decoded_x, pixel[1] * to_decoded_y,
                view.color.pixels.data() + 3 * (static_cast<size_t>(y) * view.width + x));
    }
  }
  view.gray = ToGray(view.color);
  return view;
}

}  // namespace asbuilt::reconstruction
