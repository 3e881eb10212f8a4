#include "core/fitting/pipe_report.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace asbuilt {

namespace {

using nlohmann::json;

json Point(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

Status Bad(const std::string& id, const std::string& field, const std::string& why) {
  return MakeError(ErrorCode::kInvalidArgument, "pipe " + id + ": " + field + ": " + why);
}

Status Validate(const PipeReportEntry& e, const Eigen::Vector3d& origin) {
  if (e.id.empty()) return MakeError(ErrorCode::kInvalidArgument, "pipe report: id: empty");
  if (!origin.allFinite()) return Bad(e.id, "origin", "not finite");
  for (const auto& p : e.picks) {
    if (!p.allFinite()) return Bad(e.id, "picks", "not finite");
  }
  if (!e.cylinder) return Status::Ok();
  const Cylinder& c = *e.cylinder;
  if (!c.point.allFinite() || !c.direction.allFinite() || !(c.direction.norm() > 0.0) ||
      !std::isfinite(c.radius) || c.radius <= 0.0) {
    return Bad(e.id, "cylinder", "not finite");
  }
  if (e.segments.empty()) return Bad(e.id, "segments", "a pipe needs at least one segment");
  for (const auto& s : e.segments) {
    if (!std::isfinite(s.segment.start) || !std::isfinite(s.segment.end) || s.segment.end < s.segment.start) {
      return Bad(e.id, "segments", "not finite or end before start");
    }
  }
  if (!std::isfinite(e.rms_m) || !std::isfinite(e.max_deviation_m)) return Bad(e.id, "rms", "not finite");
  return Status::Ok();
}

json Nominal(const std::optional<SnapResult>& snap) {
  if (!snap || !snap->snapped()) return nullptr;
  json alternatives = json::array();
  for (const auto& a : snap->alternatives) {
    alternatives.push_back({{"size", a.nominal}, {"od", a.outside_diameter_m}, {"standard", a.standard}});
  }
  return {{"size", snap->size->nominal},
          {"od", snap->size->outside_diameter_m},
          {"standard", snap->size->standard},
          {"difference", snap->difference_m},
          {"site_catalog", snap->from_site_catalog},
          {"alternatives", alternatives}};
}

json Entry(const PipeReportEntry& e, const Eigen::Vector3d& origin) {
  json picks = json::array();
  for (const auto& p : e.picks) picks.push_back(Point(p));
  json out = {{"id", e.id}, {"picks", picks}, {"verdict", e.verdict.confident ? "pipe" : e.verdict.reason}};
  if (!e.cylinder) {
    for (const char* key : {"start", "end", "direction", "radius", "nominal", "length", "rms", "max_deviation"}) {
      out[key] = nullptr;
    }
    out["inliers"] = e.inliers;
    out["segments"] = json::array();
    return out;
  }
  Cylinder c = *e.cylinder;
  c.direction.normalize();
  // Global = origin + local, in double: the local axis point is small, so
  // nothing of the georeferenced offset is lost.
  auto global = [&](double t) { return Point(origin + AxisPoint(c, t)); };
  json segments = json::array();
  for (const auto& s : e.segments) {
    segments.push_back({{"start", global(s.segment.start)},
                        {"end", global(s.segment.end)},
                        {"length", s.segment.end - s.segment.start},
                        {"inliers", s.inliers},
                        {"ends", {PipeEndKindName(s.ends[0]), PipeEndKindName(s.ends[1])}}});
  }
  const double start = e.segments.front().segment.start, end = e.segments.back().segment.end;
  out["start"] = global(start);
  out["end"] = global(end);
  out["direction"] = Point(c.direction);
  out["radius"] = c.radius;
  out["nominal"] = Nominal(e.snap);
  out["length"] = end - start;
  out["rms"] = e.rms_m;
  out["max_deviation"] = e.max_deviation_m;
  out["inliers"] = e.inliers;
  out["segments"] = segments;
  return out;
}

}  // namespace

Result<std::string> PipeEntryJson(const PipeReportEntry& entry, const Eigen::Vector3d& origin) {
  if (Status s = Validate(entry, origin); !s) return s.error();
  return Entry(entry, origin).dump();
}

Result<std::string> PipeReportJson(std::span<const PipeReportEntry> entries, const Eigen::Vector3d& origin) {
  json pipes = json::array();
  for (const auto& e : entries) {
    if (Status s = Validate(e, origin); !s) return s.error();
    pipes.push_back(Entry(e, origin));
  }
  return json{{"units", "m"}, {"pipes", pipes}}.dump(2);
}

}  // namespace asbuilt
