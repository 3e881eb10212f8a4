#include "bench/truth_picks.h"

#include <limits>
#include <optional>
#include <unordered_map>

#include "core/catalog/pipe_catalog.h"

namespace asbuilt::bench {
namespace {

constexpr double kInch = 0.0254;

bool InSizeRange(const synth::CylinderTruth& c, const ClickOptions& o) {
  const auto* size = catalog::DefaultPipeCatalog().FindNominal(c.nominal, c.standard);
  return size != nullptr && size->nominal_size_m >= o.min_nps_in * kInch - 1e-9 &&
         size->nominal_size_m <= o.max_nps_in * kInch + 1e-9;
}

const Eigen::Vector3d& NearestStation(std::span<const Eigen::Vector3d> stations, const Eigen::Vector3d& p) {
  size_t best = 0;
  for (size_t s = 1; s < stations.size(); ++s) {
    if ((stations[s] - p).squaredNorm() < (stations[best] - p).squaredNorm()) best = s;
  }
  return stations[best];
}

// The pipe's scanned point nearest to its surface point facing the station.
std::optional<Eigen::Vector3d> ClickAt(const PointCloud& cloud, std::span<const uint32_t> own, const Cylinder& axis,
                                       double t, std::span<const Eigen::Vector3d> stations, double max_miss) {
  const Eigen::Vector3d on_axis = AxisPoint(axis, t);
  Eigen::Vector3d toward = NearestStation(stations, on_axis) - on_axis;
  toward -= toward.dot(axis.direction) * axis.direction;
  if (!(toward.norm() > 0.0)) return std::nullopt;
  const Eigen::Vector3d target = on_axis + axis.radius * toward.normalized();
  double best = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector3d> click;
  for (uint32_t i : own) {
    const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
    const double d = (p - target).squaredNorm();
    if (d < best) best = d, click = p;
  }
  if (!click || best > max_miss * max_miss) return std::nullopt;
  return click;
}

}  // namespace

std::vector<TruthPipe> ClicksOnTruthPipes(const PointCloud& cloud, const synth::SceneTruth& truth,
                                          std::span<const Eigen::Vector3d> stations, const ClickOptions& options) {
  std::unordered_map<int32_t, std::vector<uint32_t>> points_of;
  for (const auto& object : truth.objects) {
    if (object.type == synth::ObjectType::kPipe && object.cylinder) points_of[object.id];
  }
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    auto it = points_of.find(cloud.object_ids()[i]);
    if (it != points_of.end()) it->second.push_back(i);
  }
  std::vector<TruthPipe> pipes;
  if (stations.empty()) return pipes;
  for (const auto& object : truth.objects) {
    if (object.type != synth::ObjectType::kPipe || !object.cylinder) continue;
    const synth::CylinderTruth& c = *object.cylinder;
    if (c.length < options.min_length_m || !InSizeRange(c, options)) continue;
    TruthPipe pipe{object.id, object.name, c.nominal, c.standard,
                   Cylinder{c.axis_point - cloud.origin(), c.direction, c.radius}, c.length, {}};
    for (double f : options.fractions) {
      if (pipe.clicks.size() >= options.max_clicks) break;
      auto click = ClickAt(cloud, points_of[object.id], pipe.axis, f * c.length, stations, options.max_miss_m);
      if (click) pipe.clicks.push_back(*click);
    }
    if (!pipe.clicks.empty()) pipes.push_back(std::move(pipe));
  }
  return pipes;
}

}  // namespace asbuilt::bench
