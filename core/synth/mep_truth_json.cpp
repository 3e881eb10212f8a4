#include "core/synth/mep_truth_json.h"

#include <array>
#include <map>

#include "core/io/base/file_writer.h"
#include "core/synth/json_node.h"

namespace asbuilt::synth {

namespace {

using json::Json;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

std::string_view KindName(bim::DesignKind k) {
  switch (k) {
    case bim::DesignKind::kPipeSegment: return "pipe_segment";
    case bim::DesignKind::kPipeFitting: return "pipe_fitting";
    case bim::DesignKind::kDuctSegment: return "duct_segment";
    case bim::DesignKind::kDuctFitting: return "duct_fitting";
  }
  return "pipe_segment";
}

std::string_view FittingName(bim::FittingKind k) {
  switch (k) {
    case bim::FittingKind::kNone: return "none";
    case bim::FittingKind::kElbow: return "elbow";
    case bim::FittingKind::kTee: return "tee";
    case bim::FittingKind::kReducer: return "reducer";
    case bim::FittingKind::kOther: return "other";
  }
  return "other";
}

Json Section(const bim::DesignSection& s) {
  if (s.shape == bim::SectionShape::kUnknown) return nullptr;
  Json j;
  j["shape"] = s.shape == bim::SectionShape::kRound ? "round" : "rectangular";
  if (s.shape == bim::SectionShape::kRound) {
    j["radius"] = s.radius;
  } else {
    j["width"] = s.width;
    j["height"] = s.height;
  }
  return j;
}

Json Component(const MepTruthComponent& t, uint64_t points) {
  Json j;
  j["guid"] = t.guid;
  j["name"] = t.as_built.name;
  j["kind"] = KindName(t.kind);
  j["fitting"] = FittingName(t.fitting);
  j["status"] = MepStatusName(t.status);
  j["section"] = Section(t.section);
  j["section2"] = Section(t.as_built.section2);
  if (t.status == MepTruthStatus::kExtra) {
    j["design"] = nullptr;
  } else {
    j["design"] = {{"start", Vec(t.design_start)}, {"end", Vec(t.design_end)}};
  }
  Json ports = Json::array();
  for (const auto& p : t.as_built.ports) ports.push_back({{"position", Vec(p.position)}, {"direction", Vec(p.direction)}});
  j["as_built"] = {{"start", Vec(t.as_built_start)}, {"end", Vec(t.as_built_end)},
                   {"bend_radius", t.as_built.bend_radius}, {"ports", ports}};
  j["object_id"] = t.object_id;
  j["points"] = points;
  return j;
}

}  // namespace

std::string_view MepStatusName(MepTruthStatus status) {
  switch (status) {
    case MepTruthStatus::kAsDesigned: return "as_designed";
    case MepTruthStatus::kMoved: return "moved";
    case MepTruthStatus::kRerouted: return "rerouted";
    case MepTruthStatus::kMissing: return "missing";
    case MepTruthStatus::kExtra: return "extra";
  }
  return "as_designed";
}

std::string MepTruthToJson(const MepCeilingScene& scene, uint64_t seed, const Eigen::Vector3d& origin) {
  Json root;
  root["schema"] = kMepTruthSchema;
  root["version"] = 1;
  root["units"] = "m";
  root["seed"] = seed;
  root["origin"] = Vec(origin);
  root["scan_origin"] = Vec(scene.scan.origin());
  Json matrix = Json::array();
  const Eigen::Matrix4d m = scene.scan_to_design.matrix();
  for (int r = 0; r < 4; ++r) matrix.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  root["scan_to_design"] = matrix;
  root["scan_step_deg"] = scene.scan_step_deg;
  Json stations = Json::array();
  for (const auto& s : scene.stations) stations.push_back(Vec(s));
  root["stations"] = stations;
  root["points"] = scene.scan.size();
  std::map<bim::ScanClass, uint64_t> by_class;
  for (bim::ScanClass c : scene.point_class) ++by_class[c];
  Json classes;
  for (bim::ScanClass c : bim::kAllScanClasses) classes[std::string(bim::ScanClassName(c))] = by_class[c];
  root["class_points"] = classes;
  std::map<int32_t, uint64_t> by_object;
  for (int32_t id : scene.scan.object_ids()) ++by_object[id];
  std::map<std::string_view, int> by_status;
  Json components = Json::array();
  for (const auto& t : scene.truth) {
    ++by_status[MepStatusName(t.status)];
    components.push_back(Component(t, t.object_id >= 0 ? by_object[t.object_id] : 0));
  }
  Json statuses;
  for (auto s : {MepTruthStatus::kAsDesigned, MepTruthStatus::kMoved, MepTruthStatus::kRerouted,
                 MepTruthStatus::kMissing, MepTruthStatus::kExtra}) {
    statuses[std::string(MepStatusName(s))] = by_status[MepStatusName(s)];
  }
  root["status_counts"] = statuses;
  root["components"] = components;
  return root.dump(1) + "\n";
}

Status WriteMepTruthJson(const MepCeilingScene& scene, uint64_t seed, const Eigen::Vector3d& origin,
                         const std::string& path) {
  auto writer = io::FileWriter::Create(path);
  if (!writer.ok()) return writer.error();
  (*writer)->Write(MepTruthToJson(scene, seed, origin));
  return (*writer)->Commit();
}

}  // namespace asbuilt::synth
