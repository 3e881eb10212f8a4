#include "server/handlers/segment_report.h"

#include <nlohmann/json.hpp>

namespace asbuilt::handlers {

namespace {
using nlohmann::json;
json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
}  // namespace

std::vector<SegmentSummary> SummariseSegments(const PointCloud& cloud, const std::vector<int32_t>& labels,
                                              bool with_planes) {
  int32_t top = -1;
  for (int32_t l : labels) top = std::max(top, l);
  std::vector<std::vector<uint32_t>> members(static_cast<size_t>(top + 1));
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) members[static_cast<size_t>(labels[i])].push_back(static_cast<uint32_t>(i));
  }
  std::vector<SegmentSummary> out;
  for (size_t s = 0; s < members.size(); ++s) {
    if (members[s].empty()) continue;
    SegmentSummary summary;
    summary.id = static_cast<int32_t>(s);
    summary.points = members[s].size();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (uint32_t i : members[s]) {
      summary.bounds.Extend(cloud.GlobalPosition(i));
      sum += cloud.positions()[i].cast<double>();
    }
    summary.centroid = cloud.origin() + sum / static_cast<double>(members[s].size());
    if (with_planes) {
      auto fit = FitPlaneLeastSquares(cloud.positions(), members[s]);
      if (fit.ok()) summary.plane = *fit;
    }
    out.push_back(std::move(summary));
  }
  return out;
}

Result<std::string> SegmentReportJson(const SegmentReport& r, const Eigen::Vector3d& origin) {
  json segments = json::array();
  for (const auto& s : r.segments) {
    json item = {{"id", s.id}, {"points", s.points}, {"bounds", {{"min", Vec(s.bounds.min)}, {"max", Vec(s.bounds.max)}}},
                 {"centroid", Vec(s.centroid)}};
    if (s.plane) {
      const PlaneFit& p = *s.plane;
      item["plane"] = {{"equation", json::array({p.normal.x(), p.normal.y(), p.normal.z(), p.d - p.normal.dot(origin)})},
                       {"rms", p.rms}};
    }
    segments.push_back(std::move(item));
  }
  json report = {{"units", "m"}, {"method", r.method}, {"input", r.input}, {"points", r.points},
                 {"unlabelled_points", r.unlabelled}, {"segment_count", r.segments.size()}, {"segments", segments}};
  try {
    report["parameters"] = json::parse(r.parameters);
  } catch (const json::exception&) {
    return MakeError(ErrorCode::kInternal, "segment report: parameters are not JSON");
  }
  if (r.ground_points_removed) report["ground_points_removed"] = *r.ground_points_removed;
  return report.dump(2);
}

}  // namespace asbuilt::handlers
