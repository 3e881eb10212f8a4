#include "tests/server/room_cloud.h"

#include <cmath>

#include "core/cloud/point_cloud.h"
#include "core/io/cloud_io.h"

namespace asbuilt::testing {

bool WriteRoomCloud(const std::string& path, size_t n) {
  PointCloud cloud;
  const Eigen::Vector3d origin(500000.0, 4000000.0, 100.0);
  cloud.SetOrigin(origin);
  const int side = static_cast<int>(std::sqrt(static_cast<double>(n / 5)));
  for (int face = 0; face < 5; ++face) {
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        const double u = 10.0 * i / side;
        const double v = 10.0 * j / side;
        const double noise = 0.0005 * std::sin(i * 12.9898 + j * 78.233 + face);
        Eigen::Vector3d p;
        switch (face) {
          case 0: p = {u, v, noise}; break;
          case 1: p = {u, noise, v * 0.3}; break;
          case 2: p = {u, 10.0 + noise, v * 0.3}; break;
          case 3: p = {noise, u, v * 0.3}; break;
          default: p = {10.0 + noise, u, v * 0.3}; break;
        }
        cloud.AddGlobal(origin + p);
      }
    }
  }
  return io::WritePointCloud(path, cloud).ok();
}

}  // namespace asbuilt::testing
