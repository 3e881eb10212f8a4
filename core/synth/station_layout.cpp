#include "core/synth/station_layout.h"

#include <cmath>
#include <numbers>

namespace asbuilt::synth {

std::vector<Eigen::Vector3d> SuggestStations(const Scene& scene, int n) {
  const auto& defaults = scene.default_stations();
  if (n <= 0) return {};
  if (static_cast<size_t>(n) <= defaults.size()) return {defaults.begin(), defaults.begin() + n};
  std::vector<Eigen::Vector3d> stations;
  if (scene.name() == "pipe-rack" && defaults.size() >= 2) {
    const Eigen::Vector3d a = defaults.front(), b = defaults.back();
    // Stretch the line to 10 %..90 % of the rack where the defaults sit at 30 %..75 %.
    const Eigen::Vector3d dir = b - a;
    for (int i = 0; i < n; ++i) {
      const double s = -0.45 + 1.9 * i / (n - 1);
      stations.push_back(a + s * dir);
    }
    return stations;
  }
  Eigen::AlignedBox3d core;
  for (const auto& obj : scene.objects()) {
    if (obj.truth.type == ObjectType::kGround || obj.truth.type == ObjectType::kFloor) continue;
    for (const auto& s : obj.surfaces) core.extend(s->Bounds());
  }
  if (core.isEmpty()) core = scene.bounds();
  const Eigen::Vector3d c = core.center();
  const double radius = 0.5 * std::hypot(core.sizes().x(), core.sizes().y()) + 3.0;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    stations.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a), scene.ground_z() + 1.6);
  }
  return stations;
}

}  // namespace asbuilt::synth
