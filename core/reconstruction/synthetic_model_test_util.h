// Test-only: a COLMAP model with known truth (a grid of points on a gently
// waved surface seen by cameras on a lawnmower flight, looking down), with
// exact or noisy observations. Shared by the model and adjustment tests.
#pragma once

#include <cmath>
#include <Eigen/Geometry>
#include <random>

#include "core/reconstruction/camera_projection.h"
#include "core/reconstruction/colmap_model.h"

namespace asbuilt::reconstruction::testing {

// Camera looking straight down from `centre` (x right = east, y down =
// south), tilted about its x axis by `tilt_rad` (positive looks north).
inline ColmapImage NadirImage(uint32_t id, const Eigen::Vector3d& centre, double tilt_rad = 0.0) {
  ColmapImage image;
  image.id = id;
  image.camera_id = 1;
  image.name = "img" + std::to_string(id) + ".jpg";
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // world -> camera
  r = Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix() * r;
  image.rotation = Eigen::Quaterniond(r);
  image.translation = -(r * centre);
  return image;
}

// 4 x 3 cameras 17-26 m up, the outer rows tilted 25 degrees toward the
// middle (height changes and obliques break the focal-length / flying-
// height ambiguity of a level nadir flight) over a 16 x 12 m area, 600 points on the ground,
// observations with Gaussian pixel noise (0 = exact).
inline ColmapModel SyntheticFlight(double pixel_noise, uint32_t seed = 7) {
  ColmapModel model;
  ColmapCamera camera;
  camera.id = 1;
  camera.model_id = static_cast<int32_t>(CameraModelId::kSimpleRadial);
  camera.width = 640;
  camera.height = 480;
  camera.params = {500.0, 320.0, 240.0, -0.02};
  model.cameras[1] = camera;
  uint32_t id = 1;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      model.images[id] = NadirImage(id, Eigen::Vector3d(-6.0 + 4.0 * i, -4.0 + 4.0 * j, 17.0 + 3.0 * j + 1.0 * i),
                                   0.436 * (1 - j));
      ++id;
    }
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (uint64_t pid = 1; pid <= 600; ++pid) {
    ColmapPoint3d p;
    p.id = pid;
    p.xyz = Eigen::Vector3d(14.0 * u(rng), 10.0 * u(rng), 0.0);
    p.xyz.z() = 0.5 * std::sin(0.4 * p.xyz.x()) * std::cos(0.3 * p.xyz.y());
    p.rgb[0] = static_cast<uint8_t>(pid % 256);
    for (auto& [iid, image] : model.images) {
      const Eigen::Vector3d c = image.rotation * p.xyz + image.translation;
      double px[2];
      ProjectNormalized(camera.model_id, camera.params.data(), c.x() / c.z(), c.y() / c.z(), px);
      if (px[0] < 0 || px[1] < 0 || px[0] > 640 || px[1] > 480) continue;
      ColmapObservation o;
      o.xy = Eigen::Vector2d(px[0], px[1]) + pixel_noise * Eigen::Vector2d(noise(rng), noise(rng));
      o.point3d_id = pid;
      p.track.push_back({iid, static_cast<uint32_t>(image.observations.size())});
      image.observations.push_back(o);
    }
    if (p.track.size() >= 2) model.points[pid] = std::move(p);
  }
  return model;
}

}  // namespace asbuilt::reconstruction::testing
