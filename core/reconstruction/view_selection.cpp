#include "core/reconstruction/view_selection.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::reconstruction {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Depth percentiles (2 % and 98 %) with a margin: the scene's surfaces lie
// somewhat beyond where SIFT found points.
void DepthRange(std::vector<double>& depths, SourceViews& out) {
  std::sort(depths.begin(), depths.end());
  const double lo = depths[static_cast<size_t>(0.02 * (depths.size() - 1))];
  const double hi = depths[static_cast<size_t>(0.98 * (depths.size() - 1))];
  out.min_depth = 0.75 * lo;
  out.max_depth = 1.25 * hi;
}

}  // namespace

std::map<uint32_t, SourceViews> SelectSourceViews(const ColmapModel& model, const ViewSelectionOptions& options) {
  std::map<uint32_t, Eigen::Vector3d> centres;
  for (const auto& [id, image] : model.images) centres[id] = image.Center();
  std::map<uint32_t, SourceViews> out;
  for (const auto& [id, image] : model.images) {
    std::map<uint32_t, std::pair<double, size_t>> scores;  // source -> (weighted score, shared points)
    std::vector<double> depths;
    const Eigen::Vector3d& centre = centres.at(id);
    for (const ColmapObservation& o : image.observations) {
      auto it = model.points.find(o.point3d_id);
      if (o.point3d_id == kInvalidPoint3dId || it == model.points.end()) continue;
      const ColmapPoint3d& p = it->second;
      const double depth = (image.rotation * p.xyz + image.translation).z();
      if (depth <= 0.0) continue;
      depths.push_back(depth);
      const Eigen::Vector3d ray = (p.xyz - centre).normalized();
      for (const ColmapTrackElement& e : p.track) {
        if (e.image_id == id) continue;
        const double cosine = std::clamp(ray.dot((p.xyz - centres.at(e.image_id)).normalized()), -1.0, 1.0);
        const double angle = std::acos(cosine);
        if (angle < options.min_triangulation_deg * kDegree) continue;
        auto& [score, shared] = scores[e.image_id];
        score += std::min(1.0, angle / (options.full_weight_deg * kDegree));
        ++shared;
      }
    }
    if (depths.size() < 3) continue;
    std::vector<std::pair<double, uint32_t>> ranked;
    for (const auto& [source, s] : scores) {
      if (s.second >= options.min_shared_points) ranked.emplace_back(s.first, source);
    }
    if (ranked.empty()) continue;
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    SourceViews views;
    for (size_t i = 0; i < ranked.size() && i < options.max_sources; ++i) views.sources.push_back(ranked[i].second);
    views.points = depths.size();
    DepthRange(depths, views);
    out[id] = std::move(views);
  }
  return out;
}

}  // namespace asbuilt::reconstruction
